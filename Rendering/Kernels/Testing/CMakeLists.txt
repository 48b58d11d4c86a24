# The rendering kernels' tests: they link neither TetGen nor CGAL.
foreach (test IN ITEMS TestCellWalkRayCaster TestFaceAdjacency TestMPVOSort TestNativeCellWalk TestRayBlend TestRayIntegration TestShading
                       TestTetProjection)
  uvr_add_unit_test(${test} uvrRenderingKernels)
endforeach ()

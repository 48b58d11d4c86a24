# The tetrahedralization kernels' tests, with TetGen and CGAL.
foreach (test IN ITEMS TestCellSplit TestPolyhedronTetrahedralizer TestTetMeshVerifier)
  uvr_add_unit_test(${test} uvrFilterKernels)
endforeach ()

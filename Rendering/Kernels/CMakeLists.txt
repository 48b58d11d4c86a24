# Rendering kernels (face adjacency, MPVO ordering, ray integration, the cell walk, tet projection):
# they see the common layer only, not the tetrahedralization kernels, TetGen, CGAL or VTK.
add_library(uvrRenderingKernels STATIC
  uvrCellWalkRayCaster.cxx
  uvrFaceAdjacency.cxx
  uvrImageSpaceOrder.cxx
  uvrMPVOSort.cxx
  uvrRayIntegration.cxx
  uvrSampleView.cxx
  uvrTetProjection.cxx
  uvrTransferFunction.cxx
  uvrVisibilityOrderCheck.cxx)
target_include_directories(uvrRenderingKernels PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(uvrRenderingKernels PUBLIC uvrCommonKernels)

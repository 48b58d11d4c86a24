# Rendering kernels (face adjacency, MPVO ordering, ray integration, the cell walk, tet projection):
# they see the common layer only, not the tetrahedralization kernels, TetGen, CGAL or VTK.
add_library(uvrRenderingKernels STATIC
  uvrCellWalkRayCaster.cxx
  uvrFaceAdjacency.cxx
  uvrImageSpaceOrder.cxx
  uvrMPVOSort.cxx
  uvrNativeCellWalk.cxx
  uvrRayBlend.cxx
  uvrRayIntegration.cxx
  uvrSampleView.cxx
  uvrScreenBins.cxx
  uvrShading.cxx
  uvrTetProjection.cxx
  uvrTransferFunction.cxx
  uvrVisibilityOrderCheck.cxx)
target_include_directories(uvrRenderingKernels PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(uvrRenderingKernels PUBLIC uvrCommonKernels)
# The kernels end up in a shared library; without this, every call between their functions goes
# through the PLT (so that another library could interpose them), which the walks' inner loops
# pay for on each step.
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(uvrRenderingKernels PRIVATE -fno-semantic-interposition)
endif ()

# The rendering kernels' headers without their code, for UVR::RenderingOpenGL2: it links
# UVR::Rendering, which holds (and exports) the kernels, so linking them again would copy them.
add_library(uvrRenderingKernelHeaders INTERFACE)
target_include_directories(uvrRenderingKernelHeaders INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(uvrRenderingKernelHeaders INTERFACE uvrCommonKernels)

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()

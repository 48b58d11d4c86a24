# The kernels' common layer: the plain mesh view every kernel reads and small vector helpers.
# Header-only; it includes nothing of VTK, TetGen or CGAL, and neither may anything above it: a
# kernel target sees only its own folder, this one and the folders of the kernels it lists.
add_library(uvrCommonKernels INTERFACE)
target_include_directories(uvrCommonKernels INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_features(uvrCommonKernels INTERFACE cxx_std_11)

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()

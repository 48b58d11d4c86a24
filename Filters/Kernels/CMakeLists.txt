# Tetrahedralization kernels (cell split, polyhedra, the mesh verifier, exact predicates): the only
# kernels that use TetGen and CGAL, which stay private to them. No VTK.
add_library(uvrFilterKernels STATIC
  uvrCellSplit.cxx
  uvrExactPredicates.cxx
  uvrPolyhedronTetrahedralizer.cxx
  uvrTetMeshVerifier.cxx)
target_include_directories(uvrFilterKernels PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(uvrFilterKernels PUBLIC uvrCommonKernels PRIVATE TetGen::TetGen CGAL::CGAL)

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()

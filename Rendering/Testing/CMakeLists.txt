# UVR::Rendering's tests. C++: the VTK classes without OpenGL or Python (also in the sanitizer
# build, which is configured with UVR_ENABLE_OPENGL=OFF).
add_executable(TestCPURenderers Cxx/TestCPURenderers.cxx)
target_link_libraries(TestCPURenderers PRIVATE UVR::Rendering UVR::Filters)
add_test(NAME vtk.TestCPURenderers COMMAND TestCPURenderers)
set_tests_properties(vtk.TestCPURenderers PROPERTIES LABELS "unit")

if (UVR_PYTHON_TESTS)
  uvr_add_python_test(TestReferenceAnalytic)
  uvr_add_python_test(TestReferenceConvergence)
  uvr_add_python_test(TestMPVOVisibilitySort DISPLAY)
  uvr_add_python_test(TestMPVOExactOrder)
  uvr_add_python_test(TestCellWalkRayCaster)
  uvr_add_python_test(TestCellWalkOpaqueDistance)
endif ()

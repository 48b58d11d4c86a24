# UVR::Filters' tests.
if (UVR_PYTHON_TESTS)
  uvr_add_python_test(TestTornadoSource)
  uvr_add_python_test(TestCrackFreeTetrahedralize)
endif ()

# Helpers for the tests in each module's Testing folder and in the top-level Testing folder.
# The shared pieces stay in Testing/: the data (Testing/Data), the Python test helpers
# (Testing/Python: uvrtesting, uvrparaview, uvrstress), the C++ unit-test harness
# (Testing/Cxx/Support) and the private display (Testing/with-xvfb.sh).
set(UVR_TESTING_DIR "${CMAKE_SOURCE_DIR}/Testing")
set(UVR_TEST_OUTPUT_DIR "${CMAKE_BINARY_DIR}/Testing/Output")
file(MAKE_DIRECTORY "${UVR_TEST_OUTPUT_DIR}")

# The C++ harness (Check, CheckNear, UVR_CHECK, Finish) and the test meshes.
add_library(uvrUnitTestSupport INTERFACE)
target_include_directories(uvrUnitTestSupport INTERFACE "${UVR_TESTING_DIR}/Cxx/Support")

# uvr_add_unit_test(<name> <kernel target>): the program <name>.cxx of the current folder, linked
# with one kernel layer only, as ctest's unit.<name>.
function (uvr_add_unit_test name layer)
  add_executable(${name} ${name}.cxx)
  target_link_libraries(${name} PRIVATE ${layer} uvrUnitTestSupport)
  add_test(NAME unit.${name} COMMAND ${name})
  set_tests_properties(unit.${name} PROPERTIES LABELS "unit")
endfunction ()

# Python tests: the interpreter that sees the VTK built against, with this build's uvr package and
# the helpers. Tests that draw with OpenGL run under a private Xvfb (DISPLAY); the others need no
# display. No VTK_SMP_BACKEND_IN_USE: the tests run UVR's default threading, every core.
set(uvr_python_env
  "PYTHONPATH=${CMAKE_BINARY_DIR}/${UVR_PYTHON_DESTINATION}:${UVR_TESTING_DIR}/Python"
  "UVR_TEST_DATA=${UVR_TESTING_DIR}/Data"
  "UVR_BINARY_DIR=${CMAKE_BINARY_DIR}"
  "UVR_TEST_OUTPUT=${UVR_TEST_OUTPUT_DIR}")

# uvr_add_python_test(<name> [DISPLAY] [TIMEOUT <s>]): Python/<name>.py of the current folder as
# ctest's python.<name>.
function (uvr_add_python_test name)
  cmake_parse_arguments(arg "DISPLAY" "TIMEOUT" "" ${ARGN})
  set(command "${UVR_PYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/Python/${name}.py")
  if (arg_DISPLAY)
    list(PREPEND command "${UVR_TESTING_DIR}/with-xvfb.sh")
  endif ()
  add_test(NAME python.${name} COMMAND ${command})
  if (NOT arg_TIMEOUT)
    set(arg_TIMEOUT 600)
  endif ()
  set_tests_properties(python.${name} PROPERTIES
    ENVIRONMENT "${uvr_python_env}" TIMEOUT ${arg_TIMEOUT} LABELS "python")
endfunction ()

# Whether this build runs the Python tests: they drive the mapper as well, so they need OpenGL.
if (UVR_WRAP_PYTHON AND UVR_ENABLE_OPENGL)
  set(UVR_PYTHON_TESTS ON)
else ()
  set(UVR_PYTHON_TESTS OFF)
endif ()

# The tests of the tools, the examples, the ParaView plugin and the build itself. The kernels'
# unit tests are in */Kernels/Testing, the VTK modules' in their Testing folders (cmake/uvrTesting.cmake
# has the helpers all of them use).

# The kernels' layering, checked by the build: each probe compiles with one kernel layer's own
# settings and must fail on the header it names (a VTK header, or a tetrahedralization kernel seen
# from a rendering kernel). The probes are not part of the normal build.
foreach (probe IN ITEMS RenderingKernelIncludesVTK:uvrRenderingKernels:vtkObject.h
                        RenderingKernelIncludesFilterKernel:uvrRenderingKernels:uvrCellSplit.h
                        FilterKernelIncludesVTK:uvrFilterKernels:vtkObject.h)
  string(REPLACE ":" ";" parts "${probe}")
  list(GET parts 0 name)
  list(GET parts 1 layer)
  list(GET parts 2 header)
  add_library(uvrLayering${name} OBJECT EXCLUDE_FROM_ALL Cxx/Layering/${name}.cxx)
  target_link_libraries(uvrLayering${name} PRIVATE ${layer})
  add_test(NAME build.Layering${name}
    COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target uvrLayering${name})
  set_tests_properties(build.Layering${name} PROPERTIES
    PASS_REGULAR_EXPRESSION "${header}: No such file or directory" RUN_SERIAL ON LABELS "unit")
endforeach ()

# The C++ sources keep .clang-format's style (clang-format is installed by Scripts/setup.sh).
find_program(UVR_CLANG_FORMAT_EXECUTABLE NAMES clang-format clang-format-14)
if (UVR_CLANG_FORMAT_EXECUTABLE)
  add_test(NAME build.Format COMMAND "${CMAKE_COMMAND}" "-DCLANG_FORMAT=${UVR_CLANG_FORMAT_EXECUTABLE}"
    "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}" -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckFormat.cmake")
  set_tests_properties(build.Format PROPERTIES LABELS "unit")
endif ()

# UVR::Rendering links no OpenGL: its library needs neither VTK's OpenGL module nor GL itself.
add_test(NAME build.RenderingWithoutOpenGL
  COMMAND "${CMAKE_COMMAND}" "-DLIBRARY=$<TARGET_FILE:UVR::Rendering>"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/CheckNoOpenGL.cmake")
set_tests_properties(build.RenderingWithoutOpenGL PROPERTIES LABELS "unit")

if (NOT UVR_PYTHON_TESTS)
  return ()
endif ()

uvr_add_python_test(TestRenderCommand)
uvr_add_python_test(TestHeadless)
uvr_add_python_test(TestRenderExamples DISPLAY)

# uvr.pyvista in the virtual environment Scripts/setup.sh makes (pyvista over ParaView's VTK).
set(UVR_PYVISTA_PYTHON "${CMAKE_BINARY_DIR}/pyvista-venv/bin/python")
if (EXISTS "${UVR_PYVISTA_PYTHON}")
  add_test(NAME python.TestPyVista
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/with-xvfb.sh" "${UVR_PYVISTA_PYTHON}"
            "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestPyVista.py")
  set_tests_properties(python.TestPyVista PROPERTIES
    ENVIRONMENT "${uvr_python_env}" TIMEOUT 600 LABELS "python")
else ()
  message(STATUS "UVR: no ${UVR_PYVISTA_PYTHON} (Scripts/setup.sh makes it): python.TestPyVista not configured")
endif ()

# The command-line tools: the package entry point lists them, and a launcher runs one.
add_test(NAME python.ToolsEntryPoint COMMAND "${UVR_PYTHON_EXECUTABLE}" -m uvr --help)
set_tests_properties(python.ToolsEntryPoint PROPERTIES ENVIRONMENT "${uvr_python_env}"
  PASS_REGULAR_EXPRESSION "render.*bench.*sort-bench.*split-bench.*cellwalk-scaling")
add_test(NAME python.ToolsLauncher COMMAND "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/uvr-split-bench"
  --wavelet 4 --repeat 1)
set_tests_properties(python.ToolsLauncher PROPERTIES
  PASS_REGULAR_EXPRESSION "wavelet 4\\^3 hexahedra +64 +384 .*\\(clean\\)" LABELS "python")
# uvr-native-bench's table (the walks only: VTK's mappers need a display): the native walk on a
# mixed mesh, with its PSNR.
add_test(NAME python.NativeBench COMMAND "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/uvr-native-bench"
  --datasets mixed4 --renderers native split --size 64 --psnr-size 48 --frames 1)
set_tests_properties(python.NativeBench PROPERTIES
  PASS_REGULAR_EXPRESSION "mixed4 +304 native +[0-9.]+ +[0-9.]+ +[0-9.]+ +([5-9][0-9]|[1-9][0-9][0-9])\\.[0-9]" LABELS "python")

# import uvr from the two interpreters users have.
add_test(NAME python.ImportUVR COMMAND "${UVR_PYTHON_EXECUTABLE}" -c "import uvr; print(uvr.vtkTornadoSource)")
set_tests_properties(python.ImportUVR PROPERTIES ENVIRONMENT "${uvr_python_env}")
find_program(UVR_PVPYTHON_EXECUTABLE pvpython)
if (UVR_PVPYTHON_EXECUTABLE)
  add_test(NAME pvpython.ImportUVR COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/with-xvfb.sh"
    "${UVR_PVPYTHON_EXECUTABLE}" --force-offscreen-rendering -c "import uvr; print(uvr.vtkTornadoSource)")
  set_tests_properties(pvpython.ImportUVR PROPERTIES ENVIRONMENT "${uvr_python_env}")
endif ()

# The ParaView plugin (Plugin/): pvpython, pvbatch under MPI, and the paraview GUI, each with
# the plugin built here, under a private Xvfb.
if (UVR_USE_PARAVIEW AND UVR_PVPYTHON_EXECUTABLE AND UVR_PARAVIEW_PLUGIN_DIR)
  find_program(UVR_PVBATCH_EXECUTABLE pvbatch)
  find_program(UVR_PARAVIEW_EXECUTABLE paraview)
  find_program(UVR_MPIEXEC_EXECUTABLE NAMES mpiexec mpirun)
  set(uvr_paraview_env ${uvr_python_env}
    "UVR_PARAVIEW_PLUGIN=${UVR_PARAVIEW_PLUGIN_DIR}/UVR.so")
  # (a) pvpython, the plugin loaded with LoadPlugin(path).
  add_test(NAME paraview.TestParaViewPlugin
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/with-xvfb.sh" "${UVR_PVPYTHON_EXECUTABLE}"
            --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestParaViewPlugin.py")
  set_tests_properties(paraview.TestParaViewPlugin PROPERTIES
    ENVIRONMENT "${uvr_paraview_env}" TIMEOUT 600 LABELS "paraview")
  # (a') pvpython: a moving camera (interactive renders) keeps the volume, the still render is exact.
  add_test(NAME paraview.TestParaViewInteraction
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/with-xvfb.sh" "${UVR_PVPYTHON_EXECUTABLE}"
            --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestParaViewInteraction.py")
  set_tests_properties(paraview.TestParaViewInteraction PROPERTIES
    ENVIRONMENT "${uvr_paraview_env}" TIMEOUT 600 LABELS "paraview")
  # (b) pvbatch on 1 and 2 MPI ranks, the plugin from PV_PLUGIN_PATH on every rank; the driver
  #     is /usr/bin/python3, not pvpython (an MPI singleton cannot start mpiexec).
  if (UVR_PVBATCH_EXECUTABLE AND UVR_MPIEXEC_EXECUTABLE)
    add_test(NAME paraview.TestParaViewMPI
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/with-xvfb.sh" "${UVR_PYTHON_EXECUTABLE}"
              "${CMAKE_CURRENT_SOURCE_DIR}/Python/TestParaViewMPI.py")
    set_tests_properties(paraview.TestParaViewMPI PROPERTIES
      ENVIRONMENT "${uvr_paraview_env};PV_PLUGIN_PATH=${UVR_PARAVIEW_PLUGIN_DIR};UVR_PVBATCH=${UVR_PVBATCH_EXECUTABLE};UVR_MPIEXEC=${UVR_MPIEXEC_EXECUTABLE}"
      TIMEOUT 900 LABELS "paraview;mpi" RUN_SERIAL ON)
  endif ()
  # (c) the paraview GUI, the plugin from PV_PLUGIN_PATH, driven by --script.
  if (UVR_PARAVIEW_EXECUTABLE)
    add_test(NAME paraview.TestParaViewGUI
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/with-xvfb.sh" "${UVR_PARAVIEW_EXECUTABLE}" --dr
              "--script=${CMAKE_CURRENT_SOURCE_DIR}/Python/TestParaViewGUI.py" --exit)
    set_tests_properties(paraview.TestParaViewGUI PROPERTIES
      ENVIRONMENT "${uvr_paraview_env};PV_PLUGIN_PATH=${UVR_PARAVIEW_PLUGIN_DIR}"
      PASS_REGULAR_EXPRESSION "UVR GUI TEST PASSED" TIMEOUT 300 LABELS "paraview;gui")
  endif ()
endif ()

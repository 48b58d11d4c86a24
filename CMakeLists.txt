cmake_minimum_required(VERSION 3.16)
# ParaView's CMake machinery needs C enabled as well as C++.
project(UVR VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")

option(UVR_USE_PARAVIEW "Build against ParaView (and its VTK); OFF builds against a plain VTK >= 9.1" ON)
option(UVR_WRAP_PYTHON "Build the Python package 'uvr'" ON)
option(BUILD_TESTING "Build the tests" ON)
option(BUILD_SHARED_LIBS "Build the UVR modules as shared libraries (the plugin and Python share them)" ON)
option(UVR_ENABLE_SANITIZERS "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UVR_ENABLE_OPENGL "Build UVR::RenderingOpenGL2 (the mapper) and the ParaView plugin; OFF builds the CPU renderers alone, without OpenGL" ON)

if (UVR_ENABLE_SANITIZERS)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif ()

set(uvr_vtk_components
  CommonCore CommonDataModel CommonExecutionModel CommonMath CommonSystem
  FiltersCore FiltersGeneral FiltersGeometry
  IOLegacy IOXML IOParallelXML IOExodus IOImage
  ImagingCore
  RenderingCore)
if (UVR_ENABLE_OPENGL)
  list(APPEND uvr_vtk_components RenderingVolume RenderingOpenGL2)
endif ()

if (UVR_USE_PARAVIEW)
  # Only the components UVR uses: each one pulls its own external dependencies into the configure.
  find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingViews VTKExtensionsCore)
  find_package(VTK REQUIRED COMPONENTS ${uvr_vtk_components} OPTIONAL_COMPONENTS Python WrappingPythonCore)
  # find_package(ParaView) brings in ParaView's own VTK and vtk_module_* commands.
  if (NOT TARGET VTK::CommonCore)
    message(FATAL_ERROR "ParaView was found but its VTK modules were not.")
  endif ()
else ()
  find_package(VTK 9.1 REQUIRED COMPONENTS ${uvr_vtk_components} OPTIONAL_COMPONENTS Python WrappingPythonCore)
endif ()

find_package(TetGen REQUIRED)
find_package(CGAL REQUIRED)

if (UVR_WRAP_PYTHON)
  find_package(Python3 3.7 REQUIRED COMPONENTS Interpreter Development)
  # The Python that sees the VTK we build against; on Debian that is /usr/bin/python3.
  set(UVR_PYTHON_EXECUTABLE "${Python3_EXECUTABLE}" CACHE FILEPATH "Python interpreter for the tools and tests")
  set(UVR_PYTHON_DESTINATION "python")
endif ()

# Tests live beside what they test: each kernel layer's and each module's Testing folder (the
# modules' through vtk_module_build), and Testing/ for the tools, the plugin and the build checks.
if (BUILD_TESTING)
  enable_testing()
  include(uvrTesting)
endif ()

# Plain C++ kernels: no vtkObject, unit-tested on their own; the VTK modules link them privately.
# Three layers, each a target that sees only its own headers and those of the layers it links, so
# the build refuses a kernel that includes a VTK header, or a rendering kernel that includes a
# tetrahedralization kernel: Common/Kernels (the mesh view), Filters/Kernels (tetrahedralization,
# the only users of TetGen and CGAL), Rendering/Kernels (adjacency, ordering, integration, walk).
add_subdirectory(Common/Kernels)
add_subdirectory(Filters/Kernels)
add_subdirectory(Rendering/Kernels)

# VTK's own split: UVR::Rendering (the CPU renderers, the sort) needs no OpenGL;
# UVR::RenderingOpenGL2 holds the mapper.
set(uvr_module_files
  "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/vtk.module")
set(uvr_requested_modules UVR::Filters UVR::Rendering)
if (UVR_ENABLE_OPENGL)
  list(APPEND uvr_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Rendering/OpenGL2/vtk.module")
  list(APPEND uvr_requested_modules UVR::RenderingOpenGL2)
endif ()
if (UVR_WRAP_PYTHON)
  list(APPEND uvr_module_files "${CMAKE_CURRENT_SOURCE_DIR}/Python/vtk.module")
  list(APPEND uvr_requested_modules UVR::PythonPackage)
endif ()
vtk_module_scan(
  MODULE_FILES      ${uvr_module_files}
  REQUEST_MODULES   ${uvr_requested_modules}
  PROVIDES_MODULES  uvr_modules
  ENABLE_TESTS      ${BUILD_TESTING})

vtk_module_build(
  MODULES             ${uvr_modules}
  INSTALL_HEADERS     ON
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/uvr"
  TEST_DIRECTORY_NAME Testing)

if (UVR_WRAP_PYTHON)
  vtk_module_wrap_python(
    MODULES             ${uvr_modules}
    TARGET              UVR::Python
    PYTHON_PACKAGE      uvr
    MODULE_DESTINATION  "${UVR_PYTHON_DESTINATION}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    INSTALL_HEADERS     OFF
    BUILD_STATIC        OFF)
endif ()

if (UVR_WRAP_PYTHON)
  add_subdirectory(Apps)
endif ()

if (UVR_USE_PARAVIEW AND UVR_ENABLE_OPENGL)
  # The plugin lands in <build>/lib/paraview-X.Y/plugins/UVR/UVR.so (PV_PLUGIN_PATH).
  paraview_plugin_scan(
    PLUGIN_FILES      "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS  uvr_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  paraview_plugin_build(
    PLUGINS              ${uvr_plugins}
    LIBRARY_SUBDIRECTORY "paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins"
    PLUGINS_FILE_NAME    "uvr.plugins.xml"
    TARGET               uvr_paraview_plugins)
  set(UVR_PARAVIEW_PLUGIN_DIR
    "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/paraview-${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}/plugins/UVR")
endif ()

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()

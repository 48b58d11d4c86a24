# The pure-Python part of the 'uvr' package (module UVR::PythonPackage), beside the wrapped
# modules.
set(uvr_python_files
  __init__.py
  __main__.py
  data.py
  scene.py
  tools/__init__.py
  tools/bench.py
  tools/cellwalk_scaling.py
  tools/interaction_bench.py
  tools/native_bench.py
  tools/render.py
  tools/sort_bench.py
  tools/split_bench.py
  pyvista.py)
# VTK's way for a pure-Python package: copied into the build's package folder at build time and
# installed beside the wrapped modules.
list(TRANSFORM uvr_python_files PREPEND "uvr/")
vtk_module_add_python_package(UVR::PythonPackage
  PACKAGE            uvr
  FILES              ${uvr_python_files}
  MODULE_DESTINATION "${UVR_PYTHON_DESTINATION}")
vtk_module_add_python_module(UVR::PythonPackage
  PACKAGES uvr)

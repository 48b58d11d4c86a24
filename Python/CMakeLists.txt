# The pure-Python part of the 'uvr' package, beside the wrapped modules in the build tree.
set(uvr_python_files
  __init__.py
  __main__.py
  data.py
  scene.py
  tools/__init__.py
  tools/bench.py
  tools/cellwalk_scaling.py
  tools/interaction_bench.py
  tools/render.py
  tools/sort_bench.py
  tools/split_bench.py)
set(uvr_python_dir "${CMAKE_BINARY_DIR}/${UVR_PYTHON_DESTINATION}/uvr")
foreach (file IN LISTS uvr_python_files)
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/uvr/${file}" "${uvr_python_dir}/${file}" COPYONLY)
  get_filename_component(subdir "${file}" DIRECTORY)
  install(FILES "${CMAKE_CURRENT_SOURCE_DIR}/uvr/${file}" DESTINATION "${UVR_PYTHON_DESTINATION}/uvr/${subdir}")
endforeach ()

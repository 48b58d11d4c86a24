# The pure-Python part of the 'uvr' package, beside the wrapped modules in the build tree.
set(uvr_python_files
  __init__.py
  data.py
  scene.py)
set(uvr_python_dir "${CMAKE_BINARY_DIR}/${UVR_PYTHON_DESTINATION}/uvr")
foreach (file IN LISTS uvr_python_files)
  configure_file("${CMAKE_CURRENT_SOURCE_DIR}/uvr/${file}" "${uvr_python_dir}/${file}" COPYONLY)
endforeach ()
list(TRANSFORM uvr_python_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/uvr/")
install(FILES ${uvr_python_files} DESTINATION "${UVR_PYTHON_DESTINATION}/uvr")

# uvr-render and uvr-bench: Python programs over the uvr package, started by a
# small wrapper in the build's bin/ that points Python at this build.
set(UVR_PYTHON_DIR "${CMAKE_BINARY_DIR}/${UVR_PYTHON_DESTINATION}")
foreach (tool IN ITEMS render bench)
  set(UVR_TOOL_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/uvr_${tool}.py")
  configure_file(uvr-tool.sh.in "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/uvr-${tool}" @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
endforeach ()

# One launcher a tool of uvr.tools (python3 -m uvr <tool>), in the build's bin/ and installed:
# each finds the package beside itself (<bin>/../python), so the same script serves both trees.
foreach (tool IN ITEMS render bench sort-bench split-bench cellwalk-scaling interaction-bench native-bench)
  set(UVR_TOOL "${tool}")
  configure_file(uvr-tool.sh.in "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/uvr-${tool}" @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  install(PROGRAMS "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/uvr-${tool}" DESTINATION "${CMAKE_INSTALL_BINDIR}")
endforeach ()

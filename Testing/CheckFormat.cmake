# Fails when clang-format (CLANG_FORMAT) would change a C++ file of the project (SOURCE_DIR):
# the style of .clang-format, applied once to all of them, holds for every file since.
file(GLOB_RECURSE files
  "${SOURCE_DIR}/Common/*.h" "${SOURCE_DIR}/Common/*.cxx"
  "${SOURCE_DIR}/Filters/*.h" "${SOURCE_DIR}/Filters/*.cxx"
  "${SOURCE_DIR}/Rendering/*.h" "${SOURCE_DIR}/Rendering/*.cxx"
  "${SOURCE_DIR}/Plugin/*.h" "${SOURCE_DIR}/Plugin/*.cxx"
  "${SOURCE_DIR}/Testing/Cxx/*.h" "${SOURCE_DIR}/Testing/Cxx/*.cxx")
execute_process(COMMAND "${CLANG_FORMAT}" --dry-run -Werror ${files}
  RESULT_VARIABLE result ERROR_VARIABLE messages)
if (NOT result EQUAL 0)
  message(FATAL_ERROR "clang-format would change these files (run clang-format -i on them):\n${messages}")
endif ()
list(LENGTH files count)
message(STATUS "${count} C++ files formatted as .clang-format says")

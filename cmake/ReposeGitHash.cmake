# Run at build time (cmake -P, from core/CMakeLists.txt), not at configure time, so that the run log
# and every output name the commit the binary was built from: writes OUT defining REPOSE_GIT_HASH
# as the short hash, with "-dirty" when tracked files differ from that commit, or "unknown" outside
# a git checkout. OUT is rewritten only when its text changes, so an unchanged commit rebuilds
# nothing.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE hash OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT hash)
  set(hash "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY "${SOURCE_DIR}"
                  OUTPUT_VARIABLE changes ERROR_QUIET)
  if(changes)
    string(APPEND hash "-dirty")
  endif()
endif()
file(WRITE "${OUT}.tmp" "#define REPOSE_GIT_HASH \"${hash}\"\n")
execute_process(COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${OUT}.tmp" "${OUT}")
file(REMOVE "${OUT}.tmp")

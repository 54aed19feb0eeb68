# Run at build time (cmake -P) by the cmgatlas_build_info target: writes OUT, a C++ file that defines what the stage
# cache and the run history need to know about this build, and touches it only when its text changes.
#   cmgatlas::build_source_hash(): SHA-256 over the path and content of every file that determines the program's
#     results (the folders in SOURCE_DIRS and the top-level CMakeLists.txt); a change elsewhere (README, docs, tests)
#     keeps it, and with it the stage cache.
#   cmgatlas::build_git_commit(): the checked-out commit (12 hex digits), "-dirty" when those files differ from it,
#     or "unknown" outside a git work tree.
#   cmgatlas::build_configuration_hash(): SHA-256 of CONFIGURATION, the compiler, its flags, the build type, the
#     sanitizer options and the library versions: a build that may compute other bits does not share cache entries.
# Inputs: SOURCE_ROOT, SOURCE_DIRS (a ;-list relative to it, passed as a |-list), CONFIGURATION, OUT.
string(REPLACE "|" ";" dirs "${SOURCE_DIRS}")
set(files "${SOURCE_ROOT}/CMakeLists.txt")
foreach(d IN LISTS dirs)
  file(GLOB_RECURSE found LIST_DIRECTORIES false "${SOURCE_ROOT}/${d}/*")
  list(APPEND files ${found})
endforeach()
list(SORT files)
set(manifest "")
foreach(f IN LISTS files)
  file(SHA256 "${f}" h)
  file(RELATIVE_PATH rel "${SOURCE_ROOT}" "${f}")
  string(APPEND manifest "${rel} ${h}\n")
endforeach()
string(SHA256 source_hash "${manifest}")
string(SHA256 configuration_hash "${CONFIGURATION}")

set(commit "unknown")
find_program(GIT git)
if(GIT)
  execute_process(COMMAND "${GIT}" rev-parse --short=12 HEAD WORKING_DIRECTORY "${SOURCE_ROOT}"
                  OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND head)
    set(commit "${head}")
    execute_process(COMMAND "${GIT}" diff --quiet HEAD -- CMakeLists.txt ${dirs} WORKING_DIRECTORY "${SOURCE_ROOT}"
                    RESULT_VARIABLE dirty ERROR_QUIET)
    if(NOT dirty EQUAL 0)
      set(commit "${commit}-dirty")
    endif()
  endif()
endif()

set(text "// Generated at build time by cmake/build_info.cmake; do not edit.
#include \"atlas/build_info.h\"

namespace cmgatlas {
const char* build_source_hash() { return \"${source_hash}\"; }
const char* build_git_commit() { return \"${commit}\"; }
const char* build_configuration_hash() { return \"${configuration_hash}\"; }
}  // namespace cmgatlas
")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()

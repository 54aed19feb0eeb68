#pragma once

#include "cmgatlas/version.h"  // kVersion, the version the CLI prints

namespace cmgatlas {

/// What this build is, generated at build time by cmake/build_info.cmake (see there).

/// SHA-256 over the files that determine the program's results (src/, render/, reports/, assets/, cmake/ and the
/// top-level CMakeLists.txt): part of every stage cache key, so that a change to them, and to nothing else, clears it.
const char* build_source_hash();

/// SHA-256 of the compiler, its flags, the build type, the sanitizer options and the library versions: part of every
/// stage cache key too, so that a sanitizer or another compiler's build does not read this one's results.
const char* build_configuration_hash();

/// The commit the build was made from (12 hex digits, "-dirty" when those files differ from it), or "unknown".
const char* build_git_commit();

}  // namespace cmgatlas

cmake_minimum_required(VERSION 3.25)
project(cmgatlas VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 by default (CMake's Release is -O3): the project's stated default.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "" FORCE)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

# Sanitizer and fuzzing builds (scripts/test.sh makes one in build-asan with clang++-14, -O1 -g). Both apply to the
# project's own targets only: the options are set for this directory and its subdirectories, not for imported ones.
option(CMGATLAS_SANITIZE "Build with AddressSanitizer, UndefinedBehaviorSanitizer and libstdc++ assertions" OFF)
option(CMGATLAS_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang only)" OFF)
if(CMGATLAS_SANITIZE)
  # The ignore list leaves uninstrumented only what is listed there: code of system headers with a known defect.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                      -D_GLIBCXX_ASSERTIONS
                      -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/tests/sanitizers/ubsan_ignorelist.txt)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CMGATLAS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CMGATLAS_FUZZ needs clang (libFuzzer), e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage instrumentation for the fuzzer in every library; the harnesses alone link libFuzzer (fuzz/).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(cxxopts REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(SQLite3 REQUIRED)

include(cmake/embed.cmake)

# cmgatlas::version: the header <cmgatlas/version.h> with cmgatlas::kVersion, generated from project(VERSION) into the
# build tree, for `cmgatlas --version` and the report metadata.
if(NOT PROJECT_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "project(cmgatlas VERSION ${PROJECT_VERSION}): expected MAJOR.MINOR.PATCH")
endif()
configure_file(cmake/version.h.in "${PROJECT_BINARY_DIR}/generated/cmgatlas/version.h" @ONLY)
add_library(cmgatlas_version INTERFACE)
add_library(cmgatlas::version ALIAS cmgatlas_version)
target_include_directories(cmgatlas_version INTERFACE "${PROJECT_BINARY_DIR}/generated")

# Before the dependencies: CGAL's CMake config declares BUILD_TESTING with a default of OFF.
include(CTest)

add_subdirectory(src)
add_subdirectory(render)
add_subdirectory(reports)
# The Python module of the agility model (python/), for the system Python: not in the sanitizer or fuzz builds, whose
# instrumented code an uninstrumented interpreter cannot load.
option(CMGATLAS_PYTHON "Build the Python module cmgatlas (python/; pybind11)" ON)
if(CMGATLAS_PYTHON AND NOT CMGATLAS_SANITIZE AND NOT CMGATLAS_FUZZ)
  add_subdirectory(python)
endif()

if(BUILD_TESTING)
  find_package(doctest REQUIRED)
  add_subdirectory(tests)
endif()
if(CMGATLAS_FUZZ)
  add_subdirectory(fuzz)
endif()

cmake_minimum_required(VERSION 3.25)
project(lasyn VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

# LASYN_FUZZ builds the whole tree under AddressSanitizer and UndefinedBehaviorSanitizer, with
# libFuzzer's coverage instrumentation, and adds the libFuzzer targets; it needs clang. ci/test
# runs the unit tests and the fuzz targets in that build.
option(LASYN_FUZZ "Build everything sanitized, and the libFuzzer targets (clang only)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# CI turns warnings into errors; off by default so that a user's newer compiler, with warnings
# this tree has never met, still builds ci/demo.
option(LASYN_WERROR "Treat compiler warnings as errors" OFF)
if(LASYN_WERROR)
  add_compile_options(-Werror)
endif()
add_compile_definitions(LASYN_VERSION="${PROJECT_VERSION}")

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)

if(LASYN_FUZZ)
  set(LASYN_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined)
  # Line tables are all a sanitizer report needs, and they build the whole tree much faster
  # than full debug information.
  add_compile_options(${LASYN_SANITIZE} -fsanitize=fuzzer-no-link -gline-tables-only)
  add_link_options(${LASYN_SANITIZE})
endif()

# Includes name a file by its path from the top of the tree (render/avatar/..., synth/...),
# with src/ the one root for what lives under it (formats/bvh.hpp).
include_directories(${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)

# lasyn_library(NAME DIR [PUBLIC ...] [PRIVATE ...]): lasyn_NAME from DIR/*.cpp (relative to the
# calling CMakeLists.txt), linking what follows. The global property lasyn_library_in_FOLDER
# names the library of each folder (src/ left out: formats, synth, render/rig), so that
# tests/unit/FOLDER can link it.
function(lasyn_library name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  add_library(lasyn_${name} STATIC ${sources})
  target_link_libraries(lasyn_${name} ${ARGN})
  cmake_path(ABSOLUTE_PATH dir BASE_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} NORMALIZE
    OUTPUT_VARIABLE folder)
  cmake_path(RELATIVE_PATH folder BASE_DIRECTORY ${PROJECT_SOURCE_DIR})
  string(REGEX REPLACE "^src/|/$" "" folder ${folder})
  set_property(GLOBAL PROPERTY lasyn_library_in_${folder} lasyn_${name})
endfunction()

enable_testing()
add_subdirectory(src)
add_subdirectory(render)
add_subdirectory(synth)
# ci/demo builds the program alone, without the test frameworks installed.
option(LASYN_TESTS "Build the tests and benchmarks (needs GoogleTest and Google Benchmark)" ON)
if(LASYN_TESTS)
  add_subdirectory(tests)
endif()

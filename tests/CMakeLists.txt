# Tests are grouped by ctest label: `ctest -L unit` runs the fast ones alone.

if(LASYN_FUZZ)
  # One libFuzzer binary per parser, each run by ctest for a bounded time from its seed files.
  set(LASYN_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under ctest")
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS fuzz/*_fuzz.cpp)
  foreach(source ${FUZZ_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE lasyn_formats lasyn_rig)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/${name})
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus/${name})
    add_test(NAME ${name}
      COMMAND ${name} -max_total_time=${LASYN_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
              -print_final_stats=1 ${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus/${name} ${seeds})
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600
      ENVIRONMENT LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/fuzz/lsan.supp)
  endforeach()
  return()
endif()

find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(embree 3 REQUIRED)  # the render benchmark's raw Embree reference
find_package(assimp REQUIRED)
include(GoogleTest)

# One executable per test file, named after it: unit/bvh_test.cpp -> unit_bvh_test.
# Unit tests are fast and self-contained; integration tests run stages and the lasyn program
# and compare against reference tools (assimp, SPTK, ...).
function(lasyn_add_tests kind)
  file(GLOB sources CONFIGURE_DEPENDS ${kind}/*_test.cpp)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    set(target ${kind}_${name})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE lasyn_run lasyn_demo_corpus lasyn_corpus_stats lasyn_prepare lasyn_train lasyn_synthesis lasyn_stimuli lasyn_report lasyn_raytracer assimp::assimp GTest::gtest_main GTest::gmock)
    target_compile_definitions(${target} PRIVATE
      LASYN_BINARY="$<TARGET_FILE:lasyn>"
      LASYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      LASYN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
    add_dependencies(${target} lasyn)
    gtest_discover_tests(${target} TEST_PREFIX ${target}. PROPERTIES LABELS ${kind} DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()
lasyn_add_tests(unit)
lasyn_add_tests(integration)

# The render library's tests link it alone, as it depends on nothing but the core:
# unit/render/mesh_test.cpp -> unit_render_mesh_test.
file(GLOB RENDER_TEST_SOURCES CONFIGURE_DEPENDS unit/render/*_test.cpp)
foreach(source ${RENDER_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  set(target unit_render_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE lasyn_avatar lasyn_rig lasyn_film lasyn_video lasyn_raytracer GTest::gtest_main GTest::gmock)
  target_compile_definitions(${target} PRIVATE
    LASYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LASYN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${target} TEST_PREFIX ${target}. PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endforeach()

# Benchmarks: measure and print; never part of the pass/fail suite.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)
foreach(source ${BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE lasyn_run lasyn_demo_corpus lasyn_corpus_stats lasyn_prepare lasyn_train lasyn_synthesis lasyn_stimuli lasyn_report lasyn_raytracer assimp::assimp benchmark::benchmark embree)
endforeach()

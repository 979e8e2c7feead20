# Tests are grouped by ctest label: unit, integration and fuzz. The ordinary build makes and runs
# the unit and integration tests and makes the benchmarks; the sanitizer build (LASYN_FUZZ)
# makes and runs the unit tests and the fuzz targets only (ci/test), which saves CI the time of
# compiling the rest a second time under the sanitizers.
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(embree 3 REQUIRED)  # the render benchmark's raw Embree reference
find_package(assimp REQUIRED)

# lasyn_gtest(TARGET LABEL): TARGET is one ctest test, run whole, so that a suite's shared
# fixture (a prepared corpus, a trained voice, a rendered batch) is built once per executable
# instead of once per test, as per-test discovery would; GoogleTest still reports every test.
function(lasyn_gtest target label)
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES LABELS ${label} TIMEOUT 1500
    ENVIRONMENT "${LASYN_SANITIZER_ENVIRONMENT}")
endfunction()

# What the tests share: scratch directories, running commands, the oracles and what to do when
# one is missing (LASYN_REQUIRE_ORACLES), readers of what the oracles write.
lasyn_library(test_support support PUBLIC lasyn_formats GTest::gtest GTest::gmock
  PRIVATE lasyn_face lasyn_film PkgConfig::HTTPLIB)
target_compile_definitions(lasyn_test_support PRIVATE
  LASYN_BINARY="$<TARGET_FILE:lasyn>"
  LASYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LASYN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

# Under the sanitizers, leaks inside system libraries that lasyn cannot mend are suppressed by
# name (lsan.supp says which and why).
set(LASYN_SANITIZER_ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")

add_subdirectory(unit)

if(NOT LASYN_FUZZ)
# Integration tests run stages, the lasyn program and the reference tools (assimp, SPTK, ...);
# they link what they use. One executable per file: integration/cli_test.cpp ->
# integration_cli_test.
file(GLOB INTEGRATION_SOURCES CONFIGURE_DEPENDS integration/*_test.cpp)
foreach(source ${INTEGRATION_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  set(target integration_${name})
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE lasyn_run lasyn_demo_corpus lasyn_corpus_stats
    lasyn_prepare lasyn_train lasyn_synthesis lasyn_stimuli lasyn_report lasyn_raytracer
    lasyn_study lasyn_analysis lasyn_test_support assimp::assimp PkgConfig::HTTPLIB
    GTest::gtest_main)
  add_dependencies(${target} lasyn)
  lasyn_gtest(${target} integration)
endforeach()

# Benchmarks: measure and print; never part of the pass/fail suite.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)
foreach(source ${BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE lasyn_run lasyn_demo_corpus lasyn_corpus_stats
    lasyn_prepare lasyn_train lasyn_synthesis lasyn_stimuli lasyn_report lasyn_raytracer
    lasyn_study lasyn_analysis lasyn_test_support assimp::assimp benchmark::benchmark embree)
endforeach()

else()
# One libFuzzer binary per parser, each run by ctest for a bounded time from its seed files.
  set(LASYN_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs under ctest")
  file(GLOB FUZZ_SOURCES CONFIGURE_DEPENDS fuzz/*_fuzz.cpp)
  foreach(source ${FUZZ_SOURCES})
    get_filename_component(name ${source} NAME_WE)
    add_executable(${name} ${source})
    target_link_libraries(${name} PRIVATE lasyn_formats lasyn_rig lasyn_study lasyn_analysis)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/${name})
    file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus/${name})
    add_test(NAME ${name}
      COMMAND ${name} -max_total_time=${LASYN_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
              -print_final_stats=1 ${CMAKE_CURRENT_BINARY_DIR}/fuzz-corpus/${name} ${seeds})
    set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 600
      ENVIRONMENT "${LASYN_SANITIZER_ENVIRONMENT}")
  endforeach()
endif()

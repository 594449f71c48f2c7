# Helpers every module uses to declare its tests and benchmarks (host only).
if(CMAKE_CROSSCOMPILING)
  return()
endif()

if(CDPR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CDPR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# cdpr_quadmath: __float128 and libquadmath for the tests' higher-precision references. quadmath.h is in gcc's
# own include folder, which clang (the sanitizer build) does not search: it comes last for clang.
add_library(cdpr_quadmath INTERFACE)
target_link_libraries(cdpr_quadmath INTERFACE quadmath)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  execute_process(COMMAND gcc -print-file-name=include OUTPUT_VARIABLE cdpr_gcc_include
                  OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE cdpr_gcc_result)
  if(NOT cdpr_gcc_result EQUAL 0 OR NOT EXISTS "${cdpr_gcc_include}/quadmath.h")
    message(FATAL_ERROR "quadmath.h not found in gcc's include folder '${cdpr_gcc_include}' (install g++)")
  endif()
  target_compile_options(cdpr_quadmath INTERFACE -idirafter "${cdpr_gcc_include}")
endif()

# cdpr_add_gtest(<name> SOURCES <files...> LIBS <targets...> [PREFIX <text>] [COST <seconds>]): one GoogleTest
# executable, its cases discovered into CTest (named PREFIX + Suite.Case, so that `ctest -R PREFIX` selects a
# module). COST, about a case's longest time, makes a clean clone's first ctest start those cases first (later
# runs use CTest's measured costs): a minutes-long case started last would run alone at the end of a -j2 run.
function(cdpr_add_gtest name)
  if(NOT CDPR_BUILD_TESTS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "PREFIX;COST" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} cdpr_warnings GTest::gtest GTest::gmock GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${ARG_PREFIX}" PROPERTIES LABELS "${ARG_LABELS}"
    COST ${ARG_COST})
endfunction()

# cdpr_add_benchmark(<name> SOURCES <files...> LIBS <targets...>): a Google Benchmark executable (not a test).
function(cdpr_add_benchmark name)
  if(NOT CDPR_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} cdpr_warnings benchmark::benchmark benchmark::benchmark_main)
endfunction()

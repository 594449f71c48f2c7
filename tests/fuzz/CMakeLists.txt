# libFuzzer targets (clang only): configure with the `fuzz` preset. Each target runs under ASan + UBSan.
# Bounded runs are CTest tests of that preset; scripts/fuzz_long.sh does the long runs.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  return()
endif()

set(CDPR_FUZZ_SECONDS 10 CACHE STRING "Seconds per fuzz target in the bounded CTest run")

function(cdpr_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} cdpr_warnings)
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  # The checked-in corpus is read, never written, by the bounded run: new inputs go to a scratch folder.
  add_test(NAME fuzz_${name}
           COMMAND sh -c "mkdir -p scratch_${name} && $<TARGET_FILE:${name}> -max_total_time=${CDPR_FUZZ_SECONDS} -print_final_stats=1 scratch_${name} ${corpus}")
endfunction()

cdpr_add_fuzzer(cable_model SOURCES cable_model_fuzz.cc LIBS cdpr_cable)

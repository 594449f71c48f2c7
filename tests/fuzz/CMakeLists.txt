# libFuzzer targets, built with CDPR_FUZZ (the host-asan preset: clang, every library with ASan + UBSan and the
# fuzzer's coverage instrumentation, see CMakeLists.txt), so that a library's own code is both checked and
# explored. Bounded runs are CTest tests fuzz_* of that build (run with its suite, or alone with
# `cmake --workflow --preset fuzz`); scripts/fuzz_long.sh does the long runs. docs/reliability.md lists the
# properties each target checks.
if(NOT CDPR_FUZZ)
  return()
endif()

set(CDPR_FUZZ_SECONDS 10 CACHE STRING "Seconds per fuzz target in the bounded CTest run")

# cdpr_add_fuzzer(<name> SOURCES .. LIBS .. [DICT <file>]): the executable <name>, its corpus in
# corpus/<name>/, and the CTest test fuzz_<name> (CDPR_FUZZ_SECONDS of fuzzing from that corpus).
function(cdpr_add_fuzzer name)
  cmake_parse_arguments(ARG "" "DICT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} cdpr_warnings)
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  set(dict "")
  if(ARG_DICT)
    set(dict "-dict=${CMAKE_CURRENT_SOURCE_DIR}/${ARG_DICT}")
  endif()
  # The checked-in corpus is read, never written, by the bounded run: new inputs go to a scratch folder.
  # -timeout: one input taking longer than that is a finding (a solver that does not terminate).
  add_test(NAME fuzz_${name}
           COMMAND sh -c "mkdir -p scratch_${name} && $<TARGET_FILE:${name}> -max_total_time=${CDPR_FUZZ_SECONDS} -timeout=10 -print_final_stats=1 ${dict} scratch_${name} ${corpus}")
endfunction()

cdpr_add_fuzzer(cable_model SOURCES cable_model_fuzz.cc LIBS cdpr_cable)
cdpr_add_fuzzer(protocol_decoder SOURCES protocol_decoder_fuzz.cc LIBS cdpr_protocol)
cdpr_add_fuzzer(catenary_solvers SOURCES catenary_fuzz.cc LIBS cdpr_catenary)
cdpr_add_fuzzer(forward_statics SOURCES forward_statics_fuzz.cc LIBS cdpr_statics)
cdpr_add_fuzzer(robot_model_loader SOURCES robot_model_fuzz.cc LIBS cdpr_robot DICT json.dict)
cdpr_add_fuzzer(scenario_loader SOURCES scenario_fuzz.cc LIBS cdpr_sim_lib DICT json.dict)
cdpr_add_fuzzer(pil_link_parser SOURCES pil_link_parser_fuzz.cc LIBS cdpr_pil_link)

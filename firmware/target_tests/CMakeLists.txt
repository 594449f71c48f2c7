# Test and benchmark images run under QEMU mps2-an386, or mps2-an385 for the Cortex-M3 (cross builds only).

# The cable model's test vectors, generated at build time by a host tool (tests/target/<gen>.cc) from the
# literal formulas in __float128. Built with the host's C++ compiler: the cross build needs g++ and
# libquadmath (scripts/setup.sh installs g++). Sets <out_var> to the generated <gen minus _gen>.inc.
find_program(CDPR_HOST_CXX NAMES g++ c++ REQUIRED)
function(cdpr_add_generated_vectors gen points out_var)
  string(REGEX REPLACE "_gen$" "" stem "${gen}")
  set(gen_exe "${CMAKE_CURRENT_BINARY_DIR}/${gen}")
  set(inc "${CMAKE_CURRENT_BINARY_DIR}/generated/${stem}.inc")
  add_custom_command(
    OUTPUT "${gen_exe}"
    COMMAND "${CDPR_HOST_CXX}" -std=c++17 -O2 -ffp-contract=off -fno-math-errno -Wall -Wextra -Werror
            -I "${PROJECT_SOURCE_DIR}/firmware/cable/public" -I "${PROJECT_SOURCE_DIR}/firmware/cable_fixed/public"
            -I "${PROJECT_SOURCE_DIR}/firmware/fixed_point/public" -I "${PROJECT_SOURCE_DIR}/tests/support/public"
            -MD -MF "${gen_exe}.d"
            "${PROJECT_SOURCE_DIR}/tests/target/${gen}.cc" -o "${gen_exe}" -lquadmath
    DEPENDS "${PROJECT_SOURCE_DIR}/tests/target/${gen}.cc"
    DEPFILE "${gen_exe}.d"
    COMMENT "Building the host generator ${gen}"
    VERBATIM)
  add_custom_command(
    OUTPUT "${inc}"
    COMMAND "${CMAKE_COMMAND}" -E make_directory "${CMAKE_CURRENT_BINARY_DIR}/generated"
    COMMAND "${gen_exe}" ${points} "${inc}"
    DEPENDS "${gen_exe}"
    COMMENT "Generating ${stem}.inc (__float128 literal formulas)"
    VERBATIM)
  set(${out_var} "${inc}" PARENT_SCOPE)
endfunction()

if(CDPR_QEMU_MACHINE STREQUAL "mps2-an385")
  include(cortex_m3_images.cmake)  # the Cortex-M3 (no FPU) images: the fixed-point cable model
  return()
endif()

# A PASS_REGULAR_EXPRESSION makes CTest ignore the exit status: the runner's report of it is matched too.
cdpr_add_target_image(board_console_test SOURCES board_console_test.cc
  RUN_TEST_PROPERTIES PASS_REGULAR_EXPRESSION
  "unsigned 18446744073709551615\nsigned -9223372036854775808\nratio 123.45 0.667\nsci -1.2345678e-05 1.00e\\+01 0.0e\\+00 6.02214076e\\+23\nstack [0-9]+ of 16384.*qemu_run: exit status 0\n")

# The runner must hand the image's status through: 42 in, 42 out.
cdpr_add_target_image(exit_status_test SOURCES exit_status_test.cc NO_RUN)
add_test(NAME target.exit_status_test
         COMMAND sh -c "\"$0\" --timeout 20 \"$1\"; test $? -eq 42" "${CDPR_QEMU_RUN}" "$<TARGET_FILE:exit_status_test>")
set_tests_properties(target.exit_status_test PROPERTIES TIMEOUT 30 LABELS qemu)

# A fault ends the run with the board's kExitFatalException (100) and says so.
cdpr_add_target_image(fault_exit_test SOURCES fault_exit_test.cc NO_RUN)
add_test(NAME target.fault_exit_test
         COMMAND sh -c "out=$(\"$0\" --timeout 20 \"$1\" 2>&1); rc=$?; echo \"$out\"; test $rc -eq 100 && echo \"$out\" | grep -q 'board: fatal exception: hardfault'"
                 "${CDPR_QEMU_RUN}" "$<TARGET_FILE:fault_exit_test>")
set_tests_properties(target.fault_exit_test PROPERTIES TIMEOUT 30 LABELS qemu)

# The float model's vectors (tests/target/cable_vectors_gen.cc).
set(CDPR_VECTOR_POINTS_PER_CABLE 5000 CACHE STRING "Sampled envelope points per cable in the on-target vectors")
cdpr_add_generated_vectors(cable_vectors_gen ${CDPR_VECTOR_POINTS_PER_CABLE} vectors_inc)
cdpr_add_target_image(cable_vectors_test SOURCES cable_vectors_test.cc "${vectors_inc}" LIBS cdpr_cable_literal TIMEOUT 120)
target_include_directories(cable_vectors_test PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated"
                           "${CMAKE_CURRENT_SOURCE_DIR}")

# Footprint of the model in an image of its own (its size is printed at link time).
cdpr_add_target_image(cable_minimal_image SOURCES cable_minimal_image.cc LIBS cdpr_cable TIMEOUT 20)

# Instruction counts per cable evaluation (scripts/insns_benchmark.sh runs it; the test below checks the goal
# on the deterministic counts, never on wall-clock time).
cdpr_add_target_image(cable_insns_benchmark SOURCES cable_insns_benchmark.cc LIBS cdpr_cable_literal NO_RUN)
target_include_directories(cable_insns_benchmark PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
set(CDPR_INSNS_MAX_OURS "150" CACHE STRING
    "target.cable_insns_benchmark fails when ours exceeds it (goal: 150; the measured count: docs/cable_model_numerics.md)")
set(CDPR_INSNS_MIN_RATIO "6" CACHE STRING
    "target.cable_insns_benchmark fails when literal / ours is below it (goal: 6; the measured ratio: docs/cable_model_numerics.md)")
set(insns_goal_args --min-ratio ${CDPR_INSNS_MIN_RATIO})
if(CDPR_INSNS_MAX_OURS)
  list(APPEND insns_goal_args --max-ours ${CDPR_INSNS_MAX_OURS})
endif()
add_test(NAME target.cable_insns_benchmark
         COMMAND "${PROJECT_SOURCE_DIR}/scripts/insns_benchmark.sh" --no-build --build-dir "${CMAKE_BINARY_DIR}"
                 ${insns_goal_args})
set_tests_properties(target.cable_insns_benchmark PROPERTIES TIMEOUT 90 LABELS "qemu;benchmark")

# No heap, the negative side: images that allocate must fail to link (the toolchain wraps malloc, free,
# _sbrk, ... to undefined symbols), and check_no_heap.sh must flag an object that references the heap.
foreach(kind malloc new)
  cdpr_add_target_image(heap_use_${kind}_image SOURCES heap_use_${kind}.cc EXCLUDE_FROM_ALL)
  add_test(NAME target.heap_use_${kind}_fails_to_link
           COMMAND "${CMAKE_COMMAND}" --build "${CMAKE_BINARY_DIR}" --target heap_use_${kind}_image -j 1)
  set_tests_properties(target.heap_use_${kind}_fails_to_link PROPERTIES
    PASS_REGULAR_EXPRESSION "undefined reference to `__wrap_malloc'" LABELS "no_heap" TIMEOUT 120)
endforeach()
add_library(heap_use_new_object OBJECT heap_use_new.cc)
add_test(NAME target.check_no_heap_flags_heap_use
         COMMAND "${CDPR_CHECK_NO_HEAP}" $<TARGET_OBJECTS:heap_use_new_object>)
set_tests_properties(target.check_no_heap_flags_heap_use PROPERTIES WILL_FAIL TRUE LABELS "no_heap")

# Cortex-M3 images (no FPU, -mfloat-abi=soft, QEMU mps2-an385): the fixed-point cable model.
#   target.cable_fixed_vectors_test       the model against generated vectors, bit-identical to the host
#   target.cable_fixed_minimal_image      the model + board, the footprint; .no_float proves no float code
#   target.cable_softfloat_minimal_image  the float model soft-float on the same core, the size baseline;
#                                         its .no_float check must fail (the check's negative control)
#   target.cable_fixed_insns_benchmark    fixed vs float soft-float vs literal soft-float instructions
set(CDPR_FIXED_VECTOR_POINTS_PER_CABLE 2000 CACHE STRING "Sampled envelope points per cable in the fixed-point vectors")
cdpr_add_generated_vectors(cable_fixed_vectors_gen ${CDPR_FIXED_VECTOR_POINTS_PER_CABLE} fixed_vectors_inc)
cdpr_add_target_image(cable_fixed_vectors_test SOURCES cable_fixed_vectors_test.cc "${fixed_vectors_inc}"
                      LIBS cdpr_cable_fixed TIMEOUT 60)
target_include_directories(cable_fixed_vectors_test PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated"
                           "${CMAKE_CURRENT_SOURCE_DIR}")

cdpr_add_target_image(cable_fixed_minimal_image SOURCES cable_fixed_minimal_image.cc LIBS cdpr_cable_fixed TIMEOUT 20)
cdpr_add_target_image(cable_softfloat_minimal_image SOURCES cable_minimal_image.cc LIBS cdpr_cable TIMEOUT 20)

set(CDPR_CHECK_NO_FLOAT "${PROJECT_SOURCE_DIR}/scripts/check_no_float.sh")
foreach(image cable_fixed_minimal_image cable_fixed_vectors_test)
  add_test(NAME target.${image}.no_float COMMAND "${CDPR_CHECK_NO_FLOAT}" "$<TARGET_FILE:${image}>")
  set_tests_properties(target.${image}.no_float PROPERTIES LABELS "no_float")
endforeach()
add_test(NAME target.check_no_float_flags_softfloat_image
         COMMAND "${CDPR_CHECK_NO_FLOAT}" "$<TARGET_FILE:cable_softfloat_minimal_image>")
set_tests_properties(target.check_no_float_flags_softfloat_image PROPERTIES WILL_FAIL TRUE LABELS "no_float")

cdpr_add_target_image(cable_fixed_insns_benchmark SOURCES cable_fixed_insns_benchmark.cc
                      LIBS cdpr_cable_fixed cdpr_cable_literal NO_RUN)
target_include_directories(cable_fixed_insns_benchmark PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
set(CDPR_INSNS_MAX_FIXED "400" CACHE STRING
    "target.cable_fixed_insns_benchmark fails when fixed exceeds it (goal: 400)")
set(CDPR_INSNS_MIN_SOFT_RATIO "5" CACHE STRING
    "target.cable_fixed_insns_benchmark fails when softfloat / fixed is below it (goal: 5)")
add_test(NAME target.cable_fixed_insns_benchmark
         COMMAND "${PROJECT_SOURCE_DIR}/scripts/insns_benchmark.sh" --core cortex-m3 --no-build
                 --build-dir "${CMAKE_BINARY_DIR}" --max-ours ${CDPR_INSNS_MAX_FIXED}
                 --min-ratio ${CDPR_INSNS_MIN_SOFT_RATIO})
set_tests_properties(target.cable_fixed_insns_benchmark PROPERTIES TIMEOUT 90 LABELS "qemu;benchmark")

# Boards the firmware images run on (cross builds only). Today: QEMU mps2-an386 for the tests and the
# instruction-count benchmarks; the same board code serves mps2-an385 (Cortex-M3, no FPU) in the cortex-m3
# preset. cdpr_target_image.cmake gives every module cdpr_add_target_image().
add_subdirectory(mps2_an386)
include(cdpr_target_image.cmake)

# Board support for QEMU's mps2-an386 (Cortex-M4F), also built soft-float for mps2-an385 (Cortex-M3): reset
# and vector table, semihosting console and exit,
# SysTick for instruction counting, stack high-water mark. An OBJECT library so that the vector table and
# the reset handler are linked into every image even though nothing references them by name.
add_library(cdpr_board_mps2_an386 OBJECT
  startup.S
  vector_table.cc
  start.cc
  exit.cc
  semihosting.cc
  console.cc
  systick.cc
  stack_usage.cc
)
target_include_directories(cdpr_board_mps2_an386 PUBLIC public)
target_link_libraries(cdpr_board_mps2_an386 PRIVATE cdpr_warnings)
set(CDPR_BOARD_LINKER_SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld" CACHE INTERNAL "")

# The QEMU mps2-an386 board (Cortex-M4F; the same code serves mps2-an385, Cortex-M3, in the cortex-m3 preset),
# cross builds only. Board support: reset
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

# The hal:: interfaces the board provides (public/board/hal_backend.h): SysTick control tick and clock,
# watchdog, loopback CAN. A STATIC library: only the images that run on them link them.
add_library(cdpr_hal_mps2_an386 STATIC hal_backend.cc loopback_can.cc)
target_link_libraries(cdpr_hal_mps2_an386 PUBLIC cdpr_hal cdpr_board_mps2_an386 PRIVATE cdpr_warnings)

# cdpr_add_target_image() for every module's images.
include(cdpr_target_image.cmake)

# Each public header compiles on its own.
cdpr_add_header_check(hal_mps2_an386 LIBS cdpr_hal_mps2_an386)

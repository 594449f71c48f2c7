# The simulator's HAL backends (header-only, heap-free): the winch's drive, encoder and cable sensors over the
# plant's per-tick WinchIo, the lockstep clock and control tick, a watchdog on that clock, parameter storage
# in RAM. Built for the target too, because hal/testing's doubles are these.
add_library(cdpr_hal_sim INTERFACE)
target_include_directories(cdpr_hal_sim INTERFACE public)
target_link_libraries(cdpr_hal_sim INTERFACE cdpr_hal)

# Each public header compiles on its own.
cdpr_add_header_check(hal_sim LIBS cdpr_hal_sim)

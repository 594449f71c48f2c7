# HAL: abstract interfaces (header-only, built for host and target) and the backends (backends/<platform>).
add_library(cdpr_hal INTERFACE)
target_include_directories(cdpr_hal INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/public>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# Test doubles: header-only and heap-free too, so the controller's tests could even run on the target. The
# fake clock, watchdog and parameter storage are the simulator's (backends/sim).
add_library(cdpr_hal_testing INTERFACE)
target_include_directories(cdpr_hal_testing INTERFACE testing/public)
target_link_libraries(cdpr_hal_testing INTERFACE cdpr_hal cdpr_hal_sim)

# Each public header compiles on its own, the interfaces' and the test doubles'.
cdpr_add_header_check(hal LIBS cdpr_hal)
cdpr_add_header_check(hal_testing LIBS cdpr_hal_testing DIR ${CMAKE_CURRENT_SOURCE_DIR}/testing/public)

if(NOT CMAKE_CROSSCOMPILING)
  cdpr_add_gtest(hal_test
    SOURCES fixed_queue_test.cc testing/fake_can_test.cc testing/manual_clock_test.cc testing/fakes_test.cc
    LIBS cdpr_hal_testing)
endif()

# The backends, one folder per platform: the host's buses and clock, the simulator's winch HAL, the QEMU board.
add_subdirectory(backends/sim)
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(backends/host)
  # The board's loopback CAN is plain C++: the host builds it for the hal::Can conformance suite.
  add_library(cdpr_board_loopback_can STATIC backends/mps2_an386/loopback_can.cc)
  target_include_directories(cdpr_board_loopback_can PUBLIC backends/mps2_an386/public)
  target_link_libraries(cdpr_board_loopback_can PUBLIC cdpr_hal PRIVATE cdpr_warnings)
else()
  add_subdirectory(backends/mps2_an386)  # the QEMU board; defines cdpr_add_target_image() for firmware/
endif()
add_subdirectory(backends/pil_link)  # the image-in-the-loop link and board (host and target)

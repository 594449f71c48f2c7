# Robustness tests of the firmware on the host: the winch controller under a million random CAN frames.
cdpr_add_gtest(hardening_random_frames_test
  SOURCES random_frames_test.cc
  LIBS cdpr_winch cdpr_hal_testing cdpr_protocol)
# The controller's test bench (plant, HAL doubles) is shared with firmware/winch's own tests.
target_include_directories(hardening_random_frames_test PRIVATE "${PROJECT_SOURCE_DIR}/firmware/winch")

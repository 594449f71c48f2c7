# The coordinator as a real-time program and the robot emulator for the other side of the bus
# (docs/realtime.md): the lockstep simulation's coordinator and winch code on CLOCK_MONOTONIC.
add_library(cdpr_realtime STATIC wall_clock.cc exchange_timing.cc preflight.cc platform_estimate.cc scenario_options.cc)
target_include_directories(cdpr_realtime PUBLIC public)
target_link_libraries(cdpr_realtime PUBLIC cdpr_sim_lib cdpr_statics cdpr_winch cdpr_protocol PRIVATE cdpr_warnings)

add_executable(cdpr_coordinator coordinator_main.cc)
target_link_libraries(cdpr_coordinator PRIVATE cdpr_realtime cdpr_warnings)

add_executable(cdpr_robot_emulator robot_emulator_main.cc)
target_link_libraries(cdpr_robot_emulator PRIVATE cdpr_realtime cdpr_warnings)

# The coordinator's loop with nothing in it: the machine's own deadline misses, beside a run's.
add_executable(realtime_period_baseline period_baseline_main.cc)
target_link_libraries(realtime_period_baseline PRIVATE cdpr_realtime cdpr_warnings)

if(CDPR_BUILD_TESTS)
  cdpr_add_gtest(realtime_unit_test SOURCES exchange_timing_test.cc preflight_test.cc platform_estimate_test.cc
                 LIBS cdpr_realtime cdpr_hal_testing)
endif()

# The per-winch controller firmware: the same sources for the host (tests, simulator) and the Cortex-M4F.
add_library(cdpr_winch STATIC
  config.cc
  length_reference.cc
  setpoint_interpolator.cc
  winch_controller.cc
)
target_include_directories(cdpr_winch PUBLIC public)
target_link_libraries(cdpr_winch PUBLIC cdpr_hal cdpr_cable cdpr_protocol PRIVATE cdpr_warnings)

if(NOT CMAKE_CROSSCOMPILING)
  cdpr_add_gtest(winch_test
    SOURCES
      config_test.cc
      length_reference_test.cc
      setpoint_interpolator_test.cc
      winch_controller_test.cc
    LIBS cdpr_winch cdpr_hal_testing)
endif()

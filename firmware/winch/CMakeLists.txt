# The per-winch controller firmware: the same sources for the host (tests, simulator) and the Cortex-M4F.
add_library(cdpr_winch STATIC
  config.cc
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
      slope_tangent_test.cc
      winch_controller_test.cc
    LIBS cdpr_winch cdpr_hal_testing)
endif()

# The controller on the Cortex-M4F under QEMU (issue 4 section 5): firmware/target_tests/winch_image_test.cc.
# The controller's sources are compiled into the image itself (not linked from cdpr_winch) so that their
# -fstack-usage files sit with the image's and scripts/stack_usage.sh counts them in its bound.
if(CMAKE_CROSSCOMPILING)
  set(winch_image_dir "${PROJECT_SOURCE_DIR}/firmware/target_tests")
  cdpr_add_target_image(winch_image_test
    SOURCES
      "${winch_image_dir}/winch_image_test.cc"
      "${winch_image_dir}/winch_image_hal.cc"
      config.cc setpoint_interpolator.cc winch_controller.cc
    LIBS cdpr_hal_testing cdpr_cable cdpr_protocol
    TIMEOUT 60)
  target_include_directories(winch_image_test PRIVATE public "${winch_image_dir}")
  # The pass condition is the exit status; the figures are also matched so a silent image cannot pass.
  set_tests_properties(target.winch_image_test PROPERTIES
    PASS_REGULAR_EXPRESSION "insns_per_cycle mean=[0-9]+ max=[0-9]+")
endif()

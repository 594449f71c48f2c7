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
      feedback_correction_test.cc
      length_reference_test.cc
      parameter_service_test.cc
      sensor_front_end_test.cc
      setpoint_interpolator_test.cc
      slope_tangent_test.cc
      state_machine_test.cc
      winch_bus_state_test.cc
      winch_controller_edges_test.cc
      winch_controller_test.cc
      winch_fallback_write_test.cc
      winch_gauge_loss_test.cc
      winch_estimator_priming_test.cc
      winch_hold_settle_test.cc
      winch_stiffness_write_test.cc
      winch_stop_latch_test.cc
    LIBS cdpr_winch cdpr_hal_testing cdpr_cable_reference)
  # The state table's test compares the doc's table with the firmware's.
  target_compile_definitions(winch_test PRIVATE
    CDPR_WINCH_FIRMWARE_DOC="${PROJECT_SOURCE_DIR}/docs/winch_firmware.md")
endif()

# The controller on the Cortex-M4F under QEMU: firmware/target_tests/winch_image_test.cc,
# linked against the controller library as a port would be (scripts/stack_usage.sh counts cdpr_winch's
# -fstack-usage files in the bound of every image that contains the controller).
if(CMAKE_CROSSCOMPILING)
  set(winch_image_dir "${PROJECT_SOURCE_DIR}/firmware/target_tests")
  cdpr_add_target_image(winch_image_test
    SOURCES
      "${winch_image_dir}/winch_image_test.cc"
      "${winch_image_dir}/drum_plant.cc"
    LIBS cdpr_winch cdpr_hal_mps2_an386 cdpr_hal_testing
    TIMEOUT 60)
  target_include_directories(winch_image_test PRIVATE "${winch_image_dir}")
  # The cable's EA0 written while operational: taken without a step in the target, committed in hold.
  cdpr_add_target_image(winch_stiffness_image_test
    SOURCES
      "${winch_image_dir}/winch_stiffness_image_test.cc"
      "${winch_image_dir}/drum_plant.cc"
    LIBS cdpr_winch cdpr_hal_mps2_an386 cdpr_hal_testing
    TIMEOUT 60)
  target_include_directories(winch_stiffness_image_test PRIVATE "${winch_image_dir}")
  # A PASS_REGULAR_EXPRESSION makes CTest ignore the exit status: the image prints its verdict (its exit
  # status) after the figures, and only verdict=0 passes.
  set_tests_properties(target.winch_stiffness_image_test PROPERTIES
    PASS_REGULAR_EXPRESSION "ea0_write_cycle_insns=[0-9]+.*verdict=0\n")
  # The CAN controller error-passive, then bus off while the winch moves, injected on the loopback CAN:
  # warning only, hold in the bus-off cycle, reported on rejoin, restarted from the drum without a jump.
  cdpr_add_target_image(winch_bus_off_image_test
    SOURCES
      "${winch_image_dir}/winch_bus_off_image_test.cc"
      "${winch_image_dir}/drum_plant.cc"
    LIBS cdpr_winch cdpr_hal_mps2_an386 cdpr_hal_testing
    TIMEOUT 60)
  target_include_directories(winch_bus_off_image_test PRIVATE "${winch_image_dir}")
  set_tests_properties(target.winch_bus_off_image_test PROPERTIES
    PASS_REGULAR_EXPRESSION "bus_off_cycle_insns=[0-9]+.*verdict=0\n")
  # A PASS_REGULAR_EXPRESSION makes CTest ignore the exit status: the figures and the runner's report of a
  # zero exit status (scripts/qemu_run.sh) must both be there.
  set_tests_properties(target.winch_image_test PROPERTIES
    PASS_REGULAR_EXPRESSION "insns_per_cycle mean=[0-9]+ max=[0-9]+.*qemu_run: exit status 0\n")

  # Instructions per control cycle against the goal (mean <= 1000), on the deterministic
  # -icount counts (not a timing test). The exchange-cycle bound guards the worst frame cycle of the run.
  set(CDPR_WINCH_INSNS_MAX_MEAN "1000" CACHE STRING
      "target.winch_insns_per_cycle fails above it (goal: 1000; the measured mean: docs/winch_firmware.md)")
  set(CDPR_WINCH_INSNS_MAX_EXCHANGE "1600" CACHE STRING
      "target.winch_insns_per_cycle fails when a Sync + setpoint + feedback cycle exceeds it (the measured worst: docs/winch_firmware.md)")
  add_test(NAME target.winch_insns_per_cycle
           COMMAND "${PROJECT_SOURCE_DIR}/scripts/winch_insns_check.sh"
                   --max-mean ${CDPR_WINCH_INSNS_MAX_MEAN} --max-plain-mean ${CDPR_WINCH_INSNS_MAX_MEAN}
                   --max-exchange ${CDPR_WINCH_INSNS_MAX_EXCHANGE} "$<TARGET_FILE:winch_image_test>")
  set_tests_properties(target.winch_insns_per_cycle PROPERTIES TIMEOUT 90 LABELS "qemu;benchmark")
endif()

# Each public header compiles on its own.
cdpr_add_header_check(winch LIBS cdpr_winch)

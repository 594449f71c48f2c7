# The simulator: plant (drums, exact elastic catenaries, platform), HAL implementations backed by it,
# lockstep time, fault injection, scenarios, and the cdpr_sim executable.
add_library(cdpr_sim_plant STATIC drum_model.cc plant.cc plant_lumped.cc plant_cables.cc)
target_include_directories(cdpr_sim_plant PUBLIC public)
target_link_libraries(cdpr_sim_plant PUBLIC cdpr_robot cdpr_catenary cdpr_cable_dynamics cdpr_statics cdpr_hal cdpr_hal_sim cdpr_protocol Eigen3::Eigen PRIVATE cdpr_warnings)

find_package(nlohmann_json 3 REQUIRED)
add_library(cdpr_sim_lib STATIC can_log.cc tick_board.cc winch_node.cc winch_pool.cc json_object.cc loopback_guard.cc scenario.cc scenario_robot.cc
            fault_schedule.cc run_setup.cc run_metrics.cc csv_log.cc simulation.cc summary.cc feedback_margin.cc
            tolerance_envelope.cc robust_margin.cc plant_errors.cc damping_report.cc
            scenario_self_calibration.cc self_calibration_run.cc self_calibration_path.cc
            self_calibration_report.cc)
target_include_directories(cdpr_sim_lib PUBLIC public)
target_link_libraries(cdpr_sim_lib
  PUBLIC cdpr_sim_plant cdpr_coordinator_trajectory cdpr_coordinator_planner cdpr_coordinator_node cdpr_coordinator_stream cdpr_coordinator_stiffness cdpr_winch
         cdpr_calibration cdpr_calibration_synthetic
         cdpr_hal_host cdpr_hal_sim cdpr_protocol
  PRIVATE nlohmann_json::nlohmann_json cdpr_warnings)
target_compile_definitions(cdpr_sim_lib PRIVATE CDPR_SIM_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")

add_executable(cdpr_sim cdpr_sim_main.cc)
target_link_libraries(cdpr_sim PRIVATE cdpr_sim_lib cdpr_pil cdpr_warnings)

# The feedback loop's computed margins over a scenario's envelope (docs/feedback_design.md).
add_executable(feedback_margin feedback_margin_main.cc)
target_link_libraries(feedback_margin PRIVATE cdpr_sim_lib cdpr_warnings)

# How well the winches' measurements at rest determine EA0 (docs/feedback_design.md).
add_executable(stiffness_observability stiffness_observability_main.cc)
target_link_libraries(stiffness_observability PRIVATE cdpr_sim_lib cdpr_warnings)

if(CDPR_BUILD_TESTS)
  cdpr_add_gtest(sim_can_log_test SOURCES can_log_test.cc LIBS cdpr_sim_lib cdpr_hal_testing)
endif()

if(CDPR_BUILD_TESTS)
  cdpr_add_gtest(sim_sensor_model_test SOURCES sensor_model_test.cc LIBS cdpr_sim_plant)
  cdpr_add_gtest(sim_tolerance_envelope_test SOURCES tolerance_envelope_test.cc LIBS cdpr_sim_lib)
  cdpr_add_gtest(sim_fault_schedule_test SOURCES fault_schedule_test.cc LIBS cdpr_sim_lib)
  cdpr_add_gtest(sim_plant_errors_test SOURCES plant_errors_test.cc LIBS cdpr_sim_lib)
endif()

# Each public header compiles on its own.
cdpr_add_header_check(sim LIBS cdpr_sim_lib)

# Coordinator: trajectories, setpoints from IK + tension distribution + the firmware cable model, and the CAN
# node that streams them and watches the winches.
add_library(cdpr_coordinator_trajectory STATIC trajectory.cc cubic_spline.cc pose_csv.cc)
target_include_directories(cdpr_coordinator_trajectory PUBLIC public)
target_link_libraries(cdpr_coordinator_trajectory PUBLIC cdpr_robot PRIVATE cdpr_warnings)

cdpr_add_gtest(coordinator_trajectory_test SOURCES trajectory_test.cc pose_trajectory_test.cc LIBS cdpr_coordinator_trajectory)

add_library(cdpr_coordinator_planner STATIC setpoint_planner.cc trajectory_check.cc)
target_include_directories(cdpr_coordinator_planner PUBLIC public)
target_link_libraries(cdpr_coordinator_planner PUBLIC cdpr_robot cdpr_cable cdpr_coordinator_trajectory
                      PRIVATE cdpr_tension cdpr_warnings)

cdpr_add_gtest(coordinator_planner_test SOURCES setpoint_planner_test.cc setpoint_planner_redundancy_test.cc
               trajectory_check_test.cc
               LIBS cdpr_coordinator_planner cdpr_tension cdpr_tension_positions)

# The coordinator's CAN node (firmware/protocol codec on a hal::Can).
add_library(cdpr_coordinator_node STATIC coordinator_node.cc rest_check.cc)
target_include_directories(cdpr_coordinator_node PUBLIC public)
target_link_libraries(cdpr_coordinator_node PUBLIC cdpr_protocol cdpr_hal PRIVATE cdpr_warnings)

cdpr_add_gtest(coordinator_node_test SOURCES coordinator_node_test.cc LIBS cdpr_coordinator_node cdpr_hal_testing)
cdpr_add_gtest(coordinator_gauge_noise_test SOURCES gauge_noise_monitor_test.cc LIBS cdpr_coordinator_node)
cdpr_add_gtest(coordinator_rest_check_test SOURCES rest_check_test.cc LIBS cdpr_coordinator_node)
cdpr_add_gtest(coordinator_parameter_writer_test SOURCES parameter_writer_test.cc LIBS cdpr_coordinator_node cdpr_hal_testing)

# The coordinator's calibration of EA0 from the winches' measurements at rest (docs/feedback_design.md).
add_library(cdpr_coordinator_stiffness STATIC stiffness_estimator.cc stiffness_calibration.cc)
target_include_directories(cdpr_coordinator_stiffness PUBLIC public)
target_link_libraries(cdpr_coordinator_stiffness PUBLIC cdpr_robot PRIVATE cdpr_catenary cdpr_warnings)

cdpr_add_gtest(coordinator_stiffness_test SOURCES stiffness_estimator_test.cc
               LIBS cdpr_coordinator_stiffness cdpr_coordinator_planner cdpr_statics)

# The tension gauges checked against each other through the platform's statics.
add_library(cdpr_coordinator_gauge_residual STATIC gauge_residual_monitor.cc)
target_include_directories(cdpr_coordinator_gauge_residual PUBLIC public)
target_link_libraries(cdpr_coordinator_gauge_residual PUBLIC cdpr_robot PRIVATE cdpr_warnings)

cdpr_add_gtest(coordinator_gauge_residual_test SOURCES gauge_residual_monitor_test.cc
               LIBS cdpr_coordinator_gauge_residual cdpr_statics)

# The setpoints a coordinator streams: the trajectory planned per exchange, with the null-space correction
# of the internal forces from the fed-back tensions.
add_library(cdpr_coordinator_stream STATIC setpoint_stream.cc)
target_include_directories(cdpr_coordinator_stream PUBLIC public)
target_link_libraries(cdpr_coordinator_stream
  PUBLIC cdpr_coordinator_planner cdpr_coordinator_trajectory cdpr_coordinator_node cdpr_coordinator_stiffness
         cdpr_coordinator_gauge_residual PRIVATE cdpr_warnings)

cdpr_add_gtest(coordinator_stream_test SOURCES setpoint_stream_test.cc LIBS cdpr_coordinator_stream)

# Each public header compiles on its own.
cdpr_add_header_check(coordinator LIBS cdpr_coordinator_gauge_residual cdpr_coordinator_trajectory cdpr_coordinator_planner cdpr_coordinator_node cdpr_coordinator_stiffness cdpr_coordinator_stream)

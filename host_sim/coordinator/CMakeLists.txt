# Coordinator: trajectories, setpoints from IK + tension distribution + the firmware cable model, and the CAN
# node that streams them and watches the winches.
add_library(cdpr_coordinator_trajectory STATIC trajectory.cc)
target_include_directories(cdpr_coordinator_trajectory PUBLIC public)
target_link_libraries(cdpr_coordinator_trajectory PUBLIC cdpr_robot PRIVATE cdpr_warnings)

cdpr_add_gtest(coordinator_trajectory_test SOURCES trajectory_test.cc LIBS cdpr_coordinator_trajectory)

# Self-calibration of exit points, encoder zeros and EA0 from the robot's own sensors (docs/calibration.md).
add_library(cdpr_calibration STATIC solver.cc gauge.cc cable_prediction.cc identifiability.cc)
target_include_directories(cdpr_calibration PUBLIC public)
target_link_libraries(cdpr_calibration PUBLIC cdpr_robot cdpr_catenary Eigen3::Eigen PRIVATE cdpr_warnings)

# Held poses of a plant whose truth differs from the robot file, and their sensor readings.
find_package(nlohmann_json 3 REQUIRED)
add_library(cdpr_calibration_synthetic STATIC synthetic_holds.cc pose_selection.cc robot_file.cc)
target_include_directories(cdpr_calibration_synthetic PUBLIC public)
target_link_libraries(cdpr_calibration_synthetic PUBLIC cdpr_calibration cdpr_robot
                      PRIVATE cdpr_statics cdpr_coordinator_planner cdpr_sim_plant nlohmann_json::nlohmann_json cdpr_warnings)

cdpr_add_gtest(calibration_test SOURCES solver_test.cc LIBS cdpr_calibration cdpr_calibration_synthetic
               cdpr_coordinator_planner)

# One calibration of a drawn plant truth, verified at held-out poses (docs/calibration.md).
add_executable(self_calibration self_calibration_main.cc)
target_link_libraries(self_calibration PRIVATE cdpr_calibration cdpr_calibration_synthetic cdpr_sim_lib
                      nlohmann_json::nlohmann_json cdpr_warnings)

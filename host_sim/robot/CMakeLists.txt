# Robot description (from ../shared/data/*.json), poses, inverse kinematics into the cables' vertical
# planes, wrench matrices and the equilibrium residual.
find_package(nlohmann_json 3 REQUIRED)

add_library(cdpr_robot STATIC robot_model.cc pose.cc inverse_kinematics.cc wrench.cc)
target_include_directories(cdpr_robot PUBLIC public)
target_link_libraries(cdpr_robot PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json cdpr_warnings)
target_compile_definitions(cdpr_robot PRIVATE CDPR_SHARED_DATA_DIR="${CDPR_SHARED_DATA_DIR}")

cdpr_add_gtest(robot_test
  SOURCES robot_model_test.cc inverse_kinematics_test.cc wrench_test.cc
  LIBS cdpr_robot)
target_compile_definitions(robot_test PRIVATE CDPR_SHARED_DATA_DIR="${CDPR_SHARED_DATA_DIR}")

# Each public header compiles on its own.
cdpr_add_header_check(robot LIBS cdpr_robot)

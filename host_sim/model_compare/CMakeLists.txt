# Model comparison of papers/000 Section VI (dL, dX, nu_max, eta_max per cable model) and its CLI.
add_library(cdpr_model_compare STATIC model_comparison.cc)
target_include_directories(cdpr_model_compare PUBLIC public)
target_link_libraries(cdpr_model_compare PUBLIC cdpr_robot cdpr_statics PRIVATE cdpr_tension cdpr_cable cdpr_warnings)

add_executable(model_compare model_compare_main.cc)
target_link_libraries(model_compare PRIVATE cdpr_model_compare cdpr_tension_positions cdpr_coordinator_trajectory cdpr_warnings)

cdpr_add_gtest(model_compare_test SOURCES model_comparison_test.cc series_model_error_test.cc
  LIBS cdpr_model_compare cdpr_tension cdpr_tension_positions cdpr_catenary cdpr_cable)

add_test(NAME model_compare_cli_bad_model COMMAND model_compare --mass 210 --model nope --pose 0,0,1)
set_tests_properties(model_compare_cli_bad_model PROPERTIES PASS_REGULAR_EXPRESSION "bad --model 'nope'")
add_test(NAME model_compare_cli_bad_plant_ea COMMAND model_compare --mass 210 --plant-ea-scale 0 --pose 0,0,1)
set_tests_properties(model_compare_cli_bad_plant_ea PROPERTIES PASS_REGULAR_EXPRESSION "bad --plant-ea-scale '0'")

add_executable(camera_robot_line camera_robot_line_main.cc)
target_link_libraries(camera_robot_line PRIVATE cdpr_tension cdpr_robot cdpr_catenary cdpr_cable cdpr_warnings)

# Each public header compiles on its own.
cdpr_add_header_check(model_compare LIBS cdpr_model_compare)

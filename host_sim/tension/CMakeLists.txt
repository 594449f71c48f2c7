# Tension distribution: (a) the feasible polygon of the linearized relation (20) of papers/000, (b) Liu & Qiu's
# iterative catenary algorithm (papers/001), (c) a Newton solve of the same coupled problem, and the check of
# any result (wrench residual and bounds).
add_library(cdpr_tension STATIC
  problem.cc check.cc null_space.cc feasible_region.cc bounded_qp.cc linearized_distribution.cc
  catenary_solve.cc liu_qiu_iteration.cc newton_distribution.cc straight_line_distribution.cc nu_bound.cc
  branch_search.cc)
target_include_directories(cdpr_tension PUBLIC public PRIVATE .)
target_link_libraries(cdpr_tension PUBLIC cdpr_robot Eigen3::Eigen cdpr_cable PRIVATE cdpr_warnings)

# Position lists from the robot JSON files (tests, benchmark, CLI only).
find_package(nlohmann_json 3 REQUIRED)
add_library(cdpr_tension_positions STATIC position_list.cc)
target_include_directories(cdpr_tension_positions PUBLIC public)
target_link_libraries(cdpr_tension_positions PUBLIC cdpr_robot PRIVATE nlohmann_json::nlohmann_json cdpr_warnings)

cdpr_add_gtest(tension_test
  SOURCES feasible_region_test.cc linearized_distribution_test.cc catenary_distribution_test.cc
    nu_bound_test.cc active_bound_test.cc redundant_cables_test.cc
  LIBS cdpr_tension cdpr_tension_positions)
target_include_directories(tension_test PRIVATE .)

cdpr_add_benchmark(tension_benchmark SOURCES tension_benchmark.cc LIBS cdpr_tension cdpr_tension_positions)

add_executable(tension_compare tension_compare_main.cc)
target_link_libraries(tension_compare PRIVATE cdpr_tension cdpr_tension_positions cdpr_warnings)

# Each public header compiles on its own.
cdpr_add_header_check(tension LIBS cdpr_tension cdpr_tension_positions)

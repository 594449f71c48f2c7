# A lumped-mass elastic cable: nodes, Kelvin-Voigt segments, gravity, air drag, a drum end paying out and a
# body end; its static equilibrium and natural frequencies.
add_library(cdpr_cable_dynamics STATIC
  cable_parameters.cc
  segment.cc
  block_tridiagonal.cc
  implicit_step.cc
  static_solve.cc
  lumped_cable.cc
  natural_frequencies.cc)
target_include_directories(cdpr_cable_dynamics PUBLIC public)
target_link_libraries(cdpr_cable_dynamics PUBLIC Eigen3::Eigen PRIVATE cdpr_catenary cdpr_warnings)

cdpr_add_gtest(cable_dynamics_test
  SOURCES static_convergence_test.cc lumped_cable_test.cc
  LIBS cdpr_cable_dynamics cdpr_catenary
  PREFIX cable_dynamics.)
cdpr_add_gtest(cable_dynamics_moordyn_test
  SOURCES moordyn_compare_test.cc
  LIBS cdpr_cable_dynamics cdpr_catenary
  PREFIX cable_dynamics.
  COST 40)
target_compile_definitions(cable_dynamics_moordyn_test PRIVATE
  CDPR_MOORDYN_DATA_DIR="${PROJECT_SOURCE_DIR}/docs/results/moordyn")

# Each public header compiles on its own.
cdpr_add_header_check(cable_dynamics LIBS cdpr_cable_dynamics)

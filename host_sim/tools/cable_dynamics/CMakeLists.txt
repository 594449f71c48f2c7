# The `cable_dynamics` command-line tool: one lumped-mass cable, its end tensions as CSV.
add_executable(cable_dynamics main.cc options.cc)
target_link_libraries(cable_dynamics PRIVATE cdpr_cable_dynamics cdpr_warnings)

if(CDPR_BUILD_TESTS)
  add_test(NAME cable_dynamics_cli_test
           COMMAND ${CMAKE_COMMAND} -DCABLE_DYNAMICS=$<TARGET_FILE:cable_dynamics>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
endif()

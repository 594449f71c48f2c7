# cdpr_coordinator and cdpr_robot_emulator as two processes on UDP multicast in a private lo-only namespace
# (docs/realtime.md): the main trajectory against the lockstep run, and the faults in real time. Not in
# sanitized builds: they run against the wall clock, which the sanitizers' slowdown would make them miss.
if(CDPR_SANITIZE)
  return()
endif()
set(_realtime_args $<TARGET_FILE:cdpr_coordinator> $<TARGET_FILE:cdpr_robot_emulator> $<TARGET_FILE:cdpr_sim>)
add_test(NAME realtime_pair_main
  COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/run_in_netns.sh ${CDPR_SYSTEM_PYTHON}
          ${CMAKE_CURRENT_SOURCE_DIR}/realtime_pair_test.py ${_realtime_args} ${CMAKE_CURRENT_BINARY_DIR}/main
          cogiro-trajectory ${CMAKE_SOURCE_DIR}/tests/sim/scenarios/short-move.json
          ${CMAKE_SOURCE_DIR}/host_sim/data/cogiro.json main)
add_test(NAME realtime_pair_faults
  COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/run_in_netns.sh ${CDPR_SYSTEM_PYTHON}
          ${CMAKE_CURRENT_SOURCE_DIR}/realtime_pair_test.py ${_realtime_args} ${CMAKE_CURRENT_BINARY_DIR}/faults
          cogiro-trajectory ${CMAKE_SOURCE_DIR}/tests/sim/scenarios/short-move.json
          ${CMAKE_SOURCE_DIR}/host_sim/data/cogiro.json mismatch stop kill stall)
set_tests_properties(realtime_pair_main realtime_pair_faults PROPERTIES
  TIMEOUT 120 LABELS "realtime;netns" RUN_SERIAL TRUE
  SKIP_RETURN_CODE 77)  # run_in_netns.sh: no private namespace can be made here

add_test(NAME realtime_programs_refuse_bad_input
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/refusal_test.sh $<TARGET_FILE:cdpr_coordinator>
          $<TARGET_FILE:cdpr_robot_emulator>)
set_tests_properties(realtime_programs_refuse_bad_input PROPERTIES TIMEOUT 60 LABELS "realtime")

# Simulator tests: the plant, whole-robot lockstep runs in-process and over UDP in a private network namespace,
# and the fault-injection outcomes (docs/simulation.md). Short scenarios only (tests/sim/scenarios/).
cdpr_add_gtest(sim_plant_test SOURCES plant_test.cc plant_lumped_test.cc LIBS cdpr_sim_plant cdpr_coordinator_planner)
cdpr_add_gtest(sim_lockstep_test SOURCES lockstep_can_test.cc LIBS cdpr_sim_lib cdpr_hal_testing)
cdpr_add_gtest(sim_fault_bus_test SOURCES fault_bus_test.cc LIBS cdpr_sim_lib cdpr_hal_testing)

cdpr_add_gtest(sim_run_test SOURCES sim_run_test.cc pose_trajectory_run_test.cc camera_robot_test.cc camera_robot_dynamic_test.cc dynamic_platform_test.cc
               stiffness_calibration_run_test.cc rest_motion_test.cc lumped_plant_run_test.cc model_robot_run_test.cc
               LIBS cdpr_sim_lib)
target_compile_definitions(sim_run_test PRIVATE CDPR_SIM_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
                                                CDPR_SIM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The loader's and the run set-up's refusals: nothing runs, so a test of their own that takes seconds.
cdpr_add_gtest(sim_scenario_loader_test SOURCES scenario_loader_test.cc scenario_refusal_test.cc LIBS cdpr_sim_lib)
target_compile_definitions(sim_scenario_loader_test PRIVATE
  CDPR_SIM_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")

# cdpr_sim's command line and a scenario's bad values: exit 2 with the option, key or value named.
add_test(NAME cdpr_sim_refuses_bad_input
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/cdpr_sim_refusal_test.sh $<TARGET_FILE:cdpr_sim>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_BINARY_DIR}/cdpr_sim_refusal)
set_tests_properties(cdpr_sim_refuses_bad_input PROPERTIES TIMEOUT 120 LABELS "sim")

# 8 winch processes over UDP multicast in a private lo-only namespace, with a real process kill and restart:
# the same log bytes as the in-process run.
add_test(NAME sim_udp_processes_match_in_process
  COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/run_in_netns.sh
          sh ${CMAKE_CURRENT_SOURCE_DIR}/udp_lockstep_test.sh $<TARGET_FILE:cdpr_sim>
             ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/short-move.json ${CMAKE_CURRENT_BINARY_DIR}/udp_lockstep)
set_tests_properties(sim_udp_processes_match_in_process PROPERTIES
  SKIP_RETURN_CODE 77)  # run_in_netns.sh: no private namespace can be made here

# The main command picks the UDP bus in a private namespace or falls back to in-process, saying why.
add_test(NAME sim_main_command_bus_fallback
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/main_command_test.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:cdpr_sim>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/short-move.json ${CMAKE_CURRENT_BINARY_DIR}/main_command)
set_tests_properties(sim_main_command_bus_fallback PROPERTIES TIMEOUT 300 LABELS "sim;netns")

# A refused EA0 calibration: cdpr_sim exits 3 (completed but degraded) and its summary says REFUSED.
add_test(NAME sim_cdpr_sim_exit_3_on_a_refused_calibration
  COMMAND sh -c "\"$0\" --scenario \"$1\" --quiet --in-process --out \"$2\" >\"$2.txt\"; rc=$?; \
                 [ $rc -eq 3 ] || { echo \"exit $rc, expected 3\"; exit 1; }; \
                 grep -q '^calibration: REFUSED (out_of_range: ' \"$2.txt\" && grep -q '^faults: none$' \"$2.txt\""
          $<TARGET_FILE:cdpr_sim> ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/ea0-calibration-refused.json
          ${CMAKE_CURRENT_BINARY_DIR}/calibration_refused)
set_tests_properties(sim_cdpr_sim_exit_3_on_a_refused_calibration PROPERTIES TIMEOUT 120 LABELS "sim")

# cdpr_sim --can-log read back by python-can and decoded with the DBC (canmatrix), against the run's summary
# and CSV log; scripts/decode_can_log.py on the same log.
add_test(NAME sim_can_log_python_can
  COMMAND ${CDPR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/can_log_test.py $<TARGET_FILE:cdpr_sim>
          ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/short-move.json ${CMAKE_CURRENT_BINARY_DIR}/can_log
          ${CDPR_PROTOCOL_DBC} ${CMAKE_SOURCE_DIR}/scripts/decode_can_log.py)
set_tests_properties(sim_can_log_python_can PROPERTIES TIMEOUT 300 LABELS "sim")

# scripts/robustness_montecarlo.py: the acceptance targets at their edges on synthetic summaries, the runs that
# hang, crash or print no JSON (fake simulators), its refusals of bad arguments; then one real draw through
# cdpr_sim (4 short runs), whose row must hold what cdpr_sim itself prints.
add_test(NAME sim_robustness_montecarlo_logic
  COMMAND ${CDPR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/robustness_montecarlo_test.py
          TargetEdgeTest InjectedFaultTest BrokenRunTest ArgumentTest)
set_tests_properties(sim_robustness_montecarlo_logic PROPERTIES TIMEOUT 60 LABELS "sim;python"
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME sim_robustness_montecarlo_one_sample
  COMMAND ${CDPR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/robustness_montecarlo_test.py RealRunTest)
set_tests_properties(sim_robustness_montecarlo_one_sample PROPERTIES TIMEOUT 300 LABELS "sim;python"
  ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;CDPR_SIM=$<TARGET_FILE:cdpr_sim>")

# The self-calibration run over CAN (docs/calibration.md): the built-in cogiro-self-calibration (about 25 s
# in-process, 219 s under the sanitizers, which run the short one in its place: scripts/run_tests.sh), the
# short 12-pose one, the refusal of too few poses, the key's bad values.
cdpr_add_gtest(sim_self_calibration_test SOURCES self_calibration_run_test.cc LIBS cdpr_sim_lib COST 200)
target_compile_definitions(sim_self_calibration_test PRIVATE
  CDPR_SIM_TEST_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios")

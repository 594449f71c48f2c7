# cdpr_coordinator and cdpr_robot_emulator as two processes on UDP multicast in a private lo-only namespace
# (docs/realtime.md): the main trajectory against the lockstep run, and the faults in real time. Not in
# sanitized builds: they run against the wall clock, which the sanitizers' slowdown would make them miss.
if(CDPR_SANITIZE)
  return()
endif()
set(_realtime_args $<TARGET_FILE:cdpr_coordinator> $<TARGET_FILE:cdpr_robot_emulator> $<TARGET_FILE:cdpr_sim>)
set(_short_move ${CMAKE_SOURCE_DIR}/tests/sim/scenarios/short-move.json)
set(_cogiro ${CMAKE_SOURCE_DIR}/host_sim/data/cogiro.json)
add_test(NAME realtime_pair_main
  COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/run_in_netns.sh ${CDPR_SYSTEM_PYTHON}
          ${CMAKE_CURRENT_SOURCE_DIR}/realtime_pair_test.py ${_realtime_args} cogiro-trajectory ${_short_move}
          ${_cogiro} main --out ${CMAKE_CURRENT_BINARY_DIR}/main)
add_test(NAME realtime_pair_faults
  COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/run_in_netns.sh ${CDPR_SYSTEM_PYTHON}
          ${CMAKE_CURRENT_SOURCE_DIR}/realtime_pair_test.py ${_realtime_args} cogiro-trajectory ${_short_move}
          ${_cogiro} mismatch preflight stop kill stall --out ${CMAKE_CURRENT_BINARY_DIR}/faults)
set_tests_properties(realtime_pair_main realtime_pair_faults PROPERTIES
  TIMEOUT 120 LABELS "realtime;netns" RUN_SERIAL TRUE
  SKIP_RETURN_CODE 77)  # run_in_netns.sh: no private namespace can be made here

add_test(NAME realtime_programs_refuse_bad_input
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/refusal_test.sh $<TARGET_FILE:cdpr_coordinator>
          $<TARGET_FILE:cdpr_robot_emulator>)
set_tests_properties(realtime_programs_refuse_bad_input PROPERTIES TIMEOUT 60 LABELS "realtime")

# The pair on socketcan:vcan0 in the test VM (label vm: `ctest --preset host-vm`; tests/vm/CMakeLists.txt has
# the runner's own tests): the short move's main run and its faults, against the lockstep run. The short move,
# not cogiro-trajectory: a VM run costs its boot (about 18 s) plus the trajectory's wall-clock duration.
set(_vm_runner ${CMAKE_SOURCE_DIR}/scripts/vm/run_in_vm.sh)
set(_vm_cache ${CMAKE_BINARY_DIR}/vm)  # shared with tests/vm: the kernel package, downloaded once per build tree
add_test(NAME vm_realtime_pair_socketcan
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/vm_pair_test.sh ${_vm_runner} ${_vm_cache} ${CDPR_SYSTEM_PYTHON}
          $<TARGET_FILE:cdpr_sim> $<TARGET_FILE:cdpr_coordinator> $<TARGET_FILE:cdpr_robot_emulator> ${_short_move}
          ${_cogiro} ${CMAKE_CURRENT_BINARY_DIR}/vm_pair 240 mismatch preflight)
set_tests_properties(vm_realtime_pair_socketcan PROPERTIES LABELS vm TIMEOUT 300 SKIP_RETURN_CODE 77)

# The main trajectory on socketcan:vcan0 in the VM, at --time-scale 16 (TCG keeps no 4 ms): about 10 minutes, so
# not in every CI run (label vm_long, `ctest --preset host-vm-long`; docs/realtime.md has its figures).
add_test(NAME vm_realtime_pair_main_trajectory
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/vm_pair_test.sh ${_vm_runner} ${_vm_cache} ${CDPR_SYSTEM_PYTHON}
          $<TARGET_FILE:cdpr_sim> $<TARGET_FILE:cdpr_coordinator> $<TARGET_FILE:cdpr_robot_emulator> cogiro-trajectory
          ${_cogiro} ${CMAKE_CURRENT_BINARY_DIR}/vm_pair_main 1500 main --time-scale 16)
set_tests_properties(vm_realtime_pair_main_trajectory PROPERTIES LABELS vm_long TIMEOUT 1700 SKIP_RETURN_CODE 77)

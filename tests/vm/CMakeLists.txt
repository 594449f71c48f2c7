# Tests that need a kernel with SocketCAN, run in a throw-away Linux VM (scripts/vm/run_in_vm.sh: Debian's
# kernel under qemu-system-x86_64, vcan0 classic and vcan1 CAN FD). Label "vm": `ctest --preset host-vm` runs
# them (the host preset leaves them out). Where no VM can be had they skip with the reason (exit 77).
# Not in sanitizer builds: the sanitized suite runs on the host only.
if(CDPR_SANITIZE)
  return()
endif()
set(CDPR_VM_RUNNER ${CMAKE_SOURCE_DIR}/scripts/vm/run_in_vm.sh)
set(CDPR_VM_CACHE ${CMAKE_BINARY_DIR}/vm)  # the kernel package, downloaded once per build tree

add_test(NAME vm_runner_skips_where_no_vm
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/runner_skip_test.sh ${CDPR_VM_RUNNER})
set_tests_properties(vm_runner_skips_where_no_vm PROPERTIES LABELS vm TIMEOUT 60)

# The SocketCAN backend's own tests (hal/backends/host/socketcan_bus*_test.cc) and the hal::Can conformance suite
# (tests/bus/conformance) against the VM's vcan0 and vcan1, in one boot; in the VM a missing interface fails
# instead of skipping, and the link-fault cases run on an interface of their own.
add_test(NAME vm_socketcan_backend
  COMMAND ${CDPR_VM_RUNNER} --cache ${CDPR_VM_CACHE} --timeout 240 --
          sh -c "\"$0\" --gtest_filter=SocketCan* --gtest_brief=1 && \"$1\" --gtest_brief=1"
          $<TARGET_FILE:hal_host_test> $<TARGET_FILE:can_conformance_socketcan_test>)
set_tests_properties(vm_socketcan_backend PROPERTIES LABELS vm TIMEOUT 300 SKIP_RETURN_CODE 77)

# can-utils on the other end (tests/vm/can_utils_interop.sh): candump sees what our backend sends, our
# backend receives what cansend sends, classic on vcan0 and FD on vcan1.
add_executable(socketcan_peer socketcan_peer.cc)
target_link_libraries(socketcan_peer PRIVATE cdpr_hal_host cdpr_warnings)
add_test(NAME vm_can_utils_interop
  COMMAND ${CDPR_VM_RUNNER} --cache ${CDPR_VM_CACHE} --timeout 240 --
          sh ${CMAKE_CURRENT_SOURCE_DIR}/can_utils_interop.sh $<TARGET_FILE:socketcan_peer>)
set_tests_properties(vm_can_utils_interop PROPERTIES LABELS vm TIMEOUT 300 SKIP_RETURN_CODE 77)

# The 8-winch simulation with winch processes over socketcan:vcan0 in the VM: log.csv byte-identical to the
# in-process run here (same scenario, seed 1), and candump -l's log of it decodes with docs/cdpr.dbc. The
# short move, not the main scenario: the winch processes under TCG are slow (docs/socketcan_vm.md, "Measured").
add_test(NAME vm_sim_socketcan_matches_in_process
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/sim_socketcan_test.sh ${CDPR_VM_RUNNER} ${CDPR_VM_CACHE}
          $<TARGET_FILE:cdpr_sim> ${CMAKE_SOURCE_DIR}/tests/sim/scenarios/short-move.json ${CDPR_PROTOCOL_DBC}
          ${CDPR_SYSTEM_PYTHON} ${CMAKE_CURRENT_BINARY_DIR}/sim_socketcan)
set_tests_properties(vm_sim_socketcan_matches_in_process PROPERTIES LABELS vm TIMEOUT 320 SKIP_RETURN_CODE 77)

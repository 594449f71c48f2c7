# The hal::Can conformance suite (can_conformance.h) and one executable per place its backends can run:
#  - can_conformance_test: the in-process bus, the simulator's lockstep and fault layers, FakeCan, the board's
#    loopback and the PIL board (here);
#  - can_conformance_udp_test: the UDP multicast bus, in a private network namespace (run_in_netns.sh);
#  - can_conformance_socketcan_test: SocketCAN on vcan0/vcan1, in the test VM only (tests/vm).
add_library(cdpr_can_conformance STATIC can_conformance.cc host_benches.cc board_benches.cc)
target_include_directories(cdpr_can_conformance PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cdpr_can_conformance PUBLIC cdpr_hal cdpr_hal_host cdpr_hal_testing cdpr_sim_lib cdpr_board_loopback_can
                      cdpr_pil_link GTest::gtest
                      PRIVATE cdpr_warnings)

cdpr_add_gtest(can_conformance_test SOURCES host_conformance_test.cc LIBS cdpr_can_conformance)

# Not through cdpr_add_gtest: their cases must not be discovered and run outside the namespace or the VM.
foreach(kind udp socketcan)
  add_executable(can_conformance_${kind}_test ${kind}_conformance_test.cc)
  target_link_libraries(can_conformance_${kind}_test PRIVATE cdpr_can_conformance cdpr_warnings GTest::gtest_main)
endforeach()

add_test(NAME bus_udp_conformance COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/run_in_netns.sh
                                          $<TARGET_FILE:can_conformance_udp_test> --gtest_brief=1)
set_tests_properties(bus_udp_conformance PROPERTIES TIMEOUT 120 LABELS "bus;netns" SKIP_RETURN_CODE 77)

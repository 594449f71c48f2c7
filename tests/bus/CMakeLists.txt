# Bus tests across processes and against independent tools:
#  - protocol_dbc_consistency: the C++ codec vs the DBC as python3-canmatrix reads it;
#  - bus_udp_two_process: the UDP multicast backend between two processes, inside a private network
#    namespace (scripts/run_in_netns.sh: only lo; skipped with the reason where no
#    private namespace can be made);
#  - bus_python_can_interop: an unmodified python-can (Debian's /usr/bin/python3 with python3-can) decodes
#    our frames and sends frames we decode, in the same kind of namespace.
# They need Debian's own python3 (the one with python3-can and python3-canmatrix), not a python on PATH.

add_test(NAME protocol_dbc_consistency
  COMMAND ${CDPR_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/dbc_consistency.py ${CDPR_PROTOCOL_DBC}
          $<TARGET_FILE:protocol_vectors>)

add_executable(bus_peer bus_peer.cc)
target_link_libraries(bus_peer PRIVATE cdpr_hal_host cdpr_protocol cdpr_warnings)

# Not through cdpr_add_gtest: its cases must not be discovered and run outside the namespace.
add_executable(udp_bus_test udp_bus_test.cc)
target_link_libraries(udp_bus_test PRIVATE cdpr_hal_host cdpr_protocol cdpr_warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(udp_bus_test PRIVATE CDPR_BUS_PEER="$<TARGET_FILE:bus_peer>")
add_dependencies(udp_bus_test bus_peer)

add_test(NAME bus_udp_two_process
  COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/run_in_netns.sh $<TARGET_FILE:udp_bus_test>)
add_test(NAME bus_python_can_interop
  COMMAND sh ${CMAKE_SOURCE_DIR}/scripts/run_in_netns.sh ${CDPR_SYSTEM_PYTHON}
          ${CMAKE_CURRENT_SOURCE_DIR}/python_can_interop.py ${CDPR_PROTOCOL_DBC} $<TARGET_FILE:bus_peer>)
set_tests_properties(bus_udp_two_process bus_python_can_interop PROPERTIES TIMEOUT 120 LABELS "bus;netns"
                     SKIP_RETURN_CODE 77)  # run_in_netns.sh: no private namespace can be made here

add_subdirectory(conformance)  # the hal::Can conformance suite over every backend

# Host-only CAN backends (SocketCAN, UDP multicast, in-process), chosen at run time by a bus URI.
find_package(Threads REQUIRED)
add_library(cdpr_hal_host STATIC
  bus.cc inproc_bus.cc udp_multicast_bus.cc socketcan_bus.cc python_can_wire.cc system_clock.cc)
target_include_directories(cdpr_hal_host PUBLIC public)
target_link_libraries(cdpr_hal_host PUBLIC cdpr_hal Threads::Threads PRIVATE cdpr_warnings)

cdpr_add_gtest(hal_host_test
  SOURCES python_can_wire_test.cc inproc_bus_test.cc bus_uri_test.cc socketcan_bus_test.cc socketcan_bus_fault_test.cc
          system_clock_test.cc
  LIBS cdpr_hal_host cdpr_hal_testing)

# Each public header compiles on its own.
cdpr_add_header_check(hal_host LIBS cdpr_hal_host)

# The CAN protocol's codec: frames.h and frame_catalog.h are generated from docs/cdpr.dbc by
# generate_codec.py and committed; protocol_codec_up_to_date fails when they differ from a fresh generation.
add_library(cdpr_protocol INTERFACE)
target_include_directories(cdpr_protocol INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/public>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cdpr_protocol INTERFACE cdpr_hal)

set(CDPR_PROTOCOL_DBC "${CMAKE_SOURCE_DIR}/docs/cdpr.dbc" CACHE INTERNAL "The protocol's one DBC file")

if(CMAKE_CROSSCOMPILING)
  add_library(cdpr_protocol_codec_check STATIC codec_check.cc)
  target_link_libraries(cdpr_protocol_codec_check PRIVATE cdpr_protocol cdpr_warnings)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  # Regenerates into the build tree and compares with the committed headers.
  add_test(NAME protocol_codec_up_to_date
    COMMAND ${CMAKE_COMMAND}
      -DPYTHON=${Python3_EXECUTABLE}
      -DGENERATOR=${CMAKE_CURRENT_SOURCE_DIR}/generate_codec.py
      -DDBC=${CDPR_PROTOCOL_DBC}
      -DOUT=${CMAKE_CURRENT_BINARY_DIR}/regenerated
      -DCOMMITTED=${CMAKE_CURRENT_SOURCE_DIR}/public/protocol
      -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)

  cdpr_add_gtest(protocol_test
    SOURCES codec_test.cc range_test.cc bus_load_test.cc sequence_test.cc
    LIBS cdpr_protocol)

  # Prints the bus-load budget of the DBC's default cycle (the figures in docs/protocol.md).
  add_executable(protocol_bus_budget bus_budget_main.cc)
  target_link_libraries(protocol_bus_budget PRIVATE cdpr_protocol cdpr_warnings)
  # Encodes test vectors of every message for the DBC consistency test (tests/bus).
  add_executable(protocol_vectors vectors_main.cc)
  target_link_libraries(protocol_vectors PRIVATE cdpr_protocol cdpr_warnings)
endif()

# Each public header compiles on its own.
cdpr_add_header_check(protocol LIBS cdpr_protocol)

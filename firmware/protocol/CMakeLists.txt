# The CAN protocol's codec. docs/cdpr.dbc.in is the source: expand_dbc.py writes docs/cdpr.dbc from it,
# generate_codec.py writes frames.h and frame_catalog.h from the DBC; all three are committed, and
# protocol_codec_up_to_date fails when they differ from a fresh generation.
#
# CDPR_WINCH_COUNT (empty: the template's WINCH_COUNT) builds for another number of winches: the DBC and the
# generated headers then come from the template expanded for that count into this build tree, and everything
# that sizes itself from protocol::kWinchCount follows (scripts/winch_count_build.sh runs such a build's tests).
set(CDPR_PROTOCOL_TEMPLATE "${CMAKE_SOURCE_DIR}/docs/cdpr.dbc.in")
file(STRINGS "${CDPR_PROTOCOL_TEMPLATE}" template_count_line REGEX "^WINCH_COUNT ")
string(REGEX REPLACE "^WINCH_COUNT +" "" CDPR_TEMPLATE_WINCH_COUNT "${template_count_line}")
set(CDPR_WINCH_COUNT "" CACHE STRING "Winch nodes on the bus; empty: the WINCH_COUNT of docs/cdpr.dbc.in")

if(CDPR_WINCH_COUNT STREQUAL "" OR CDPR_WINCH_COUNT STREQUAL CDPR_TEMPLATE_WINCH_COUNT)
  set(CDPR_PROTOCOL_DBC "${CMAKE_SOURCE_DIR}/docs/cdpr.dbc" CACHE INTERNAL "The protocol's one DBC file")
  set(CDPR_PROTOCOL_INCLUDE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/public" CACHE INTERNAL "cdpr_protocol's headers")
  set(winch_count_is_the_templates TRUE)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(generated "${CMAKE_CURRENT_BINARY_DIR}/winches_${CDPR_WINCH_COUNT}")
  file(MAKE_DIRECTORY "${generated}/include/protocol")
  execute_process(COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/expand_dbc.py"
                          "${CDPR_PROTOCOL_TEMPLATE}" "${generated}/cdpr.dbc" --winch-count "${CDPR_WINCH_COUNT}"
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "CDPR_WINCH_COUNT=${CDPR_WINCH_COUNT}: ${err}")
  endif()
  execute_process(COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/generate_codec.py"
                          "${generated}/cdpr.dbc" "${generated}/include/protocol"
                  RESULT_VARIABLE rc ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "CDPR_WINCH_COUNT=${CDPR_WINCH_COUNT}: ${err}")
  endif()
  # The hand-written headers beside the generated ones, so that one include directory holds the codec.
  file(GLOB handwritten RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/public/protocol"
       "${CMAKE_CURRENT_SOURCE_DIR}/public/protocol/*.h")
  list(REMOVE_ITEM handwritten frames.h frame_catalog.h)
  foreach(header IN LISTS handwritten)
    configure_file("public/protocol/${header}" "${generated}/include/protocol/${header}" COPYONLY)
  endforeach()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CDPR_PROTOCOL_TEMPLATE}"
               expand_dbc.py generate_codec.py)
  set(CDPR_PROTOCOL_DBC "${generated}/cdpr.dbc" CACHE INTERNAL "The protocol's one DBC file")
  set(CDPR_PROTOCOL_INCLUDE_DIR "${generated}/include" CACHE INTERNAL "cdpr_protocol's headers")
  set(winch_count_is_the_templates FALSE)
  message(STATUS "CAN protocol for ${CDPR_WINCH_COUNT} winches: ${CDPR_PROTOCOL_DBC}")
endif()

add_library(cdpr_protocol INTERFACE)
target_include_directories(cdpr_protocol INTERFACE $<BUILD_INTERFACE:${CDPR_PROTOCOL_INCLUDE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cdpr_protocol INTERFACE cdpr_hal)

if(CMAKE_CROSSCOMPILING)
  add_library(cdpr_protocol_codec_check STATIC codec_check.cc)
  target_link_libraries(cdpr_protocol_codec_check PRIVATE cdpr_protocol cdpr_warnings)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  # Expands the template and regenerates into the build tree, and compares with the committed files. Only
  # where the build uses them: another CDPR_WINCH_COUNT builds from its own expansion instead.
  if(winch_count_is_the_templates)
    add_test(NAME protocol_codec_up_to_date
      COMMAND ${CMAKE_COMMAND}
        -DPYTHON=${Python3_EXECUTABLE}
        -DEXPANDER=${CMAKE_CURRENT_SOURCE_DIR}/expand_dbc.py
        -DGENERATOR=${CMAKE_CURRENT_SOURCE_DIR}/generate_codec.py
        -DTEMPLATE=${CDPR_PROTOCOL_TEMPLATE}
        -DDBC=${CDPR_PROTOCOL_DBC}
        -DOUT=${CMAKE_CURRENT_BINARY_DIR}/regenerated
        -DCOMMITTED=${CMAKE_CURRENT_SOURCE_DIR}/public/protocol
        -P ${CMAKE_CURRENT_SOURCE_DIR}/check_generated.cmake)
  endif()
  add_test(NAME protocol_dbc_template_errors
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/expand_dbc_test.py
            ${CMAKE_CURRENT_SOURCE_DIR}/expand_dbc.py ${CDPR_PROTOCOL_TEMPLATE})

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

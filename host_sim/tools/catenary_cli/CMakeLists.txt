# The `catenary` command-line tool: forward and inverse exact elastic catenary, one JSON object per call.
add_executable(catenary main.cc)
target_link_libraries(catenary PRIVATE cdpr_catenary cdpr_warnings)

if(CDPR_BUILD_TESTS)
  add_test(NAME catenary_cli_test
           COMMAND ${CMAKE_COMMAND} -DCATENARY=$<TARGET_FILE:catenary> -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
endif()

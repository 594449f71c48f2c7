# The installed CMake package (cmake/cdpr_package.cmake) serves a separate project, host and cross.
add_test(NAME package_consumer_builds
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(package_consumer_builds PROPERTIES TIMEOUT 300 LABELS "package")

# The installable part of the project as a CMake package: the header-only cable model, the HAL interfaces and
# the generated CAN codec, for firmware teams that vendor them with
#   find_package(cdpr 1.0 REQUIRED)   target_link_libraries(app PRIVATE cdpr::cable cdpr::protocol)
# `cmake --install build/<preset> --prefix DIR` installs headers, cdpr-config.cmake and the exported targets;
# the same package serves host and cross builds (nothing in it is compiled). tests/package builds a consumer.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(cdpr_package_dir "${CMAKE_INSTALL_DATADIR}/cmake/cdpr")  # arch-independent: header-only targets

set_target_properties(cdpr_cable PROPERTIES EXPORT_NAME cable)
set_target_properties(cdpr_hal PROPERTIES EXPORT_NAME hal)
set_target_properties(cdpr_protocol PROPERTIES EXPORT_NAME protocol)
install(TARGETS cdpr_cable cdpr_hal cdpr_protocol EXPORT cdprTargets)
install(DIRECTORY firmware/cable/public/ ${CDPR_PROTOCOL_INCLUDE_DIR}/ hal/public/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${CDPR_PROTOCOL_DBC} DESTINATION ${CMAKE_INSTALL_DATADIR}/cdpr)
install(EXPORT cdprTargets NAMESPACE cdpr:: DESTINATION ${cdpr_package_dir})

configure_package_config_file(cmake/cdpr-config.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/cdpr-config.cmake"
                              INSTALL_DESTINATION ${cdpr_package_dir}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/cdpr-config-version.cmake"
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/cdpr-config.cmake" "${CMAKE_CURRENT_BINARY_DIR}/cdpr-config-version.cmake"
        DESTINATION ${cdpr_package_dir})

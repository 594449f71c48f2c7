# HAL: abstract interfaces (header-only, built for host and target) and, on the host, the backends.
add_library(cdpr_hal INTERFACE)
target_include_directories(cdpr_hal INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/public>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

# Test doubles: header-only and heap-free too, so the controller's tests could even run on the target.
add_library(cdpr_hal_testing INTERFACE)
target_include_directories(cdpr_hal_testing INTERFACE testing/public)
target_link_libraries(cdpr_hal_testing INTERFACE cdpr_hal)

if(NOT CMAKE_CROSSCOMPILING)
  cdpr_add_gtest(hal_test
    SOURCES fixed_queue_test.cc testing/fake_can_test.cc testing/manual_clock_test.cc testing/fakes_test.cc
    LIBS cdpr_hal_testing)
  add_subdirectory(host)
endif()
add_subdirectory(backends/pil_link)  # the image-in-the-loop link and board (host and target)

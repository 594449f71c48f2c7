# Firmware: builds unchanged for the host (unit tests, simulator) and for Cortex-M4F.
# Nothing here includes host headers; the only dependency outward is hal/'s interfaces.
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(target_tests)  # cdpr_add_target_image() comes from hal/backends/mps2_an386
endif()
add_subdirectory(cable)
add_subdirectory(fixed_point)
add_subdirectory(cable_fixed)
add_subdirectory(protocol)
add_subdirectory(winch)
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(winch_pil_image)  # the winch image cdpr_sim --winch-image runs
endif()

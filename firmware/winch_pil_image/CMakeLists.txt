# The in-the-loop winch is the Cortex-M4F image (mps2-an386); the cortex-m3 preset has no winch image.
if(CDPR_QEMU_MACHINE STREQUAL "mps2-an385")
  return()
endif()

# The winch image the simulator runs in the loop (cdpr_sim --winch-image, docs/image_in_the_loop.md).
# NO_RUN: it waits for the simulator on its link; the host preset's test pil.image_in_the_loop drives it.
cdpr_add_target_image(winch_pil_image SOURCES winch_pil_main.cc
  LIBS cdpr_winch cdpr_pil_link_semihosting cdpr_hal_sim NO_RUN)
# The link alone, for host_sim/pil's pil_link_bench (the transport's round trips per second).
cdpr_add_target_image(pil_link_echo_image SOURCES link_echo_image.cc LIBS cdpr_pil_link_semihosting NO_RUN)

# A short image-in-the-loop run against the host-compiled winches, the link's bad input and the clear errors
# (host_sim/pil/image_in_the_loop_test.py). It needs the host's cdpr_sim: the host preset builds it first in
# scripts/run_tests.sh; without it the test is skipped with the reason.
if(CDPR_BUILD_TESTS)
  set(CDPR_HOST_CDPR_SIM "${PROJECT_SOURCE_DIR}/build/host/host_sim/sim/cdpr_sim" CACHE FILEPATH
      "The host build's cdpr_sim, for the image-in-the-loop test")
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME pil.image_in_the_loop
           COMMAND "${Python3_EXECUTABLE}" "${PROJECT_SOURCE_DIR}/host_sim/pil/image_in_the_loop_test.py"
                   --cdpr-sim "${CDPR_HOST_CDPR_SIM}" --image "$<TARGET_FILE:winch_pil_image>"
                   --other-image "$<TARGET_FILE:winch_image_test>" --echo-image "$<TARGET_FILE:pil_link_echo_image>")
  set_tests_properties(pil.image_in_the_loop PROPERTIES TIMEOUT 600 LABELS qemu SKIP_RETURN_CODE 77)
endif()

# python-can (Debian's /usr/bin/python3 with python3-can, python3-canmatrix) decodes the images' heartbeats and
# feedback on the UDP bus of a short run, inside a private network namespace (scripts/run_in_netns.sh; 77 =
# skipped where none can be made).
if(CDPR_BUILD_TESTS)
  add_test(NAME pil.python_can_images
           COMMAND "${PROJECT_SOURCE_DIR}/scripts/run_in_netns.sh" /usr/bin/python3
                   "${PROJECT_SOURCE_DIR}/host_sim/pil/python_can_images_test.py" "${CDPR_PROTOCOL_DBC}"
                   "${CDPR_HOST_CDPR_SIM}" "$<TARGET_FILE:winch_pil_image>" "${PROJECT_SOURCE_DIR}/host_sim/pil/pil-short.json"
                   "${CMAKE_CURRENT_BINARY_DIR}/python_can_images_out")
  set_tests_properties(pil.python_can_images PROPERTIES TIMEOUT 300 LABELS "qemu;netns" SKIP_RETURN_CODE 77)
endif()

# The winch image the simulator runs in the loop (cdpr_sim --winch-image, docs/image_in_the_loop.md).
# NO_RUN: it waits for the simulator on its link; the host preset's test pil.image_in_the_loop drives it.
cdpr_add_target_image(winch_pil_image SOURCES winch_pil_main.cc
  LIBS cdpr_winch cdpr_pil_link_semihosting cdpr_hal_testing NO_RUN)
# The link alone, for host_sim/pil's pil_link_bench (the transport's round trips per second).
cdpr_add_target_image(pil_link_echo_image SOURCES link_echo_image.cc LIBS cdpr_pil_link_semihosting NO_RUN)

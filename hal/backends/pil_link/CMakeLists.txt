# The processor-in-the-loop link (docs/image_in_the_loop.md): its framing and messages and the board a
# winch image runs on inside the simulation. Heap-free, host-buildable (the simulator's end, the tests and
# the fuzz target use the same code); the semihosting transport is for the image only.
add_library(cdpr_pil_link STATIC link_frame.cc link_messages.cc link_endpoint.cc pil_board.cc)
target_include_directories(cdpr_pil_link PUBLIC public)
target_link_libraries(cdpr_pil_link PUBLIC cdpr_hal PRIVATE cdpr_warnings)

if(CMAKE_CROSSCOMPILING)
  add_library(cdpr_pil_link_semihosting STATIC semihosting_transport.cc)
  target_link_libraries(cdpr_pil_link_semihosting PUBLIC cdpr_pil_link cdpr_board_mps2_an386 PRIVATE cdpr_warnings)
elseif(CDPR_BUILD_TESTS)
  cdpr_add_gtest(pil_link_test SOURCES link_frame_test.cc pil_board_test.cc LIBS cdpr_pil_link)
endif()

# Each public header compiles on its own.
cdpr_add_header_check(pil_link LIBS cdpr_pil_link)

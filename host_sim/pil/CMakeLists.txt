# The simulator's end of the image-in-the-loop link (docs/image_in_the_loop.md): QEMU per winch, the
# per-tick exchange, the sim::WinchPool of images.
add_library(cdpr_pil STATIC qemu_link.cc image_pool.cc)
target_include_directories(cdpr_pil PUBLIC public)
target_link_libraries(cdpr_pil PUBLIC cdpr_sim_lib cdpr_pil_link PRIVATE cdpr_warnings)

# The link's round trips per second (docs/image_in_the_loop.md); not a test.
add_executable(pil_link_bench link_bench.cc)
target_link_libraries(pil_link_bench PRIVATE cdpr_pil cdpr_warnings)

# Each public header compiles on its own.
cdpr_add_header_check(pil LIBS cdpr_pil)

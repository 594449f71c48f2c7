# Forward statics of the platform on exact elastic catenaries (the plant's truth).
add_library(cdpr_statics STATIC forward_statics.cc)
target_include_directories(cdpr_statics PUBLIC public)
target_link_libraries(cdpr_statics PUBLIC cdpr_robot cdpr_catenary PRIVATE cdpr_warnings)

cdpr_add_gtest(statics_test SOURCES forward_statics_test.cc LIBS cdpr_statics)

cdpr_add_benchmark(physics_benchmark SOURCES physics_benchmark.cc LIBS cdpr_statics cdpr_cable)

# Each public header compiles on its own.
cdpr_add_header_check(statics LIBS cdpr_statics)

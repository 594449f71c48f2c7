# The exact elastic catenary of one cable (header-only, templated on the scalar).
add_library(cdpr_catenary INTERFACE)
target_include_directories(cdpr_catenary INTERFACE public)
target_link_libraries(cdpr_catenary INTERFACE cdpr_cable)

cdpr_add_gtest(catenary_test SOURCES catenary_test.cc LIBS cdpr_catenary cdpr_quadmath)

# Each public header compiles on its own.
cdpr_add_header_check(catenary LIBS cdpr_catenary)

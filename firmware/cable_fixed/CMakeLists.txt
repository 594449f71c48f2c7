# The cable model in integers for cores without an FPU (docs/cable_model_numerics.md, section 8). Shares
# firmware/cable's Status and SeriesOrder (headers without float code) and uses firmware/fixed_point.
add_library(cdpr_cable_fixed INTERFACE)
target_include_directories(cdpr_cable_fixed INTERFACE public)
target_link_libraries(cdpr_cable_fixed INTERFACE cdpr_cable cdpr_fixed_point)

if(NOT CMAKE_CROSSCOMPILING)
  cdpr_add_gtest(cable_fixed_test
    SOURCES fixed_catenary_test.cc fixed_edges_test.cc
    LIBS cdpr_cable_fixed cdpr_cable_reference)
  cdpr_add_gtest(cable_fixed_accuracy_test
    SOURCES cable_fixed_accuracy_test.cc
    LIBS cdpr_cable_fixed cdpr_cable_reference)
endif()

# Each public header compiles on its own.
cdpr_add_header_check(cable_fixed LIBS cdpr_cable_fixed)

add_library(cdpr_fixed_point INTERFACE)
target_include_directories(cdpr_fixed_point INTERFACE public)

if(NOT CMAKE_CROSSCOMPILING)
  cdpr_add_gtest(fixed_point_test SOURCES q_format_test.cc LIBS cdpr_fixed_point)
endif()

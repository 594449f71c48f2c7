# Integer Q-format arithmetic (multiply-shift, quotient, square root) for the fixed-point cable model.
add_library(cdpr_fixed_point INTERFACE)
target_include_directories(cdpr_fixed_point INTERFACE public)

if(NOT CMAKE_CROSSCOMPILING)
  cdpr_add_gtest(fixed_point_test SOURCES q_math_test.cc LIBS cdpr_fixed_point)
endif()

# Each public header compiles on its own.
cdpr_add_header_check(fixed_point LIBS cdpr_fixed_point)

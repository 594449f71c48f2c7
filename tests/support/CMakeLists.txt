# Higher-precision references for the cable model's tests: __float128 math and a long double exact catenary.
add_library(cdpr_cable_reference INTERFACE)
target_include_directories(cdpr_cable_reference INTERFACE public)
target_link_libraries(cdpr_cable_reference INTERFACE cdpr_cable cdpr_cable_fixed cdpr_quadmath)  # fixed_inputs.h: the Q types

# Each public header compiles on its own.
cdpr_add_header_check(test_support LIBS cdpr_cable_reference)

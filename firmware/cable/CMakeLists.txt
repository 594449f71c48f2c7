add_library(cdpr_cable INTERFACE)
target_include_directories(cdpr_cable INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/public>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# errno is never read: without it sqrtf is a single vsqrt.f32 instead of a call with an error branch.
# -ffp-contract=off (as in the whole project): the same bits from every consumer's build.
target_compile_options(cdpr_cable INTERFACE -fno-math-errno -ffp-contract=off)

# The literal transcription of papers/000 (the benchmarks' baseline and, in __float128, the tests' oracle; not
# firmware): tests/support/public/cable_reference/literal_catenary.h, for host and target test images alike.
add_library(cdpr_cable_literal INTERFACE)
target_include_directories(cdpr_cable_literal INTERFACE "${PROJECT_SOURCE_DIR}/tests/support/public")
target_link_libraries(cdpr_cable_literal INTERFACE cdpr_cable)

if(NOT CMAKE_CROSSCOMPILING)
  cdpr_add_gtest(cable_model_test
    SOURCES catenary_test.cc forward_model_test.cc
    LIBS cdpr_cable cdpr_cable_reference)
  cdpr_add_gtest(cable_accuracy_test
    SOURCES cable_accuracy_test.cc
    LIBS cdpr_cable cdpr_cable_reference)
  cdpr_add_gtest(cable_length_sensitivity_test
    SOURCES length_sensitivity_test.cc
    LIBS cdpr_cable cdpr_cable_reference)
  cdpr_add_benchmark(cable_benchmark SOURCES cable_benchmark.cc LIBS cdpr_cable cdpr_cable_literal)
endif()

# Each public header compiles on its own.
cdpr_add_header_check(cable LIBS cdpr_cable)

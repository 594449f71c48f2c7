cmake_minimum_required(VERSION 3.25)
project(cdpr_winch VERSION 1.0.0 LANGUAGES C CXX ASM)

# One tree, two kinds of build:
#  - host (x86-64): the firmware code compiled natively, the HAL's host backends, the simulator, all tests;
#  - cortex-m4f (toolchain/arm-none-eabi-cortex-m4f.cmake): firmware images only, tested under QEMU.
# Data flows one way: firmware/ -> hal/ interfaces; host_sim/ implements them.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CDPR_BUILD_TESTS "Build the tests" ON)
option(CDPR_BUILD_BENCHMARKS "Build the benchmarks (host only)" ON)
option(CDPR_FUZZ "Also build the libFuzzer targets, with coverage instrumentation everywhere (clang, CDPR_SANITIZE)" OFF)
option(CDPR_SANITIZE "Build host code with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Project code is warning-clean; third-party headers (Eigen, gtest) come in as SYSTEM.
add_library(cdpr_warnings INTERFACE)
target_compile_options(cdpr_warnings INTERFACE -Wall -Wextra -Werror -Wshadow)
if(CMAKE_CROSSCOMPILING)
  # On the single-precision FPU an accidental double is a slow soft-float call.
  target_compile_options(cdpr_warnings INTERFACE -Wdouble-promotion)
endif()

# Bit-reproducibility between builds: no fused multiply-add contraction anywhere.
add_compile_options(-ffp-contract=off)

if(CDPR_SANITIZE AND NOT CMAKE_CROSSCOMPILING)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The libFuzzer targets (tests/fuzz) in a sanitized clang build: every library also carries the fuzzers'
# coverage instrumentation, so that the same objects serve the sanitized suite and guide the fuzzers (the
# sanitizer runtime's default coverage callbacks do nothing in the test executables).
if(CDPR_FUZZ AND NOT CMAKE_CROSSCOMPILING)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang" OR NOT CDPR_SANITIZE)
    message(FATAL_ERROR "CDPR_FUZZ needs clang and CDPR_SANITIZE=ON (the host-asan preset); the compiler is "
                        "${CMAKE_CXX_COMPILER_ID}, CDPR_SANITIZE=${CDPR_SANITIZE}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link
                      -fsanitize-coverage-ignorelist=${CMAKE_SOURCE_DIR}/tests/fuzz/coverage_ignorelist.txt)
endif()

if(CDPR_BUILD_TESTS)
  enable_testing()
endif()

include(cmake/cdpr_testing.cmake)
include(cmake/cdpr_header_check.cmake)  # cdpr_add_header_check(): each public header compiles alone
include(GNUInstallDirs)  # before the targets: their install include directory

set(CDPR_SHARED_DATA_DIR "${CMAKE_SOURCE_DIR}/host_sim/data" CACHE PATH
    "Folder with cogiro.json and camera_robot.json (copies of ../shared/data, see host_sim/data/README.md)")

add_subdirectory(hal)        # interfaces for both; host backends only on the host
add_subdirectory(firmware)
include(cmake/cdpr_package.cmake)  # find_package(cdpr): cdpr::cable, cdpr::hal, cdpr::protocol
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(host_sim)
  add_subdirectory(tests)
endif()

# A firmware team's project that takes the cable model and the CAN codec from the installed cdpr package
# (tests/package/package_test.sh builds it for the host and for the Cortex-M4F).
cmake_minimum_required(VERSION 3.25)
project(cdpr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cdpr 1.0 REQUIRED)

if(CMAKE_CROSSCOMPILING)
  # No board here: a library proves that the headers and the exported flags compile for the target.
  add_library(consumer STATIC consumer.cc)
else()
  add_executable(consumer consumer.cc consumer_main.cc)
endif()
target_link_libraries(consumer PRIVATE cdpr::cable cdpr::protocol)
target_compile_options(consumer PRIVATE -Wall -Wextra -Werror)

# cdpr_add_target_image(<name> SOURCES <files...> [LIBS <targets...>] [TIMEOUT <s>] [NO_RUN]
#                       [EXCLUDE_FROM_ALL] [RUN_TEST_PROPERTIES <prop> <value> ...])
#
# One firmware image for QEMU mps2-an386 (or mps2-an385, the Cortex-M3, when the toolchain file sets
# CDPR_QEMU_MACHINE): <name>.elf linked with the board (reset, vector table,
# semihosting console, exit), its size printed by arm-none-eabi-size after every link, a .map beside it, and
# two CTest tests:
#   target.<name>          runs it under QEMU (scripts/qemu_run.sh); passes iff the image exits 0;
#   target.<name>.no_heap  arm-none-eabi-nm -C shows no malloc/free/_sbrk/operator new/delete in it.
# NO_RUN skips the first (an image some other test drives, e.g. a benchmark with its own checker).
# EXCLUDE_FROM_ALL: not built by default and no tests (an image a test expects to fail to link).
set(CDPR_QEMU_RUN "${PROJECT_SOURCE_DIR}/scripts/qemu_run.sh" CACHE INTERNAL "")
set(CDPR_CHECK_NO_HEAP "${PROJECT_SOURCE_DIR}/scripts/check_no_heap.sh" CACHE INTERNAL "")
find_program(CDPR_QEMU_SYSTEM_ARM qemu-system-arm REQUIRED)
# The Cortex-M3 toolchain file sets mps2-an385.
set(CDPR_QEMU_MACHINE mps2-an386 CACHE STRING "QEMU machine the images run on")

function(cdpr_add_target_image name)
  cmake_parse_arguments(ARG "NO_RUN;EXCLUDE_FROM_ALL" "TIMEOUT" "SOURCES;LIBS;RUN_TEST_PROPERTIES" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  if(ARG_EXCLUDE_FROM_ALL)
    add_executable(${name} EXCLUDE_FROM_ALL ${ARG_SOURCES})
  else()
    add_executable(${name} ${ARG_SOURCES})
  endif()
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS "${CDPR_BOARD_LINKER_SCRIPT}")
  target_link_libraries(${name} PRIVATE cdpr_board_mps2_an386 ${ARG_LIBS} cdpr_warnings m)
  target_link_options(${name} PRIVATE "-T${CDPR_BOARD_LINKER_SCRIPT}" "-Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map")
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_SIZE} "$<TARGET_FILE:${name}>"
    VERBATIM)
  if(NOT CDPR_BUILD_TESTS OR ARG_EXCLUDE_FROM_ALL)
    return()
  endif()
  if(NOT ARG_NO_RUN)
    add_test(NAME target.${name}
             COMMAND "${CDPR_QEMU_RUN}" --timeout ${ARG_TIMEOUT} --machine ${CDPR_QEMU_MACHINE}
                     "$<TARGET_FILE:${name}>")
    # CTest's own timeout is a second guard above the runner's.
    math(EXPR ctest_timeout "${ARG_TIMEOUT} + 10")
    set_tests_properties(target.${name} PROPERTIES TIMEOUT ${ctest_timeout} LABELS "qemu" ${ARG_RUN_TEST_PROPERTIES})
  endif()
  add_test(NAME target.${name}.no_heap COMMAND "${CDPR_CHECK_NO_HEAP}" "$<TARGET_FILE:${name}>")
  set_tests_properties(target.${name}.no_heap PROPERTIES LABELS "no_heap")
endfunction()

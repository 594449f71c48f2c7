# Test and benchmark images run under QEMU mps2-an386 (cross builds only).
cdpr_add_target_image(board_console_test SOURCES board_console_test.cc
  RUN_TEST_PROPERTIES PASS_REGULAR_EXPRESSION
  "unsigned 18446744073709551615\nsigned -9223372036854775808\nratio 123.45 0.667\nsci -1.2345678e-05 1.00e\\+01 0.0e\\+00 6.02214076e\\+23\nstack [0-9]+ of 16384")

# The runner must hand the image's status through: 42 in, 42 out.
cdpr_add_target_image(exit_status_test SOURCES exit_status_test.cc NO_RUN)
add_test(NAME target.exit_status_test
         COMMAND sh -c "\"$0\" --timeout 20 \"$1\"; test $? -eq 42" "${CDPR_QEMU_RUN}" "$<TARGET_FILE:exit_status_test>")
set_tests_properties(target.exit_status_test PROPERTIES TIMEOUT 30 LABELS qemu)

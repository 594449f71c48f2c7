add_executable(cable_eval cable_eval.cc)
target_link_libraries(cable_eval PRIVATE cdpr_cable cdpr_cable_fixed cdpr_warnings)

# The tool against values computed outside the project: the symmetric catenary (zb = 0) has
# L0 = (2 tbx / w) sinh(w xb / (2 tbx)) at order 1; 100 N, 10 m, w = 1 N/m: 10.0041672 m; tan = sinh(0.05).
add_test(NAME cable_eval_cli
         COMMAND sh -c "printf '100 10 0 1 1e9\\n-1 10 0 1 1e9\\nnonsense\\n100 0 0 1 1e9\\n' | $<TARGET_FILE:cable_eval> --scalar double --order 1"
)
set_tests_properties(cable_eval_cli PROPERTIES PASS_REGULAR_EXPRESSION
  "^10\\.004167[0-9]* 0\\.0500208[0-9]* -0\\.0500208[0-9]* [^\n]*\nerror horizontal_force_not_positive\nerror parse\nerror span_not_positive\n$")
add_test(NAME cable_eval_cli_bad_option COMMAND cable_eval --order 7)
set_tests_properties(cable_eval_cli_bad_option PROPERTIES WILL_FAIL TRUE)

# The fixed-point model through the same pipe: the symmetric catenary above within its 10 um + 1e-6 L0
# (10.004167 m, 0.0500208), each input outside its Q format refused with its name, bad input statuses.
add_test(NAME cable_eval_cli_fixed
         COMMAND sh -c "printf '100 10 0 1 1e9\\n40000 10 0 1 1e9\\n100 10 0 1 3e9\\n-1 10 0 1 1e9\\nnan 10 0 1 1e9\\n' | $<TARGET_FILE:cable_eval> --scalar fixed --order 1"
)
set_tests_properties(cable_eval_cli_fixed PROPERTIES PASS_REGULAR_EXPRESSION
  "^10\\.00416[6-7][0-9]* 0\\.050020[0-9]* -0\\.050020[0-9]* na 0\\.1[0-9]* [^\n]*\nerror overflow \\(tbx_N = 40000 outside Q16 N \\(-32768, 32768\\)\\)\nerror overflow \\(EA_N = 3e\\+09 outside whole newtons below 2\\^31\\)\nerror horizontal_force_not_positive\nerror not_finite\n$")

add_executable(cable_eval cable_eval.cc)
target_link_libraries(cable_eval PRIVATE cdpr_cable cdpr_warnings)

# The tool against values computed outside the project: the symmetric catenary (zb = 0) has
# L0 = (2 tbx / w) sinh(w xb / (2 tbx)) at order 1; 100 N, 10 m, w = 1 N/m: 10.0041672 m; tan = sinh(0.05).
add_test(NAME cable_eval_cli
         COMMAND sh -c "printf '100 10 0 1 1e9\\n-1 10 0 1 1e9\\nnonsense\\n100 0 0 1 1e9\\n' | $<TARGET_FILE:cable_eval> --scalar double --order 1"
)
set_tests_properties(cable_eval_cli PROPERTIES PASS_REGULAR_EXPRESSION
  "^10\\.004167[0-9]* 0\\.0500208[0-9]* -0\\.0500208[0-9]* [^\n]*\nerror horizontal_force_not_positive\nerror parse\nerror span_not_positive\n$")
add_test(NAME cable_eval_cli_bad_option COMMAND cable_eval --order 7)
set_tests_properties(cable_eval_cli_bad_option PROPERTIES WILL_FAIL TRUE)

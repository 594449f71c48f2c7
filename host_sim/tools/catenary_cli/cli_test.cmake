# Runs the catenary tool on good and bad input. Expected values come from the closed form of a level,
# inextensible catenary: L0 = (2 H / w) sinh(w X / (2 H)); X = 10, H = 50, w = 1 -> L0 = 100 sinh(0.1)
# = 10.016675001984403, each end carries half the weight: FAz = FBz = -5.0083375009922...
include(${CMAKE_CURRENT_LIST_DIR}/../../../cmake/cdpr_cli_check.cmake)
function(run expected_rc stdout_regex stderr_regex)
  cdpr_cli_check("${CATENARY}" ${expected_rc} "${stdout_regex}" "${stderr_regex}" ${ARGN})
endfunction()

run(0 "^{\"L0\":10\\.01667500198440[0-9]*,\"FAz\":-5\\.00833750099220[0-9]*,\"FBz\":-5\\.00833750099220[0-9]*,\"iterations\":[0-9]+}\n$" "^$"
    inverse --span 10 --height 0 --horizontal-force 50 --ea inf --w 1)
run(0 "^{\"H\":(49\\.99999999|50\\.0000000)[0-9]*,\"FAz\":-5\\.00833750099(21|22)[0-9]*,\"FBz\":-5\\.00833750099(21|22)[0-9]*,\"iterations\":[0-9]+}\n$" "^$"
    forward --span 10 --height 0 --length 10.016675001984403 --ea inf --w 1)
# A steel cable of CoGiRo: any successful output is one JSON object with the four keys.
run(0 "^{\"H\":[0-9.e+-]+,\"FAz\":-[0-9.e+-]+,\"FBz\":[0-9.e+-]+,\"iterations\":[0-9]+}\n$" "^$"
    forward --span 9 --height -5 --length 10.3 --ea 287178.5 --w 0.62784)

run(2 "^$" "--span.*-1" forward --span -1 --height 0 --length 2 --ea inf --w 1)
run(2 "^$" "--w.*abc" forward --span 1 --height 0 --length 2 --ea inf --w abc)
run(2 "^$" "--ea.*0" inverse --span 1 --height 0 --horizontal-force 5 --ea 0 --w 1)
run(2 "^$" "--horizontal-force.*-3" inverse --span 1 --height 0 --horizontal-force -3 --ea inf --w 1)
run(2 "^$" "--horizontal-force.*nan" inverse --span 1 --height 0 --horizontal-force nan --ea inf --w 1)
run(2 "^$" "missing option --length" forward --span 1 --height 0 --ea inf --w 1)
run(2 "^$" "unknown option '--length' for inverse" inverse --span 1 --height 0 --length 2 --ea inf --w 1)
run(2 "^$" "--length.*chord" forward --span 3 --height 4 --length 4.9 --ea inf --w 1)
run(2 "^$" "unknown mode 'sideways'" sideways)
run(2 "^$" "missing value after --w" forward --span 1 --height 0 --length 2 --ea inf --w)

# Runs the cable_dynamics tool on good and bad input. Expected tensions come from the exact elastic catenary
# (host_sim/tools/catenary_cli: forward --span 14 --height -4 --length 14.4555 --ea 287178.5 --w 0.62784 gives
# H = 2000.5591..., so |F_B| = 2079.371654 N and |F_A| = 2081.864950 N): the lumped cable's 20-segment
# equilibrium differs by 2.4e-7 of the tension (docs/cable_dynamics.md), 5e-4 N, so the first six digits
# (2079.37, 2081.86) are the exact catenary's.
include(${CMAKE_CURRENT_LIST_DIR}/../../../cmake/cdpr_cli_check.cmake)
function(run expected_rc stdout_regex stderr_regex)
  cdpr_cli_check("${CABLE_DYNAMICS}" ${expected_rc} "${stdout_regex}" "${stderr_regex}" ${ARGN})
endfunction()

set(cable --span 14 --height -4 --unstrained-length 14.4555 --weight-per-length 0.62784 --axial-stiffness 287178.5)
set(header "t_s,tension_a_n,tension_b_n,b_x_m,b_y_m,b_z_m\n")
set(at_rest "2081\\.86[0-9]*,2079\\.37[0-9]*,14,0,-4\n")
# At rest from the start (no transient), and still there after 1 s.
run(0 "^${header}0\\.000000,${at_rest}0\\.500000,${at_rest}1\\.000000,${at_rest}$" "^$"
    ${cable} --duration 1 --output-step 0.5)
# End B moved 10 mm up at 1 Hz: at t = 0.25 s it is at the crest, z = -4 + 0.01 (10 segments: the tensions
# differ from the catenary's by 1e-6, 2 mN, so only their first five digits are checked).
run(0 "^${header}0\\.000000,2081\\.86[0-9]*,2079\\.3[67][0-9]*,14,0,-4\n0\\.250000,[0-9.]+,[0-9.]+,14,0,-3\\.99\n$" "^$"
    ${cable} --end-motion z:0.01:1 --duration 0.25 --output-step 0.25 --nodes 11 --diameter 0.004
    --drag-coefficient 1.2 --damping-ratio 0.8)

run(2 "^$" "--span: '-1' must be > 0" --span -1 --height -4 --unstrained-length 14.4555 --weight-per-length 0.62784
    --axial-stiffness 287178.5 --duration 1)
run(2 "^$" "--weight-per-length: 'abc' is not a finite number" --weight-per-length abc)
run(2 "^$" "--axial-stiffness: 'nan' is not a finite number" --axial-stiffness nan)
run(2 "^$" "--nodes: '2' must be a whole number 3..10000" ${cable} --duration 1 --nodes 2)
run(2 "^$" "--end-motion: 'w:0.1:1' has axis 'w'" ${cable} --duration 1 --end-motion w:0.1:1)
run(2 "^$" "--end-motion: 'x:abc:1' has amplitude 'abc'" ${cable} --duration 1 --end-motion x:abc:1)
run(2 "^$" "--end-motion: 'x:0.1:0' has frequency '0'" ${cable} --duration 1 --end-motion x:0.1:0)
run(2 "^$" "--end-motion: 'x0.1' is not" ${cable} --duration 1 --end-motion x0.1)
run(2 "^$" "--duration: '0' must be > 0" ${cable} --duration 0)
run(2 "^$" "--damping-ratio: '-0.1' must be >= 0" ${cable} --duration 1 --damping-ratio -0.1)
run(2 "^$" "missing option --duration" ${cable})
run(2 "^$" "unknown option '--length'" ${cable} --duration 1 --length 3)
run(2 "^$" "missing value after --output-step" ${cable} --duration 1 --output-step)
run(2 "^$" "option --span given twice" ${cable} --duration 1 --span 3)

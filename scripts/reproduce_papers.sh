#!/usr/bin/env bash
# Reproduces the papers' results with the project's models and plant:
#   papers/000 Fig. 3 (trajectory, 500 kg), Fig. 4 (payload 100-800 kg at Pc = 0), Table I (12 poses, 210 kg, and
#   475 kg, the mass that fits the paper's nu_max / eta_max / dX: scripts/table1_mass_fit.py),
#   papers/001 Section 4 (camera robot along its line; its cable weight x1.5, x2, x3; tension_compare's (b) as
#   printed beside the project's).
# Writes CSV + JSON to docs/results/ and the PNG plots beside them (scripts/plot_papers.py).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host --target model_compare camera_robot_line tension_compare >/dev/null
bin=build/host/host_sim/model_compare
out=docs/results
mkdir -p "$out"

# Fig. 3: the waypoints and velocity limits of the simulator's cogiro-trajectory scenario.
read -r waypoints vmax amax smoothing < <(/usr/bin/python3 - <<'PY'
import json
s = json.load(open("host_sim/sim/scenarios/cogiro-trajectory.json"))
print(";".join(",".join(repr(c) for c in p) for p in s["waypoints_com_m"]),
      s["velocity_max_m_per_s"], s["acceleration_max_m_per_s2"], s["smoothing_s"])
PY
)
"$bin/model_compare" --mass 500 --trajectory "$waypoints" --vmax "$vmax" --amax "$amax" --smoothing "$smoothing" \
  --sample-period 0.1 --csv "$out/fig3_trajectory.csv" --json > "$out/fig3_trajectory.json"
"$bin/model_compare" --pose 0,0,0 --mass-sweep 100:800:25 --csv "$out/fig4_payload.csv" --json > "$out/fig4_payload.json"
"$bin/model_compare" --mass 210 --table1 --csv "$out/table1.csv" --json > "$out/table1.json"
/usr/bin/python3 scripts/table1_mass_fit.py "$bin/model_compare" > "$out/table1_mass_fit.json"
fit_kg=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["fit"]["mass_kg"])' \
  "$out/table1_mass_fit.json")
[ "$fit_kg" = 475 ] || { echo "reproduce_papers: the Table I fit moved to $fit_kg kg; update the docs" >&2; exit 1; }
"$bin/model_compare" --mass 475 --table1 --csv "$out/table1_475kg.csv" --json > "$out/table1_475kg.json"
"$bin/camera_robot_line" --samples 101 --equilibria 64 --csv "$out/camera_robot_line.csv" > "$out/camera_robot_line.json"
# Sensitivity: the cable weight at which the paper's reported differences are matched (see the report), on the
# branch continued from the straight-line solution; each file's "direct" says which branch (b) and (c) reach
# when run once from the straight-line start, "equilibria" how many distinct ones a search from 64 starts finds.
# x2 direct: the figures of those direct runs (branches mixed).
for scale in 1.5 2 3; do
  "$bin/camera_robot_line" --samples 101 --weight-scale "$scale" --equilibria 64 \
    > "$out/camera_robot_line_weight_x$scale.json"
done
"$bin/camera_robot_line" --samples 101 --weight-scale 2 --branch direct > "$out/camera_robot_line_weight_x2_direct.json"
# papers/001's iteration as printed beside the project's (b), and (c), with the first 12 steps of the former.
# Exit status 1 when some (b)/(c) result failed (the camera robot's as-printed rows are not counted): kept.
build/host/host_sim/tension/tension_compare --robot camera_robot > "$out/tension_compare_camera_robot.txt" || true
build/host/host_sim/tension/tension_compare > "$out/tension_compare_cogiro_210kg.txt" || true
/usr/bin/python3 scripts/plot_papers.py "$out"
echo "reproduce_papers: results in $out/ (report: docs/paper_reproductions.md)"

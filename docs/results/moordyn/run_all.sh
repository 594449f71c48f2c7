#!/bin/bash
# Runs every MoorDyn case the project's tests read. Usage: run_all.sh OUTDIR (md_driver and make_input.sh
# beside this script, md_driver linked against MoorDyn v2.7.1).
set -eo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=$1
mkdir -p "$out"
cd "$out"
D=$here/md_driver
# name diam massden EA BA Cd span height L0 nseg dtM ; massden = mu + 1.2 kg/m^3 * pi d^2 / 4 so that the
# weight net of MoorDyn's buoyancy in air is exactly mu * 9.81.
"$here/make_input.sh" cogiro 0.004 0.0640150796 287178.5 -0.8 1.2 14 -4 14.4555 20 1e-4 > cogiro.txt
"$here/make_input.sh" camera 0.007 0.1880461814 2.5e6 -0.8 1.2 90 -18 92.4 30 2e-4 > camera.txt
run() { # input dt_step case mode dir(3) amp f ramp duration dt_out nodes...
  in=$1 dt=$2 case=$3 mode=$4 dx=$5 dy=$6 dz=$7 amp=$8 f=$9; shift 9; ramp=$1 dur=$2 dto=$3; shift 3
  echo "md_driver $in $mode $dx $dy $dz $amp $f $ramp $dur $dto $dt $*" >> commands.txt
  # MoorDyn writes its banner to stdout too: keep the CSV from its header on.
  "$D" "$in" "$mode" "$dx" "$dy" "$dz" "$amp" "$f" "$ramp" "$dur" "$dto" "$dt" "$@" | sed -n "/^t_s,/,\$p" > "$case.csv"
}
# keep FILE REGEX: only the columns whose header matches REGEX (what the tests read).
keep() {
  awk -F, -v re="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i ~ re) k[++n] = i }
    { s = $k[1]; for (j = 2; j <= n; j++) s = s "," $k[j]; print s }' "$1" > "$1.tmp"
  mv "$1.tmp" "$1"
}
: > commands.txt
# (a) statics: every node
run cogiro.txt 1e-4 cogiro_static none 0 0 1 0 0 0 2 0.5 $(seq 0 20)
run camera.txt 2e-4 camera_static none 0 0 1 0 0 0 2 0.5 $(seq 0 30)
# (b) free vibration after a short pulse of end B (in the plane across the chord, and out of the plane): the
# quarter, middle and three-quarter nodes in the plane, the middle one out of it
run cogiro.txt 1e-4 cogiro_pluck_in_plane pulse 0.274721 0 0.961524 0.02 0.02 0 8 0.004 5 10 15
run cogiro.txt 1e-4 cogiro_pluck_out_of_plane pulse 0 1 0 0.02 0.02 0 8 0.004 10
run camera.txt 2e-4 camera_pluck_in_plane pulse 0.196116 0 0.980581 0.1 0.5 0 120 0.04 8 15 22
run camera.txt 2e-4 camera_pluck_out_of_plane pulse 0 1 0 0.1 0.5 0 120 0.04 15
for c in cogiro camera; do
  keep ${c}_pluck_in_plane.csv '^(t_s|n[0-9]+_[xz]_m)$'
  keep ${c}_pluck_out_of_plane.csv '^(t_s|n[0-9]+_y_m)$'
done
# (c) end B moved 5 mm sinusoidally along the chord and across it (in the plane), ramped up over 2 periods,
# then 10 periods
for f in 0.2 0.5 2; do
  T=$(echo "1 / $f" | bc -l)
  ramp=$(echo "2 * $T" | bc -l); dur=$(echo "12 * $T" | bc -l); dto=$(echo "$T / 50" | bc -l)
  run cogiro.txt 1e-4 cogiro_sine_chord_$f sine 0.961524 0 -0.274721 0.005 $f $ramp $dur $dto
  run cogiro.txt 1e-4 cogiro_sine_across_$f sine 0.274721 0 0.961524 0.005 $f $ramp $dur $dto
  run camera.txt 2e-4 camera_sine_chord_$f sine 0.980581 0 -0.196116 0.005 $f $ramp $dur $dto
  run camera.txt 2e-4 camera_sine_across_$f sine 0.196116 0 0.980581 0.005 $f $ramp $dur $dto
done
rm -f ./*.log ./*.out

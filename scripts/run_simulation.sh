#!/usr/bin/env bash
# The README's main command: the whole 8-winch CoGiRo robot in simulation (docs/simulation.md).
# Installs what is missing (scripts/setup.sh), builds the host preset's cdpr_sim, and runs the CoGiRo
# trajectory (papers/000 Fig. 3-like, 500 kg, order-3 model, measured-tension feedback) with every winch its
# own process on the embedded default bus, UDP multicast, inside a private network namespace that has only
# lo (scripts/run_in_netns.sh; the multicast never reaches a real network), or on the in-process bus where
# no such namespace can be made. Then it draws the plots.
#
#   ./scripts/run_simulation.sh [cdpr_sim options...]     e.g. --scenario cogiro-table1 --json
#   CDPR_SIM_BUS=inproc: ./scripts/run_simulation.sh      the same run with in-process winches
#   CDPR_SIM_BINARY=PATH                                   run that cdpr_sim, without setup and build
# Output: out/sim/<scenario>/log.csv, pose_error.png, tensions.png, bus_load.png. Exit code: cdpr_sim's
# (0 ok, 1 faults, 2 error).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

if [ -n "${CDPR_SIM_BINARY:-}" ]; then  # a cdpr_sim already built (the tests of this script)
  sim=$CDPR_SIM_BINARY
else
  ./scripts/setup.sh
  cmake --preset host >/dev/null
  cmake --build --preset host --target cdpr_sim -- -j2
  sim="$root/build/host/host_sim/sim/cdpr_sim"
fi
bus="${CDPR_SIM_BUS:-udp:239.74.163.2:43113}"

# The scenario name decides the output folder (cdpr_sim's default out/sim/<scenario>).
scenario=cogiro-trajectory
out=""
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[$i]}" in
    --scenario) scenario="${args[$((i + 1))]:-}" ;;
    --out) out="${args[$((i + 1))]:-}" ;;
  esac
done
if [ -z "$out" ]; then
  name=$(basename "$scenario" .json)
  out="out/sim/$name"
  args+=(--out "$out")
fi
mkdir -p "$out"

# The UDP bus runs only inside a private lo-only namespace (scripts/run_in_netns.sh). Where none can be made
# (a container that refuses unshare), the same scenario runs on the in-process bus, which gives the same log
# (lockstep, docs/simulation.md), and one line says why.
if [ "${bus%%:*}" = udp ] && ! why=$(sh "$root/scripts/run_in_netns.sh" --probe 2>&1); then
  echo "run_simulation: ${why#run_in_netns: }: using the in-process bus instead of $bus"
  bus=inproc:
fi
rc=0
case "$bus" in
  udp:*) sh "$root/scripts/run_in_netns.sh" "$sim" --bus "$bus" "${args[@]}" || rc=$? ;;
  *) "$sim" --bus "$bus" "${args[@]}" || rc=$? ;;
esac

# 0, 1 (faults) and 3 (degraded: calibration refused) ran to a summary; 2 did not.
if [ -f "$out/log.csv" ] && [ "$rc" -ne 2 ]; then
  /usr/bin/python3 "$root/scripts/plot_simulation.py" "$out/log.csv" "$out" || echo "run_simulation: plotting failed" >&2
fi
exit "$rc"

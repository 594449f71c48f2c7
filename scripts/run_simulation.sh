#!/usr/bin/env bash
# The README's main command: the whole 8-winch CoGiRo robot in simulation (docs/simulation.md).
# Installs what is missing (scripts/setup.sh), builds the host preset's cdpr_sim, and runs the CoGiRo
# trajectory (papers/000 Fig. 3-like, 500 kg, order-3 model, measured-tension feedback) with every winch its
# own process on the embedded default bus, UDP multicast, inside a private network namespace that has only
# lo (created here with `unshare -rn`; the multicast never reaches a real network). Then it draws the plots.
#
#   ./scripts/run_simulation.sh [cdpr_sim options...]     e.g. --scenario cogiro-table1 --json
#   CDPR_SIM_BUS=inproc: ./scripts/run_simulation.sh      the same run with in-process winches
# Output: out/sim/<scenario>/log.csv, pose_error.png, tensions.png, bus_load.png. Exit code: cdpr_sim's
# (0 ok, 1 faults, 2 error).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
./scripts/setup.sh

cmake --preset host >/dev/null
cmake --build --preset host --target cdpr_sim -- -j2
sim="$root/build/host/host_sim/sim/cdpr_sim"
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

rc=0
case "$bus" in
  udp:*)
    # lo only, with the multicast routes on it (platform-facts); refuse anything else.
    # shellcheck disable=SC2016
    unshare -rn sh -c '
      set -e
      others=$(ip -o link show | awk -F": " "{print \$2}" | sed "s/@.*//" | grep -v "^lo$" || true)
      if [ -n "$others" ]; then echo "run_simulation: refusing: this namespace has interfaces besides lo: $others" >&2; exit 2; fi
      ip link set lo up
      ip route replace 224.0.0.0/4 dev lo
      ip -6 route replace local ff00::/8 dev lo table local 2>/dev/null || true  # IPv6 may be off; the bus is IPv4
      exec "$0" "$@"' "$sim" --bus "$bus" "${args[@]}" || rc=$?
    ;;
  *)
    "$sim" --bus "$bus" "${args[@]}" || rc=$?
    ;;
esac

if [ -f "$out/log.csv" ] && [ "$rc" -le 1 ]; then
  /usr/bin/python3 "$root/scripts/plot_simulation.py" "$out/log.csv" "$out" || echo "run_simulation: plotting failed" >&2
fi
exit "$rc"

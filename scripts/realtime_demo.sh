#!/usr/bin/env bash
# The coordinator against the robot emulator, two processes on the embedded default bus (docs/realtime.md):
# builds cdpr_coordinator and cdpr_robot_emulator, starts the emulator (plant + 8 winch controllers on the wall
# clock) in the background and the coordinator in the foreground (type `stop` and Enter, or Ctrl-C, to bring
# every winch to hold), then stops the emulator and draws cdpr_sim's plots of the coordinator's log.
# UDP multicast runs only inside a private lo-only network namespace (scripts/run_in_netns.sh); where none can
# be made it says so and exits 77. --bus socketcan:IF runs on that interface, no namespace.
#
#   ./scripts/realtime_demo.sh [cdpr_coordinator options...]   e.g. --scenario tests/sim/scenarios/short-move.json
#   CDPR_REALTIME_BIN=DIR   use the cdpr_coordinator and cdpr_robot_emulator in DIR, without setup and build
# Output: out/realtime/<scenario>/log.csv, summary.txt, pose_error.png, tensions.png, bus_load.png; the
# emulator's lines in out/realtime/<scenario>/emulator.txt. Exit code: cdpr_coordinator's.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

if [ "${1:-}" = --inside ]; then  # the part that runs in the namespace (or on SocketCAN)
  shift
  bin=$1 out=$2
  shift 2
  emulator_args=()
  args=("$@")
  for ((i = 0; i < ${#args[@]}; i++)); do
    case "${args[$i]}" in
      --bus | --scenario | --robot | --trajectory | --feedback | --model | --platform | --winch-parameter)
        emulator_args+=("${args[$i]}" "${args[$((i + 1))]:-}") ;;
    esac
  done
  mkdir -p "$out"
  "$bin/cdpr_robot_emulator" "${emulator_args[@]}" >"$out/emulator.txt" 2>&1 &
  emulator=$!
  rc=0
  "$bin/cdpr_coordinator" --out "$out" "$@" || rc=$?
  kill -TERM "$emulator" 2>/dev/null || true
  wait "$emulator" 2>/dev/null || true
  tail -n 9 "$out/emulator.txt"
  exit "$rc"
fi

if [ -n "${CDPR_REALTIME_BIN:-}" ]; then
  bin=$CDPR_REALTIME_BIN
else
  ./scripts/setup.sh
  cmake --preset host >/dev/null
  cmake --build --preset host --target cdpr_coordinator cdpr_robot_emulator -- -j2
  bin="$root/build/host/host_sim/realtime"
fi

scenario=cogiro-trajectory
bus=udp:239.74.163.2:43113
args=("$@")
for ((i = 0; i < ${#args[@]}; i++)); do
  case "${args[$i]}" in
    --scenario) scenario="${args[$((i + 1))]:-}" ;;
    --bus) bus="${args[$((i + 1))]:-}" ;;
  esac
done
out="out/realtime/$(basename "$scenario" .json)"
rc=0
case "$bus" in
  udp:*) sh "$root/scripts/run_in_netns.sh" bash "$0" --inside "$bin" "$out" --bus "$bus" "$@" || rc=$? ;;
  *) bash "$0" --inside "$bin" "$out" "$@" || rc=$? ;;
esac
if [ -f "$out/log.csv" ] && [ "$rc" -ne 2 ] && [ "$rc" -ne 77 ]; then
  /usr/bin/python3 "$root/scripts/plot_simulation.py" "$out/log.csv" "$out" || echo "realtime_demo: plotting failed" >&2
fi
exit "$rc"

#!/usr/bin/env bash
# Speed of the main scenario (docs/simulation.md "Speed"), a benchmark, not a test: the real-time factor of
# the lockstep CoGiRo run with the 8 winch controllers in-process (inproc: bus) and as 8 winch processes on
# UDP multicast (inside a private lo-only network namespace), side by side, and where the wall time goes
# (plant = forward statics + catenaries + sensors; coordinator + bus = planning, tension distribution, CAN
# codec and the wait for the winches' frames; winches = the controllers' cycles, plus for processes the
# tick round trips and the UDP deliveries).
#   ./scripts/sim_benchmark.sh [cdpr_sim options...]   (default: the main scenario; build/host is used)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
./scripts/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host --target cdpr_sim -- -j2 >/dev/null
sim="$root/build/host/host_sim/sim/cdpr_sim"
tmp=$(mktemp -d -t cdpr-sim-bench.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

"$sim" --json --bus inproc: --in-process --out "$tmp/inproc" "$@" >"$tmp/inproc.json" || true
sh "$root/tests/bus/run_in_netns.sh" "$sim" --json --bus udp:239.74.163.2:43113 --processes \
  --out "$tmp/udp" "$@" >"$tmp/udp.json" || true

/usr/bin/python3 - "$tmp" <<'PY'
import json, os, sys
tmp = sys.argv[1]
rows = [("in-process winches, inproc: bus", "inproc.json"),
        ("8 winch processes, UDP multicast", "udp.json")]
print(f"{'mode':36} {'sim s':>7} {'wall s':>7} {'x real time':>11} {'plant s':>8} {'coord+bus s':>11} {'winches s':>9}")
for label, name in rows:
    path = os.path.join(tmp, name)
    try:
        d = json.load(open(path))
    except Exception as e:  # a failed run prints its own error
        print(f"{label:36} (no result: {e})")
        continue
    t = d["time_split_s"]
    print(f"{label:36} {d['simulated_s']:7.2f} {d['wall_s']:7.2f} {d['realtime_factor']:11.1f} "
          f"{t['plant']:8.2f} {t['coordinator_and_bus']:11.2f} {t['winches']:9.2f}")
    if d.get("error"):
        print("   error:", d["error"])
PY

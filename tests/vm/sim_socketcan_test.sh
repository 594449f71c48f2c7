#!/bin/sh
# The 8-winch simulation over SocketCAN in the test VM against the same scenario and seed in-process here:
# the logs must be byte-identical, and candump's log of the vcan0 run must decode with docs/cdpr.dbc
# (decode_candump.py). Exit 77 (skip) where no VM can be had. Prints the VM run's real-time factor.
# Usage: sim_socketcan_test.sh <runner> <vm cache> <cdpr_sim> <scenario> <cdpr.dbc> <python3> <out> [timeout_s]
set -u
runner=$1 cache=$2 sim=$(realpath "$3") scenario=$4 dbc=$5 python=$6 out=$7 timeout_s=${8:-280}
[ -f "$scenario" ] && scenario=$(realpath "$scenario")
here=$(cd "$(dirname "$0")" && pwd)
fail() {
  echo "FAIL: $*"
  exit 1
}
rm -rf "$out"
mkdir -p "$out"
"$sim" --quiet --scenario "$scenario" --bus inproc: --out "$out/inproc" >"$out/inproc.txt" 2>&1 ||
  fail "the in-process run failed: $(cat "$out/inproc.txt")"
"$runner" --cache "$cache" --timeout "$timeout_s" --out "$out/vm" -- sh "$here/sim_socketcan_guest.sh" "$sim" "$scenario"
status=$?
[ "$status" -eq 77 ] && exit 77
[ "$status" -eq 0 ] || fail "the VM run failed (exit $status)"
cat "$out/vm/can.txt"
[ "$(cat "$out/vm/sim_status")" = 0 ] || fail "cdpr_sim over socketcan:vcan0 exited $(cat "$out/vm/sim_status")"
grep -q "^bus socketcan:vcan0, winches processes:" "$out/vm/can.txt" || fail "not 8 winch processes on vcan0"
cmp "$out/inproc/log.csv" "$out/vm/can/log.csv" || fail "logs differ between in-process and socketcan:vcan0"
echo "ok: log.csv byte-identical, in-process here and 8 winch processes over socketcan:vcan0 in the VM"
frames=$(sed -n 's/^bus load .*(\([0-9]*\) frames,.*/\1/p' "$out/vm/can.txt")
[ -n "$frames" ] || fail "no frame count in the summary"
"$python" "$here/decode_candump.py" "$dbc" "$out/vm/candump.log" "$frames" ||
  fail "the candump log does not decode with $dbc"

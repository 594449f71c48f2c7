#!/bin/sh
# Builds the host preset for another number of winches (CDPR_WINCH_COUNT=N: the DBC template expanded for
# N nodes, the codec generated from it, everything sized by protocol::kWinchCount) in build/host-winches-N,
# and runs the protocol, winch and simulation tests there: the gtest executables whole, the DBC read by
# python-can/canmatrix against the codec, and the simulator's command-line and CAN-log tests. The robots
# keep their own cable counts (CoGiRo 8 of the N nodes). Not part of run_tests.sh (docs/protocol.md).
#
# Usage: scripts/winch_count_build.sh [N]   (default 9)
set -eu
n=${1:-9}
case $n in '' | *[!0-9]*) echo "winch_count_build.sh: winch count '$n' is not a whole number" >&2; exit 2 ;; esac
root=$(cd "$(dirname "$0")/.." && pwd)
build="$root/build/host-winches-$n"
gtests="protocol_test winch_test sim_plant_test sim_lockstep_test sim_fault_bus_test sim_scenario_loader_test
        sim_run_test coordinator_node_test coordinator_stream_test coordinator_parameter_writer_test"
cd "$root"
mkdir -p "$build"
cmake --preset host -B "$build" -DCDPR_WINCH_COUNT="$n" -DCDPR_BUILD_BENCHMARKS=OFF >"$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
# shellcheck disable=SC2086  # the target list is meant to split
cmake --build "$build" -j2 --target $gtests protocol_vectors protocol_bus_budget cdpr_sim
failed=0
for t in $gtests; do
  exe=$(find "$build" -name "$t" -type f -perm -u+x | head -n 1)
  if "$exe" --gtest_brief=1 >"$build/$t.log" 2>&1; then
    echo "ok   $t ($(grep -o '[0-9]* tests\? from' "$build/$t.log" | head -n 1 | cut -d' ' -f1) tests)"
  else
    echo "FAIL $t (log: $build/$t.log)"; failed=1
  fi
done
if ctest --test-dir "$build" -R '^(protocol_dbc_consistency|cdpr_sim_refuses_bad_input|sim_can_log_python_can)$' \
  -j2 --output-on-failure >"$build/ctest.log" 2>&1; then
  echo "ok   $(grep -c ' Passed ' "$build/ctest.log") of 3 CTest tests (protocol_dbc_consistency, cdpr_sim_refuses_bad_input, sim_can_log_python_can)"
else
  echo "FAIL CTest (log: $build/ctest.log)"; failed=1
fi
"$build/firmware/protocol/protocol_bus_budget" | tail -n 8
exit $failed

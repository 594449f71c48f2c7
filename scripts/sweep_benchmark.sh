#!/usr/bin/env bash
# Speed of cdpr.sweep on dask.distributed (docs/sweeps.md "Speed"), a benchmark, not a test: the same N samples
# (seeds 1..N of one scenario, each cdpr.sim.run in-process) as a plain loop in one process, on a LocalCluster
# of 1 worker and of 2 workers (127.0.0.1, no dashboard), in one run; prints the speed-up of 2 workers over 1
# (target >= 1.7x on 2 idle cores) and dask's overhead per sample against the loop. Measure on an idle machine.
#   ./scripts/sweep_benchmark.sh [--samples N] [--scenario S]   (default 8 samples of cogiro-trajectory)
#   CDPR_SWEEP_BUILD_DIR=build/mine ./scripts/sweep_benchmark.sh   (an already configured build directory)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
if [ -n "${CDPR_SWEEP_BUILD_DIR:-}" ]; then
  build=$(cd "$CDPR_SWEEP_BUILD_DIR" && pwd)
else
  ./scripts/setup.sh
  cmake --preset host >/dev/null
  build="$root/build/host"
fi
cmake --build "$build" --target cdpr_python -- -j2 >/dev/null
PYTHONPATH="$build/host_sim/python" exec /usr/bin/python3 -m cdpr.sweep benchmark "$@"

#!/usr/bin/env bash
# The long fuzz runs: each libFuzzer target (the `fuzz` build preset) for FUZZ_RUNS executions (default 10
# million), from its checked-in corpus, new inputs into build/host-asan/fuzz-long/<target>/corpus (the checked-in
# corpus is not written). A target stops early at its first finding (saved as
# build/host-asan/fuzz-long/<target>/crash-* etc.) or at FUZZ_MAX_SECONDS (default: no limit). Prints one line
# per target and writes it to build/host-asan/fuzz-long/summary.txt.
#   scripts/fuzz_long.sh [target...]        (default: every target of the fuzz build preset)
#   FUZZ_RUNS=10000000 FUZZ_MAX_SECONDS=0 FUZZ_JOBS=1 FUZZ_WORKERS=1
# FUZZ_JOBS > 1 runs that many targets at once (the machine has 2 cores shared with everything else).
# FUZZ_WORKERS=N runs N libFuzzer processes per target on the same corpus folder (each with its own seed,
# FUZZ_RUNS / N executions, picking up the others' new inputs as libFuzzer reloads the folder); the executions
# reported are the sum of the workers' own final counts. (Not fork mode, -fork=N: it restarts its workers every
# few seconds and each re-runs its share of the corpus; forward_statics made 1 703 executions/s with -fork=2
# over its first 309 s, 2 245/s with two workers over their first 90 s, same idle machine.)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
runs=${FUZZ_RUNS:-10000000}
max_seconds=${FUZZ_MAX_SECONDS:-0}
jobs=${FUZZ_JOBS:-1}
workers=${FUZZ_WORKERS:-1}
build=build/host-asan  # the fuzz targets are built in the sanitizer build (CDPR_FUZZ)
out="$build/fuzz-long"

if [ $# -gt 0 ]; then
  targets=("$@")
else
  mapfile -t targets < <(/usr/bin/python3 -c '
import json
for b in json.load(open("CMakePresets.json"))["buildPresets"]:
    if b["name"] == "fuzz":
        print("\n".join(b["targets"]))')
fi

cmake --preset host-asan >/dev/null
cmake --build --preset fuzz -j2 >/dev/null
mkdir -p "$out"

run_one() {
  local t=$1 dir="$out/$1" exe rc dict=()
  exe=$(find "$build/tests/fuzz" -maxdepth 1 -type f -name "$t" -perm -u+x | head -1)
  [ -n "$exe" ] || { echo "$t: no executable in $build/tests/fuzz" >&2; return 1; }
  mkdir -p "$dir/corpus"
  rm -f "$dir"/crash-* "$dir"/timeout-* "$dir"/oom-* "$dir"/leak-*
  case "$t" in robot_model_loader|scenario_loader) dict=(-dict="$root/tests/fuzz/json.dict") ;; esac
  local start=$SECONDS w pids=()
  rm -f "$dir"/log*.txt
  for ((w = 0; w < workers; w++)); do
    (cd "$dir" && exec "$root/$exe" -runs=$(((runs + workers - 1) / workers)) -seed=$((w + 1)) \
        -max_total_time="$max_seconds" -timeout=10 -print_final_stats=1 "${dict[@]}" -artifact_prefix="$root/$dir/" \
        corpus "$root/tests/fuzz/corpus/$t") >"$dir/log.$w.txt" 2>&1 &
    pids+=($!)
  done
  rc=0
  for w in "${pids[@]}"; do wait "$w" || rc=$?; done
  local execs rate units findings seconds=$((SECONDS - start))
  execs=$(cat "$dir"/log.*.txt | awk '/^stat::number_of_executed_units/ {n += $2; k++} END {if (k) print n}')
  rate=$(( ${execs:-0} / (seconds > 0 ? seconds : 1) ))
  units=$(ls "$dir/corpus" | wc -l)
  findings=$(ls "$dir" | grep -c -E '^(crash|timeout|oom|leak)-' || true)
  printf '%-20s executions %-10s exec/s %-7s seconds %-6s corpus %-6s findings %s (exit %s)\n' \
    "$t" "${execs:-?}" "${rate:-?}" "$seconds" "$units" "$findings" "$rc" | tee -a "$out/summary.txt"
  if [ "$findings" != 0 ]; then cat "$dir"/log.*.txt | grep -E 'property violated|runtime error|ERROR:|what\(\)' | head -3; fi
}

echo "== $(date -u +%FT%TZ) runs=$runs max_seconds=$max_seconds jobs=$jobs workers=$workers $(git rev-parse --short HEAD)" | tee -a "$out/summary.txt"
status=0
if [ "$jobs" -le 1 ]; then
  for t in "${targets[@]}"; do run_one "$t" || status=1; done
else
  export -f run_one
  export out build root runs max_seconds workers
  printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one {}' || status=1
fi
grep -q -E 'findings [1-9]' <(tail -n "${#targets[@]}" "$out/summary.txt") && status=1
exit $status

#!/usr/bin/env bash
# clang-tidy (checks in .clang-tidy, each explained there and in docs/reliability.md) and cppcheck over the
# project's own sources, using a host build's compile_commands.json. Any finding in project code fails.
# Usage: scripts/static_analysis.sh [build-dir]     (default build/host; configure it first)
# Both tools cover all of it: libraries, firmware, tools, tests and benchmarks. The product code gets every check
# of .clang-tidy. The tests and benchmarks get the checks below that find a test which does not test what it
# says (a moved-from or dangling value read, an integer division, a stray semicolon, a comparison of a value
# with itself, a float loop counter, ...): the suite's own paths are executed under ASan + UBSan, and the rest
# of .clang-tidy (clang-analyzer-*, performance-*) cost 60 % of a gtest source's time for findings a test does
# not have. STATIC_ANALYSIS_TESTS=0 leaves the test and benchmark sources out of clang-tidy when iterating
# locally.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/host}
[ -f "$build/compile_commands.json" ] || { echo "static_analysis: no $build/compile_commands.json; configure first" >&2; exit 2; }
jobs=${STATIC_ANALYSIS_JOBS:-2}

# Project translation units of this build that still exist (a stale database may name removed files).
# tests/fuzz is built in the clang sanitizer build only (CDPR_FUZZ) and is not in a host database.
export STATIC_ANALYSIS_TESTS=${STATIC_ANALYSIS_TESTS:-1}
mapfile -t sources < <(/usr/bin/python3 - "$build/compile_commands.json" "$(pwd)" <<'PY'
import json, os, sys
root = sys.argv[2]
seen = set()
for entry in json.load(open(sys.argv[1])):
    f = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    # Benchmarks count as tests (measurement code). Google Benchmark's `for (auto _ : state)` is a dead store
    # to clang-analyzer: each such loop carries a NOLINT for that one check.
    is_test = f.endswith("_test.cc") or f.endswith("_benchmark.cc") or f.startswith(root + "/tests/")
    if is_test and os.environ.get("STATIC_ANALYSIS_TESTS") == "0":
        continue
    if f.startswith(root + "/") and "/build/" not in f and os.path.exists(f) and f not in seen:
        seen.add(f)
        print(("test " if is_test else "product ") + f)
PY
)

product=(); tests=()
for entry in "${sources[@]}"; do
  case $entry in
    product\ *) product+=("${entry#product }") ;;
    test\ *) tests+=("${entry#test }") ;;
  esac
done
echo "== clang-tidy on ${#product[@]} product files (every check) and ${#tests[@]} test and benchmark files" \
     "(the tests' checks), $jobs at a time"
# Header filter: this checkout, whatever its path.
header_filter="^$(pwd)/(firmware|hal|host_sim|tests)/"
log="$build/clang-tidy.log"
# One file per clang-tidy, all in one pool of $jobs, a test file with $test_checks. Product files first, the
# largest first within each list (the analyzer's time grows with a file's code), so the pool does not end on one
# long file while the other slot idles.
test_checks=-*,bugprone-use-after-move,bugprone-dangling-handle,bugprone-infinite-loop,bugprone-integer-division
test_checks+=,bugprone-suspicious-semicolon,bugprone-suspicious-missing-comma,bugprone-swapped-arguments
test_checks+=,bugprone-sizeof-expression,bugprone-misplaced-widening-cast,bugprone-incorrect-roundings
test_checks+=,bugprone-too-small-loop-variable,bugprone-signed-char-misuse,bugprone-unused-return-value
test_checks+=,bugprone-undefined-memory-manipulation,bugprone-string-constructor,misc-redundant-expression
test_checks+=,cert-flp30-c,cert-err34-c
tidy_one() {
  local kind=$1 file=$2
  local checks=()
  [ "$kind" = test ] && checks=("--checks=$test_checks")
  clang-tidy -p "$build" --quiet --header-filter="$header_filter" \
      --extra-arg-before=-idirafter/usr/lib/gcc/x86_64-linux-gnu/12/include "${checks[@]}" "$file"
}
export -f tidy_one
export build header_filter test_checks
by_size() { [ $# -eq 0 ] || ls -S "$@"; }
: >"$log"
{ by_size "${product[@]}" | sed 's/^/product /'; by_size "${tests[@]}" | sed 's/^/test /'; } |
  xargs -P "$jobs" -L 1 bash -c 'tidy_one "$1" "$2"' _ >>"$log" 2>&1 || true
# A finding counts when it is located in project code, or has no location (a file clang-tidy could not
# compile). Findings located in system headers (Eigen) are shown but not counted; .clang-tidy says why.
project_findings=$(grep -E "^($(pwd)/(firmware|hal|host_sim|tests)/[^:]+:[0-9]+:[0-9]+: |error: )" "$log" |
                   grep -E '(warning|error): ' || true)
other=$(grep -E '^/[^:]+:[0-9]+:[0-9]+: (warning|error): ' "$log" | grep -v -E "^$(pwd)/" || true)
if [ -n "$other" ]; then
  echo "-- not counted (outside the project's code):"
  echo "$other" | sort -u
fi
if [ -n "$project_findings" ]; then
  grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated|^Suppressed [0-9]+ warnings|^Use -header-filter|^$' "$log"
  echo "static_analysis: $(echo "$project_findings" | wc -l) clang-tidy findings in project code (full log: $log)" >&2
  exit 1
fi
echo "clang-tidy: no findings"

# The one suppression: the controller reads a cable::CableEvaluation only when Evaluate returned kOk, which
# writes every member; it is deliberately not zeroed every cycle (docs/reliability.md).
echo "== cppcheck"
cppcheck --quiet -j "$jobs" --error-exitcode=1 --enable=warning,performance,portability --inline-suppr \
  --std=c++17 --language=c++ --library=googletest \
  -I firmware/cable/public -I firmware/cable_fixed/public -I firmware/fixed_point/public -I hal/public \
  --suppress=missingIncludeSystem --suppress=unmatchedSuppression \
  --suppress=uninitStructMember:firmware/winch/winch_controller.cc \
  firmware hal host_sim tests/support tests/hardening tests/fuzz
echo "== static analysis clean"

#!/usr/bin/env bash
# clang-tidy (checks in .clang-tidy) and cppcheck over the project's own sources, using the host build's
# compile_commands.json. Any finding fails. Usage: scripts/static_analysis.sh [build-dir]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/host}
[ -f "$build/compile_commands.json" ] || { echo "static_analysis: no $build/compile_commands.json; configure first" >&2; exit 2; }

# Project translation units of this build (target-only files are checked by the cross build's warnings).
mapfile -t sources < <(/usr/bin/python3 - "$build/compile_commands.json" "$(pwd)" <<'PY'
import json, os, sys
root = sys.argv[2]
seen = set()
for entry in json.load(open(sys.argv[1])):
    f = os.path.realpath(os.path.join(entry["directory"], entry["file"]))
    if f.startswith(root + "/") and "/build/" not in f and "/tests/fuzz/" not in f and f not in seen:
        seen.add(f)
        print(f)
PY
)

echo "== clang-tidy on ${#sources[@]} files"
# Header filter: this checkout, whatever its path.
header_filter="^$(pwd)/(firmware|hal|host_sim|tests)/"
printf '%s\n' "${sources[@]}" | xargs -P 2 -n 8 clang-tidy -p "$build" --quiet --header-filter="$header_filter" \
    --extra-arg-before=-idirafter/usr/lib/gcc/x86_64-linux-gnu/12/include 2>&1 \
  | grep -v -E '^[0-9]+ warnings? generated|^Suppressed [0-9]+ warnings|^Use -header-filter|^$' | tee "$build/clang-tidy.log"
if grep -q -E 'warning:|error:' "$build/clang-tidy.log"; then
  echo "static_analysis: clang-tidy findings above" >&2
  exit 1
fi

echo "== cppcheck"
cppcheck --quiet --error-exitcode=1 --enable=warning,performance,portability --inline-suppr \
  --std=c++17 --language=c++ -I firmware/cable/public -I firmware/fixed_point/public -I hal/public \
  --suppress=missingIncludeSystem --suppress=unmatchedSuppression \
  firmware hal host_sim tests/support
echo "== static analysis clean"

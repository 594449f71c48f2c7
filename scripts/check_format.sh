#!/usr/bin/env bash
# Checks the C++ sources git tracks against .clang-format (Debian 12's clang-format 14), without changing
# them: prints each file that clang-format would change with the number of lines it would change (removed
# plus added), then the total. The generated protocol headers are left out (generate_codec.py writes them).
#
#   ./scripts/check_format.sh [FILE...]     default: every tracked *.cc and *.h
# Exit code: 0 formatted, 1 not, 2 no clang-format.
set -euo pipefail
cd "$(dirname "$0")/.."
format=${CLANG_FORMAT:-clang-format}
if ! command -v "$format" >/dev/null; then
  echo "check_format: $format not found (apt-get install clang-format)" >&2
  exit 2
fi
if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files '*.cc' '*.h' | grep -v -e '^firmware/protocol/public/protocol/frames\.h$' \
                                                        -e '^firmware/protocol/public/protocol/frame_catalog\.h$')
fi
# One clang-format process over every file finds those it would change (its --dry-run names each
# replacement's file); the line counts are then taken for those alone.
dry_run=$("$format" --style=file --dry-run "${files[@]}" 2>&1) || true
mapfile -t flagged < <(printf '%s\n' "$dry_run" |
                       sed -n 's/^\(.*\):[0-9]*:[0-9]*: \(warning\|error\): code should be clang-formatted.*/\1/p' |
                       sort -u)
other=$(printf '%s\n' "$dry_run" | grep -E '(warning|error): ' | grep -v 'code should be clang-formatted' || true)
if [ -n "$other" ]; then
  echo "$other" >&2
  echo "check_format: $format could not check every file" >&2
  exit 2
fi
total=0
changed=0
for f in "${flagged[@]}"; do
  n=$("$format" --style=file "$f" | diff "$f" - | grep -c '^[<>]' || true)
  if [ "$n" -gt 0 ]; then
    echo "$f: $n lines"
    total=$((total + n))
    changed=$((changed + 1))
  fi
done
echo "check_format: $changed of ${#files[@]} files, $total lines would change"
[ "$total" -eq 0 ]

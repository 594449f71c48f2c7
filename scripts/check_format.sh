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
total=0
changed=0
for f in "${files[@]}"; do
  n=$("$format" --style=file "$f" | diff "$f" - | grep -c '^[<>]' || true)
  if [ "$n" -gt 0 ]; then
    echo "$f: $n lines"
    total=$((total + n))
    changed=$((changed + 1))
  fi
done
echo "check_format: $changed of ${#files[@]} files, $total lines would change"
[ "$total" -eq 0 ]

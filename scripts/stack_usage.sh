#!/usr/bin/env bash
# Stack use of every firmware image in a cross build, from GCC's -fstack-usage files (.su, one line per
# function: frame bytes and static/dynamic/bounded). Per image: the largest frame, a static upper bound (the
# sum of every frame of the image's own objects and the board's -- project code has no recursion, so no call
# chain can use more), and any function with a dynamic frame. newlib's libm/libc are prebuilt without .su
# files and are not counted; the images measure the real high-water mark at run time (board/stack_usage.h).
#   scripts/stack_usage.sh [build-dir]     (default build/cortex-m4f)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build_dir="${1:-${here}/../build/cortex-m4f}"
board_dir="$(find "${build_dir}" -type d -name 'cdpr_board_mps2_an386.dir' | head -1)"
winch_dir="$(find "${build_dir}" -type d -name 'cdpr_winch.dir' | head -1)"
hal_dir="$(find "${build_dir}" -type d -name 'cdpr_hal_mps2_an386.dir' | head -1)"

printf '%-28s %10s %12s  %s\n' image max_frame sum_bound "largest frame (function)"
find "${build_dir}" -name '*.elf' -not -path '*/CMakeFiles/*' | sort | while read -r elf; do
  name="$(basename "${elf}" .elf)"
  obj_dir="$(find "${build_dir}" -type d -name "${name}.dir" -path '*/CMakeFiles/*' | head -1)"
  [ -n "${obj_dir}" ] || continue
  # An image that links the controller library counts its frames too. The symbols are read whole (not grep -q):
  # under pipefail, grep -q leaving early kills nm with SIGPIPE and the test would read as "not linked".
  lib_dirs=()
  symbols="$(arm-none-eabi-nm -C "${elf}")"
  if [ -n "${winch_dir}" ] && grep -q 'WinchController::Step' <<<"${symbols}"; then lib_dirs+=("${winch_dir}"); fi
  if [ -n "${hal_dir}" ] && grep -q 'cdpr::board::LoopbackCan' <<<"${symbols}"; then lib_dirs+=("${hal_dir}"); fi
  # .su fields are tab-separated: location:function, bytes, qualifier.
  find "${obj_dir}" "${board_dir}" "${lib_dirs[@]}" -name '*.su' -exec cat {} + | sort -u | awk -F'\t' -v name="${name}" '
    { sum += $2; if ($2 > max) { max = $2; where = $1 } if ($3 ~ /dynamic/) dyn = dyn " " $1 }
    END {
      sub(/^[^:]*:[0-9]+:[0-9]+:/, "", where)
      printf "%-28s %10d %12d  %s\n", name, max, sum, where
      if (dyn != "") printf "  dynamic frames:%s\n", dyn
    }'
done

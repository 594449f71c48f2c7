#!/usr/bin/env bash
# Stack use of every firmware image in a cross build, from GCC's -fstack-usage files (.su, one line per
# function: frame bytes and static/dynamic/bounded). Per image: the largest frame, a static upper bound (the
# sum of every frame of the objects it is linked from: its own, the board's, and cdpr_winch's and the board
# HAL's where it uses them -- project code has no recursion, so no call chain can use more), and any function
# with a dynamic frame. newlib's libm/libc are prebuilt without .su
# files and are not counted; the images measure the real high-water mark at run time (board/stack_usage.h).
# Which objects those are comes from ninja -t query: a build dir kept across changes also holds the .su files
# of objects no longer built, which would inflate the bound.
#   scripts/stack_usage.sh [build-dir]     (default build/cortex-m4f)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
build_dir="${1:-${here}/../build/cortex-m4f}"

# The objects an output of the build is made from (ninja's explicit inputs), as paths under the build dir.
inputs_of() {
  ninja -C "${build_dir}" -t query "$1" 2>/dev/null | awk '
    /^  input:/ { take = 1; next }
    /^  outputs:/ { take = 0 }
    take && $1 !~ /^\|/ { print $1 }'
}
# The .su files beside objects (GCC writes X.cc.su next to X.cc.obj), for those that have one.
su_of() {
  local obj
  while read -r obj; do
    if [ -f "${build_dir}/${obj%.obj}.su" ]; then echo "${build_dir}/${obj%.obj}.su"; fi
  done
}
winch_lib="$(cd "${build_dir}" && find . -name 'libcdpr_winch.a' | head -1)"
hal_lib="$(cd "${build_dir}" && find . -name 'libcdpr_hal_mps2_an386.a' | head -1)"
printf '%-28s %10s %12s  %s\n' image max_frame sum_bound "largest frame (function)"
find "${build_dir}" -name '*.elf' -not -path '*/CMakeFiles/*' | sort | while read -r elf; do
  name="$(basename "${elf}" .elf)"
  rel="${elf#"${build_dir}"/}"
  objects="$(inputs_of "${rel}")"
  if [ -z "${objects}" ]; then
    echo "stack_usage: ninja -t query names no objects for ${rel}: a Ninja build dir (every preset is one) is needed" >&2
    exit 2
  fi
  # An image that links the controller library counts its frames too. The symbols are read whole (not grep -q):
  # under pipefail, grep -q leaving early kills nm with SIGPIPE and the test would read as "not linked".
  symbols="$(arm-none-eabi-nm -C "${elf}")"
  if [ -n "${winch_lib}" ] && grep -q 'WinchController::Step' <<<"${symbols}"; then
    objects+=$'\n'"$(inputs_of "${winch_lib#./}")"
  fi
  if [ -n "${hal_lib}" ] && grep -q 'cdpr::board::LoopbackCan' <<<"${symbols}"; then
    objects+=$'\n'"$(inputs_of "${hal_lib#./}")"
  fi
  # .su fields are tab-separated: location:function, bytes, qualifier.
  su_of <<<"${objects}" | sort -u | xargs -r cat | sort -u | awk -F'\t' -v name="${name}" '
    { sum += $2; if ($2 > max) { max = $2; where = $1 } if ($3 ~ /dynamic/) dyn = dyn " " $1 }
    END {
      sub(/^[^:]*:[0-9]+:[0-9]+:/, "", where)
      printf "%-28s %10d %12d  %s\n", name, max, sum, where
      if (dyn != "") printf "  dynamic frames:%s\n", dyn
    }'
done

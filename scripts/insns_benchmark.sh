#!/usr/bin/env bash
# Instructions per cable evaluation under QEMU -icount shift=0: builds the benchmark image in the core's
# preset build tree (unless --no-build) and runs it.
#   --core cortex-m4f (default): cable_insns_benchmark on mps2-an386; last line
#       `insns_per_eval ours=<N> literal=<M> c1=<K>`; --max-ours / --min-ratio check ours <= N and
#       literal / ours >= R (the goals: 150 and 6).
#   --core cortex-m3: cable_fixed_insns_benchmark on mps2-an385 (no FPU); last line
#       `insns_per_eval fixed=<N> softfloat=<M> literal=<K>`; --max-ours / --min-ratio check fixed <= N and
#       softfloat / fixed >= R (the goals: 400 and 5).
#   scripts/insns_benchmark.sh [--core cortex-m4f|cortex-m3] [--build-dir DIR] [--no-build] [--max-ours N] [--min-ratio R]
# Instruction counts are deterministic, so such a check is reproducible (it is not a timing test).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
core=cortex-m4f
build_dir=""
build=1
max_ours=""
min_ratio=""
while [ $# -gt 0 ]; do
  case "$1" in
    --core) core="$2"; shift 2 ;;
    --build-dir) build_dir="$2"; shift 2 ;;
    --no-build) build=0; shift ;;
    --max-ours) max_ours="$2"; shift 2 ;;
    --min-ratio) min_ratio="$2"; shift 2 ;;
    *) echo "usage: $0 [--core cortex-m4f|cortex-m3] [--build-dir DIR] [--no-build] [--max-ours N] [--min-ratio R]" >&2; exit 2 ;;
  esac
done
case "${core}" in
  cortex-m4f) target=cable_insns_benchmark; machine=mps2-an386; ours_key=ours; base_key=literal
              line_re='^insns_per_eval ours=[0-9]+ literal=[0-9]+ c1=[0-9]+$' ;;
  cortex-m3) target=cable_fixed_insns_benchmark; machine=mps2-an385; ours_key=fixed; base_key=softfloat
             line_re='^insns_per_eval fixed=[0-9]+ softfloat=[0-9]+ literal=[0-9]+$' ;;
  *) echo "insns_benchmark: unknown core ${core}" >&2; exit 2 ;;
esac
[ -n "${build_dir}" ] || build_dir="${here}/../build/${core}"

if [ "${build}" -eq 1 ]; then
  if [ ! -f "${build_dir}/CMakeCache.txt" ]; then
    (cd "${here}/.." && cmake --preset "${core}" >/dev/null)
  fi
  cmake --build "${build_dir}" --target "${target}" -j2 >/dev/null
fi
image="${build_dir}/firmware/target_tests/${target}.elf"

output="$("${here}/qemu_run.sh" --timeout 60 --machine "${machine}" "${image}" 2> >(grep -v 'has no peer' >&2))"
echo "${output}"
line="$(echo "${output}" | grep -E "${line_re}" | tail -1)"
if [ -z "${line}" ]; then
  echo "insns_benchmark: no insns_per_eval line in the output" >&2
  exit 1
fi
ours="$(echo "${line}" | sed -E "s/.* ${ours_key}=([0-9]+).*/\1/")"
base="$(echo "${line}" | sed -E "s/.* ${base_key}=([0-9]+).*/\1/")"
status=0
if [ -n "${max_ours}" ] && [ "${ours}" -gt "${max_ours}" ]; then
  echo "insns_benchmark: ${ours_key}=${ours} is above the goal of ${max_ours} instructions per evaluation" >&2
  status=1
fi
if [ -n "${min_ratio}" ] && ! awk -v l="${base}" -v o="${ours}" -v r="${min_ratio}" 'BEGIN { exit !(l >= r * o) }'; then
  echo "insns_benchmark: ${base_key}/${ours_key} = ${base}/${ours} is below the goal ratio ${min_ratio}" >&2
  status=1
fi
exit "${status}"

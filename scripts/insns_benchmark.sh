#!/usr/bin/env bash
# Instructions per cable evaluation on the Cortex-M4F (QEMU mps2-an386, -icount shift=0): builds the
# cable_insns_benchmark image in the cortex-m4f preset's build tree (unless --no-build) and runs it.
# Prints the image's report; its last line is `insns_per_eval ours=<N> literal=<M> c1=<K>`.
#   scripts/insns_benchmark.sh [--build-dir DIR] [--no-build] [--max-ours N] [--min-ratio R]
# --max-ours / --min-ratio turn the goal of issue 2 section 5 (ours <= 150, literal / ours >= 6) into an exit
# status; instruction counts are deterministic, so such a check is reproducible (it is not a timing test).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
build_dir="${here}/../build/cortex-m4f"
build=1
max_ours=""
min_ratio=""
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --no-build) build=0; shift ;;
    --max-ours) max_ours="$2"; shift 2 ;;
    --min-ratio) min_ratio="$2"; shift 2 ;;
    *) echo "usage: $0 [--build-dir DIR] [--no-build] [--max-ours N] [--min-ratio R]" >&2; exit 2 ;;
  esac
done

if [ "${build}" -eq 1 ]; then
  if [ ! -f "${build_dir}/CMakeCache.txt" ]; then
    (cd "${here}/.." && cmake --preset cortex-m4f >/dev/null)
  fi
  cmake --build "${build_dir}" --target cable_insns_benchmark -j2 >/dev/null
fi
image="${build_dir}/firmware/target_tests/cable_insns_benchmark.elf"

output="$("${here}/qemu_run.sh" --timeout 60 "${image}" 2> >(grep -v 'has no peer' >&2))"
echo "${output}"
line="$(echo "${output}" | grep -E '^insns_per_eval ours=[0-9]+ literal=[0-9]+ c1=[0-9]+$' | tail -1)"
if [ -z "${line}" ]; then
  echo "insns_benchmark: no insns_per_eval line in the output" >&2
  exit 1
fi
ours="$(echo "${line}" | sed -E 's/.*ours=([0-9]+).*/\1/')"
literal="$(echo "${line}" | sed -E 's/.*literal=([0-9]+).*/\1/')"
status=0
if [ -n "${max_ours}" ] && [ "${ours}" -gt "${max_ours}" ]; then
  echo "insns_benchmark: ours=${ours} is above the goal of ${max_ours} instructions per evaluation" >&2
  status=1
fi
if [ -n "${min_ratio}" ] && ! awk -v l="${literal}" -v o="${ours}" -v r="${min_ratio}" 'BEGIN { exit !(l >= r * o) }'; then
  echo "insns_benchmark: literal/ours = ${literal}/${ours} is below the goal ratio ${min_ratio}" >&2
  status=1
fi
exit "${status}"

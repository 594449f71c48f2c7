#!/usr/bin/env bash
# Runs a firmware image on QEMU's mps2-an386 (Cortex-M4F) with the semihosting console on stdout and
# deterministic instruction counting; exits with the image's own exit status (SYS_EXIT_EXTENDED).
#   scripts/qemu_run.sh [--timeout SECONDS] [--machine mps2-an386|mps2-an385] image.elf
# A hung image is killed after the timeout (default 60 s): exit status 124, "qemu_run: timeout" on stderr.
# -icount shift=0,align=off,sleep=off: one instruction is one nanosecond of virtual time, so SysTick
# (25 MHz) advances once per 40 instructions and counts are the same run after run.
set -euo pipefail

timeout_s=60
machine=mps2-an386
if [ "${1:-}" = "--timeout" ]; then
  timeout_s="$2"
  shift 2
fi
# --machine mps2-an385: the Cortex-M3 board without an FPU (the soft-float / fixed-point images).
if [ "${1:-}" = "--machine" ]; then
  machine="$2"
  shift 2
fi
case "${machine}" in
  mps2-an386) cpu=cortex-m4 ;;
  mps2-an385) cpu=cortex-m3 ;;
  *) echo "qemu_run: unknown machine ${machine}" >&2; exit 2 ;;
esac
if [ $# -ne 1 ] || [ ! -f "$1" ]; then
  echo "usage: $0 [--timeout SECONDS] [--machine mps2-an386|mps2-an385] image.elf" >&2
  exit 2
fi
image="$1"
qemu="${QEMU_SYSTEM_ARM:-qemu-system-arm}"

set +e
timeout --kill-after=5 "${timeout_s}" "${qemu}" \
  -M "${machine}" -cpu "${cpu}" \
  -nodefaults -display none -monitor none -serial null -net none \
  -chardev stdio,id=sh0,signal=off \
  -semihosting-config enable=on,target=native,chardev=sh0 \
  -icount shift=0,align=off,sleep=off \
  -kernel "${image}" </dev/null
status=$?
set -e
if [ "${status}" -eq 124 ] || [ "${status}" -eq 137 ]; then
  echo "qemu_run: timeout after ${timeout_s} s running ${image}" >&2
fi
# On stderr, which CTest matches with stdout: a test that passes on its output's pattern (which makes CTest
# ignore the exit status) can require this line as well.
echo "qemu_run: exit status ${status}" >&2
exit "${status}"

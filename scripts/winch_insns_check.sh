#!/usr/bin/env bash
# Instructions per winch control cycle against their bounds: runs the winch image under QEMU
# (scripts/qemu_run.sh, -icount shift=0: deterministic counts, the same binary gives the same figures)
# and checks its `insns_per_cycle` line. Not a timing test: the counts are instructions, not time.
#   scripts/winch_insns_check.sh --max-mean N [--max-plain-mean N] [--max-exchange N] image.elf
# mean: every tracked operational cycle; plain: cycles without frames; exchange: cycles with Sync +
# setpoint received and feedback sent (their maximum is the worst frame cycle of the run).
set -euo pipefail

here="$(cd "$(dirname "$0")" && pwd)"
max_mean=""
max_plain_mean=""
max_exchange=""
while [ $# -gt 1 ]; do
  case "$1" in
    --max-mean) max_mean="$2"; shift 2 ;;
    --max-plain-mean) max_plain_mean="$2"; shift 2 ;;
    --max-exchange) max_exchange="$2"; shift 2 ;;
    *) break ;;
  esac
done
if [ $# -ne 1 ] || [ -z "${max_mean}" ]; then
  echo "usage: $0 --max-mean N [--max-plain-mean N] [--max-exchange N] image.elf" >&2
  exit 2
fi

out="$("${here}/qemu_run.sh" --timeout 60 "$1" 2>/dev/null)" || {
  echo "winch_insns_check: the image failed (exit $?)" >&2
  echo "${out}"
  exit 1
}
line="$(echo "${out}" | grep '^insns_per_cycle ' || true)"
if [ -z "${line}" ]; then
  echo "winch_insns_check: no insns_per_cycle line in the image's output" >&2
  exit 1
fi
echo "${line}"
field() { echo "${line}" | sed -n "s/.* $1=\([0-9][0-9]*\).*/\1/p"; }
status=0
check() {  # name value bound
  if [ -n "$3" ]; then
    if [ -z "$2" ]; then
      echo "winch_insns_check: $1 missing" >&2
      status=1
    elif [ "$2" -gt "$3" ]; then
      echo "winch_insns_check: $1 = $2 instructions, above the bound $3" >&2
      status=1
    else
      echo "winch_insns_check: $1 = $2 <= $3"
    fi
  fi
}
check mean "$(field mean)" "${max_mean}"
check plain_mean "$(field plain_mean)" "${max_plain_mean}"
check exchange_max "$(field exchange_max)" "${max_exchange}"
exit "${status}"

#!/bin/sh
# scripts/vm/run_in_vm.sh on a machine that cannot boot the VM: it exits 77 (CTest's skip) with the reason,
# and leaves no kernel behind. Two such machines are played: one without the emulator, one where Debian's
# kernel package cannot be had (a package name that does not exist, into an empty cache).
set -u
runner=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

CDPR_VM_QEMU=/nonexistent/qemu-system-x86_64 "$runner" --cache "$work/a" -- true >"$work/out" 2>&1
status=$?
cat "$work/out"
[ "$status" -eq 77 ] || fail "no emulator: exit $status, expected 77"
grep -q '^run_in_vm: skipped: no /nonexistent/qemu-system-x86_64 ' "$work/out" || fail "no emulator: no reason printed"

# The emulator check must pass to get to the kernel (/bin/true is never started: the kernel step skips first),
# whatever CDPR_VM_QEMU the caller has set or whether this machine has qemu at all.
CDPR_VM_QEMU=/bin/true CDPR_VM_KERNEL_PACKAGE=linux-image-0.0-cdpr-nonexistent-amd64 \
  "$runner" --cache "$work/b" -- true >"$work/out" 2>&1
status=$?
cat "$work/out"
[ "$status" -eq 77 ] || fail "no kernel package: exit $status, expected 77"
# A machine that lacks busybox-static, kmod or dpkg skips one step earlier, for that reason.
grep -q -E '^run_in_vm: skipped: (.*linux-image-0.0-cdpr-nonexistent-amd64|no (busybox|depmod|dpkg-deb|flock) )' \
  "$work/out" || fail "no kernel package: no reason"
[ ! -e "$work/b/kernel" ] || fail "no kernel package: a kernel directory was left behind"
echo "PASS: both skip with their reason"

#!/usr/bin/env bash
# Runs one command in a throw-away Linux VM whose kernel has SocketCAN, with vcan0 (classic) and vcan1
# (CAN FD, mtu 72) up, and returns the command's exit code and output.
#
#   scripts/vm/run_in_vm.sh [--cache DIR] [--timeout SECONDS] [--cwd DIR] [--out DIR] -- COMMAND [ARG...]
#
# The kernel is Debian's (the package linux-image-amd64 depends on), fetched with `apt-get download` and
# unpacked with `dpkg-deb -x` into the cache directory (default build/vm); nothing is installed on the host and
# a cached .deb is never downloaded again. The initramfs is busybox-static plus the CAN and 9p modules in
# modules.dep order (scripts/vm/guest_init.sh). The host's / is shared read-only over virtio-9p and the guest
# chroots into it, so the host build's binaries run there with their libraries. The guest may write anywhere
# (a tmpfs overlay keeps those writes in its memory, /tmp included, which shows the host's); only a per-run
# directory, $CDPR_VM_OUT inside the guest, reaches the host: shared read-write for results, kept as --out DIR
# after the run (else deleted). No network device (-nic none).
# In the guest the command runs as root with CDPR_VM_GUEST=1; its stdout and stderr are printed here after the
# VM powers off.
#
# Exit status: the command's; 77 when no VM can be had here (no qemu-system-x86_64, no kernel package), with
# the reason on stderr; 124 when the VM ran out of time; 125 when the VM failed before the command ended.
# CDPR_VM_QEMU and CDPR_VM_KERNEL_PACKAGE name another emulator or kernel package (the skip tests use them).
# CDPR_VM_ACCEL=kvm asks for KVM (default TCG: CI machines have no usable /dev/kvm; one that had the device
# hung the guest under KVM).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
cache="$repo/build/vm"
timeout_s=300
cwd=$PWD
keep_out=
while [ $# -gt 0 ]; do
  case "$1" in
    --cache) cache=$2; shift 2 ;;
    --timeout) timeout_s=$2; shift 2 ;;
    --cwd) cwd=$2; shift 2 ;;
    --out) keep_out=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "run_in_vm: unknown option '$1' (usage: run_in_vm.sh [--cache DIR] [--timeout S] [--cwd DIR] [--out DIR] -- CMD...)" >&2
       exit 2 ;;
  esac
done
[ $# -gt 0 ] || { echo "run_in_vm: no command given" >&2; exit 2; }
cwd=$(cd "$cwd" && pwd)

skip() {
  echo "run_in_vm: skipped: $*" >&2
  exit 77
}

qemu=${CDPR_VM_QEMU:-qemu-system-x86_64}
command -v "$qemu" >/dev/null || skip "no $qemu (Debian package qemu-system-x86)"
for tool in busybox depmod dpkg-deb flock; do
  [ -x "/bin/$tool" ] || [ -x "/usr/bin/$tool" ] || [ -x "/sbin/$tool" ] || [ -x "/usr/sbin/$tool" ] ||
    skip "no $tool on this machine (scripts/setup.sh installs busybox-static, kmod, dpkg and util-linux)"
done
busybox=$(command -v busybox || echo /bin/busybox)
depmod=$(command -v depmod || echo /usr/sbin/depmod)

mkdir -p "$cache"
cache=$(cd "$cache" && pwd)

# --- the kernel: one unpacked Debian kernel package in $cache/kernel, prepared once under a lock ----------
prepare_kernel() {
  if ls "$cache"/kernel/boot/vmlinuz-* >/dev/null 2>&1; then return 0; fi
  local deb
  deb=$(ls "$cache"/linux-image-*-amd64_*.deb 2>/dev/null | head -n1 || true)
  if [ -z "$deb" ]; then
    command -v apt-cache >/dev/null || skip "no apt-cache to name Debian's kernel package"
    local package
    package=${CDPR_VM_KERNEL_PACKAGE:-$(apt-cache depends linux-image-amd64 2>/dev/null |
                                         awk '/Depends: linux-image-[0-9]/ {print $2; exit}')}
    [ -n "$package" ] || skip "apt-cache names no kernel package for linux-image-amd64 (no Debian package lists?)"
    echo "run_in_vm: downloading $package (once, into $cache)" >&2
    (cd "$cache" && apt-get download -q "$package" >"$cache/apt-download.log" 2>&1) ||
      skip "apt-get download $package failed: $(tail -n1 "$cache/apt-download.log")"
    deb=$(ls "$cache"/linux-image-*-amd64_*.deb 2>/dev/null | head -n1 || true)
    [ -n "$deb" ] || skip "apt-get download $package left no .deb in $cache"
  fi
  rm -rf "$cache/kernel.part"
  dpkg-deb -x "$deb" "$cache/kernel.part"
  local version
  version=$(ls "$cache/kernel.part/lib/modules" | head -n1)
  "$depmod" -b "$cache/kernel.part" "$version"
  mv "$cache/kernel.part" "$cache/kernel"
}
exec 9>"$cache/.lock"
flock 9
prepare_kernel
flock -u 9

kernel_image=$(ls "$cache"/kernel/boot/vmlinuz-* | head -n1)
version=${kernel_image##*/vmlinuz-}
modules_root="$cache/kernel/lib/modules/$version"

# --- the modules the guest loads, each after the ones it depends on (modules.dep) -------------------------
# sch_netem: a qdisc that holds frames, for the full-transmit-queue test (vcan itself never fills).
# overlay: the guest's writes over the read-only host root stay in a tmpfs (scripts/vm/guest_init.sh).
wanted=(virtio_pci 9pnet_virtio 9p overlay can can-raw can-dev vcan sch_netem)
declare -A placed=()
order=()
place() {  # $1: a path relative to $modules_root, as modules.dep names it
  local path=$1 line dep
  [ -n "${placed[$path]:-}" ] && return 0
  line=$(grep -E "^${path//./\\.}:" "$modules_root/modules.dep") || { echo "run_in_vm: $path not in modules.dep" >&2; exit 125; }
  for dep in ${line#*:}; do place "$dep"; done
  placed[$path]=1
  order+=("$path")
}
for name in "${wanted[@]}"; do
  path=$(grep -E "/${name}\.ko:" "$modules_root/modules.dep" | head -n1 | cut -d: -f1)
  if [ -z "$path" ]; then
    grep -qE "/${name//-/_}\.ko$|/${name}\.ko$" "$modules_root/modules.builtin" 2>/dev/null && continue
    echo "run_in_vm: kernel $version has no module $name" >&2
    exit 125
  fi
  place "$path"
done

# --- a per-run directory (shared read-write) with the initramfs and the command -------------------------
run_dir=$(mktemp -d "$cache/run.XXXXXX")
[ -n "${CDPR_VM_KEEP:-}" ] || trap 'rm -rf "$run_dir"' EXIT
mkdir "$run_dir/out"
stage="$run_dir/initramfs"
mkdir -p "$stage/bin" "$stage/modules" "$stage/proc" "$stage/sys" "$stage/dev" "$stage/host"
cp "$busybox" "$stage/bin/busybox"
cp "$here/guest_init.sh" "$stage/init"
chmod 755 "$stage/init"
: >"$stage/modules/order"
for path in "${order[@]}"; do
  cp "$modules_root/$path" "$stage/modules/"
  echo "${path##*/}" >>"$stage/modules/order"
done
(cd "$stage" && find . | "$busybox" cpio -o -H newc 2>/dev/null | gzip -1 >"$run_dir/initramfs.cpio.gz")
rm -rf "$stage"

{
  echo '# Written by scripts/vm/run_in_vm.sh; runs chrooted into the host root inside the VM.'
  echo 'set -u'
  echo "run=$(printf %q "$run_dir")"
  echo "export CDPR_VM_GUEST=1 CDPR_VM_OUT=$(printf %q "$run_dir/out") HOME=/tmp TMPDIR=/tmp"
  echo 'ip link add dev vcan0 type vcan && ip link set vcan0 mtu 16 && ip link set vcan0 up &&'
  echo '  ip link add dev vcan1 type vcan && ip link set vcan1 mtu 72 && ip link set vcan1 up ||'
  echo '  { echo "cdpr-vm: creating vcan0/vcan1 failed"; echo 125 >"$run/exit_code"; exit 0; }'
  echo 'export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin'
  echo "cd $(printf %q "$cwd") || exit 0"
  echo 'cut -d" " -f1 /proc/uptime >"$run/command_start_seconds"'
  printf '%q ' "$@"
  echo '>"$run/output" 2>&1 </dev/null'
  echo 'status=$?'
  echo 'cut -d" " -f1 /proc/uptime >"$run/command_end_seconds"'
  echo 'echo $status >"$run/exit_code"'
} >"$run_dir/guest_command.sh"

accel=${CDPR_VM_ACCEL:-}
if [ -z "$accel" ]; then
  accel=tcg
fi
accel_opts=(-accel "$accel")
[ "$accel" = tcg ] && accel_opts=(-accel tcg,thread=multi)

start=$(date +%s.%N)
set +e
timeout --kill-after=5 "$timeout_s" "$qemu" \
  "${accel_opts[@]}" -m 1024 -smp 2 -nodefaults -nographic -nic none -no-reboot \
  -serial "file:$run_dir/console" -monitor none \
  -kernel "$kernel_image" -initrd "$run_dir/initramfs.cpio.gz" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3 cdpr.run=$run_dir" \
  -virtfs "local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap" \
  -virtfs "local,path=$run_dir,mount_tag=cdprrun,security_model=none,multidevs=remap" \
  >"$run_dir/qemu.log" 2>&1
qemu_status=$?
set -e
end=$(date +%s.%N)

[ -f "$run_dir/output" ] && cat "$run_dir/output"
if [ -n "$keep_out" ]; then
  rm -rf "$keep_out"
  mv "$run_dir/out" "$keep_out"
fi
boot=$(cat "$run_dir/boot_seconds" 2>/dev/null || echo '?')
command_start=$(cat "$run_dir/command_start_seconds" 2>/dev/null || echo '?')
command_end=$(cat "$run_dir/command_end_seconds" 2>/dev/null || echo '?')
command_s='?'
[ "$command_end" = '?' ] || command_s=$(awk -v a="$command_start" -v b="$command_end" 'BEGIN {printf "%.1f", b - a}')
wall=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.1f", b - a}')
echo "run_in_vm: kernel $version, $accel, root mounted at ${boot} s (guest clock), vcan up at ${command_start} s, command ${command_s} s, whole VM run ${wall} s" >&2
if [ "$qemu_status" -eq 124 ] || [ "$qemu_status" -eq 137 ]; then
  echo "run_in_vm: the VM ran out of its ${timeout_s} s; the end of its console:" >&2
  tail -n 20 "$run_dir/console" >&2 || true
  exit 124
fi
if [ ! -f "$run_dir/exit_code" ]; then
  echo "run_in_vm: the VM ended (qemu status $qemu_status) before the command did; qemu and console say:" >&2
  cat "$run_dir/qemu.log" >&2 || true
  tail -n 30 "$run_dir/console" >&2 || true
  exit 125
fi
exit "$(cat "$run_dir/exit_code")"

#!/bin/busybox sh
# /init of the VM's initramfs (scripts/vm/run_in_vm.sh builds it): loads the kernel modules in the order the
# runner computed from modules.dep, mounts the host's root (read-only, with a tmpfs overlay) and the run
# directory (read-write) over virtio-9p, and runs the run directory's guest_command.sh chrooted into the host's file system. Powers off at
# the end in every case (an init that exits panics the kernel).
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev

halt_with() {
  echo "cdpr-vm: $*"
  sync
  poweroff -f
}

for module in $(cat /modules/order); do
  insmod "/modules/$module" || halt_with "insmod $module failed"
done

run_dir=
for word in $(cat /proc/cmdline); do
  case "$word" in cdpr.run=*) run_dir=${word#cdpr.run=} ;; esac
done
[ -n "$run_dir" ] || halt_with "no cdpr.run= on the kernel command line"

# The host's root, read-only, under a tmpfs overlay: the guest may write anywhere (ctest writes its Testing/
# directory into the build tree), and every such write stays in the guest's memory; only the run directory,
# mounted last, reaches the host.
mkdir -p /lower /rw /host
mount -t 9p -o trans=virtio,version=9p2000.L,ro,msize=262144,cache=loose hostroot /lower ||
  halt_with "mounting the host's root failed"
mount -t tmpfs rw /rw
mkdir -p /rw/upper /rw/work
mount -t overlay overlay -o lowerdir=/lower,upperdir=/rw/upper,workdir=/rw/work /host ||
  halt_with "the overlay over the host's root failed"
mount -t proc proc /host/proc
mount -t sysfs sys /host/sys
mount -t devtmpfs dev /host/dev
mount -t devpts devpts /host/dev/pts 2>/dev/null
# No tmpfs of its own on /tmp: a checkout or build tree under the host's /tmp (a CI clone) must be visible;
# the overlay already keeps the guest's writes there in its memory.
mount -t tmpfs run /host/run
mount -t tmpfs shm /host/dev/shm 2>/dev/null
mkdir -p "/host$run_dir" 2>/dev/null
mount -t 9p -o trans=virtio,version=9p2000.L,rw,msize=262144 cdprrun "/host$run_dir" || halt_with "mounting the run directory failed"
cut -d' ' -f1 /proc/uptime > "/host$run_dir/boot_seconds"
chroot /host /bin/bash "$run_dir/guest_command.sh"
sync
poweroff -f

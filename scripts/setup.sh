#!/usr/bin/env bash
# Installs, from Debian 12's packages, everything the build, the tests and the plots need.
# Idempotent: when every package is already installed it does nothing (no apt-get call at all).
set -euo pipefail

packages=(
  cmake ninja-build g++ make pkg-config
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev
  gcc-arm-none-eabi binutils-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  qemu-system-arm
  clang libclang-rt-14-dev clang-tidy cppcheck clang-format
  nlohmann-json3-dev
  python3 python3-can python3-msgpack python3-numpy python3-matplotlib python3-canmatrix
  pybind11-dev python3-dev python3-pytest
  python3-dask python3-distributed python3-pandas  # cdpr.sweep: sweeps on dask.distributed (docs/sweeps.md)
  libopenblas0-pthread  # numpy on OpenBLAS, as a fresh Debian 12 has it (through python3-scipy's dependencies)
  iproute2 util-linux
  qemu-system-x86 busybox-static kmod can-utils  # the SocketCAN VM tests (scripts/vm/run_in_vm.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing from Debian's packages: ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
log=$(mktemp -t cdpr-setup.XXXXXX.log)
if ! { "${sudo_cmd[@]}" apt-get update -qq && \
       "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"; } >"$log" 2>&1; then
  echo "setup: apt-get failed; its output:" >&2
  cat "$log" >&2
  exit 1
fi
echo "setup: done (apt log: $log)"

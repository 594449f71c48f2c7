#!/bin/sh
# Installs the cdpr package from a configured build tree into a scratch prefix and builds the consumer
# project (tests/package/consumer) against it with find_package(cdpr): for the host (and runs it), and for
# the Cortex-M4F with the project's toolchain file when arm-none-eabi-g++ is there.
#   package_test.sh SOURCE_DIR BUILD_DIR SCRATCH_DIR
set -eu
src=$1 build=$2 scratch=$3
rm -rf "$scratch"
prefix=$scratch/prefix
cmake --install "$build" --prefix "$prefix" >"$scratch.install.log" 2>&1 || { cat "$scratch.install.log"; exit 1; }
for f in include/cable/catenary.h include/protocol/frames.h include/hal/can_frame.h share/cdpr/cdpr.dbc \
         share/cmake/cdpr/cdpr-config.cmake share/cmake/cdpr/cdprTargets.cmake; do
  [ -f "$prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done

cmake -S "$src/tests/package/consumer" -B "$scratch/host" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$scratch/host"
"$scratch/host/consumer"

if command -v arm-none-eabi-g++ >/dev/null 2>&1; then
  cmake -S "$src/tests/package/consumer" -B "$scratch/cortex-m4f" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" \
        -DCMAKE_TOOLCHAIN_FILE="$src/toolchain/arm-none-eabi-cortex-m4f.cmake" -DCMAKE_FIND_ROOT_PATH="$prefix" \
        >/dev/null
  cmake --build "$scratch/cortex-m4f"
  arm-none-eabi-nm -C "$scratch/cortex-m4f/libconsumer.a" | grep -q " T UnstrainedLengthOfLevelCable" ||
    { echo "FAIL: the cross-built consumer has no UnstrainedLengthOfLevelCable"; exit 1; }
  echo "PASS: consumer built on the host (and ran) and for the Cortex-M4F"
else
  echo "PASS (host only): arm-none-eabi-g++ not found, the cross consumer was not built"
fi

#!/usr/bin/env bash
# Builds and runs every test: the host suite (unit, accuracy, protocol, bus tests in a private network
# namespace, simulator) and the Cortex-M4F images under QEMU. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh

echo "== host: configure, build, test"
cmake --workflow --preset host
echo "== cortex-m4f: cross build, images under qemu-system-arm -M mps2-an386"
cmake --workflow --preset cortex-m4f
echo "== fuzz: bounded libFuzzer runs (clang, ASan + UBSan)"
cmake --workflow --preset fuzz
echo "== all tests passed"

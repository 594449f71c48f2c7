#!/usr/bin/env bash
# Builds and runs every test: the host suite (unit, accuracy, protocol, bus tests in a private network
# namespace, simulator) and the Cortex-M4F images under QEMU; then the hardening checks of docs/reliability.md:
# bounded fuzz runs, the firmware's stack and RAM budgets, the host suite under ASan + UBSan, and static
# analysis (clang-tidy, cppcheck). Exits non-zero on any failure. Each step prints its wall time.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh

step_start=$SECONDS
step() {
  [ -n "${step_name:-}" ] && echo "-- ${step_name}: $((SECONDS - step_start)) s"
  step_name=$1
  step_start=$SECONDS
  echo "== $1"
}

step "host: configure, build, test"
cmake --workflow --preset host
step "cortex-m4f: cross build, images under qemu-system-arm -M mps2-an386"
cmake --workflow --preset cortex-m4f
step "firmware budgets: largest frame, static stack bound, .data + .bss of every image"
./tests/hardening/firmware_budgets.sh build/cortex-m4f
step "fuzz: bounded libFuzzer runs (clang, ASan + UBSan)"
cmake --workflow --preset fuzz
step "host-asan: the host suite under AddressSanitizer + UndefinedBehaviorSanitizer"
# Everything is built with the sanitizers; the end-to-end simulator runs (about 430 s of the suite's 465 s under
# ASan, and run unsanitized by the host step above) are left out here: docs/reliability.md. All of them:
#   cmake --workflow --preset host-asan
cmake --preset host-asan
cmake --build --preset host-asan
ctest --preset host-asan -E "${CDPR_ASAN_EXCLUDE:-^(SimRun|SimFaults|CameraRobot|DynamicPlatform|Issue5/SimSensorFaults)[./]|^sim_udp_}"
step "static analysis: clang-tidy and cppcheck over the project's code"
./scripts/static_analysis.sh build/host
step "done"
echo "== all tests passed in ${SECONDS} s"

#!/usr/bin/env bash
# Builds and runs every test: the host suite (unit, accuracy, protocol, bus tests in a private network
# namespace, simulator), the SocketCAN tests in a Linux VM, the Cortex-M4F images and the Cortex-M3
# fixed-point ones under QEMU; then the hardening checks of docs/reliability.md: the firmware's stack and RAM
# budgets, the host suite and bounded fuzz runs under ASan + UBSan (one clang build), and static analysis
# (clang-tidy, cppcheck). Exits non-zero on any failure. Each step prints its wall time.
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

# CTest's console output, kept so that every skipped test's reason is printed (scripts/skip_reasons.py).
ctest_log=$(mktemp -t cdpr-ctest.XXXXXX)
trap 'rm -f "$ctest_log"' EXIT

step "host: configure, build, test"
cmake --workflow --preset host 2>&1 | tee "$ctest_log"
/usr/bin/python3 scripts/skip_reasons.py "$ctest_log" build/host
step "python: the bindings' tests on OpenBLAS in a newcomer's environment (no OPENBLAS_* variables)"
# A development machine's environment can pin OpenBLAS's CPU detection (OPENBLAS_CORETYPE); a fresh Debian's
# does not, and numpy's results then differ in the last bits. The tests must hold for either.
unset_openblas=()
for v in $(compgen -e | grep '^OPENBLAS_' || true); do unset_openblas+=(-u "$v"); done
env "${unset_openblas[@]}" /usr/bin/python3 -c 'import numpy, sys
blas = sorted({l.split()[-1] for l in open("/proc/self/maps") if "blas" in l.lower()} or {"?"})
print("numpy", numpy.__version__, "on", blas[0])'
env "${unset_openblas[@]}" ctest --preset host -R '^python_bindings$' --output-on-failure
step "vm: SocketCAN tests in a Debian-kernel VM (scripts/vm/run_in_vm.sh; skip where no VM can be had)"
ctest --preset host-vm 2>&1 | tee "$ctest_log"
/usr/bin/python3 scripts/skip_reasons.py "$ctest_log" build/host
step "cortex-m4f: cross build, images under qemu-system-arm -M mps2-an386"
cmake --workflow --preset cortex-m4f
step "cortex-m3: fixed-point cable images under qemu-system-arm -M mps2-an385"
cmake --workflow --preset cortex-m3
step "firmware budgets: largest frame, static stack bound, .data + .bss of every image"
./tests/hardening/firmware_budgets.sh build/cortex-m4f
step "host-asan: the host suite and the bounded libFuzzer runs under AddressSanitizer + UndefinedBehaviorSanitizer (clang; one accuracy run left out)"
# One build serves both: every library is compiled by clang with ASan + UBSan and the fuzzers' coverage
# instrumentation (CMakeLists.txt, CDPR_FUZZ); the fuzz_* tests run each target for 10 s from its corpus.
# One test is left out here (it runs in the host step): the 60-pose self-calibration on the committed seed,
# an accuracy figure whose 219 s under the sanitizers were half this step's test time; its code path (an
# accepted calibration, written to every winch, the second run) runs here in
# SelfCalibrationRun.AShortCalibrationIsAcceptedAndEveryWinchTakesIt. CDPR_ASAN_EXCLUDE=<ctest regex> leaves
# more out when iterating locally.
asan_exclude='^SelfCalibrationRun\.CogiroMeetsTheTargetsOnTheCommittedSeedAndWritesTheWinches$'
if [ -n "${CDPR_ASAN_EXCLUDE:-}" ]; then asan_exclude="$asan_exclude|$CDPR_ASAN_EXCLUDE"; fi
cmake --preset host-asan
cmake --build --preset host-asan
ctest --preset host-asan -E "$asan_exclude" 2>&1 | tee "$ctest_log"
/usr/bin/python3 scripts/skip_reasons.py "$ctest_log" build/host-asan
step "format: the C++ sources as .clang-format says (scripts/check_format.sh, ~2 s)"
./scripts/check_format.sh
step "static analysis: clang-tidy and cppcheck over the project's code"
./scripts/static_analysis.sh build/host
step "done"
echo "== all tests passed in ${SECONDS} s"

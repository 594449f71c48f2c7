#!/usr/bin/env python3
"""Flat instruction profile of a firmware image under QEMU mps2-an386 (where the instructions go).

Runs the image one instruction per translation block (-singlestep -d exec,nochain) and counts the executed
instructions per function (symbols from arm-none-eabi-nm). With --window FUNC only the instructions
executed between an entry of FUNC and its return (to the instruction after the call) are counted, with
callees, so `--window 'cdpr::winch::WinchController::Step(cdpr::hal::Tick const&)'` profiles one control
cycle and prints the mean and maximum per call. Counts are instructions, as with -icount shift=0; the run
is slower (minutes), so use it to look, and scripts/qemu_run.sh to measure.

--annotate FUNC prints FUNC's disassembly with the executions per call of each instruction, --callers FUNC
the call sites of FUNC, --by-source the innermost inlined function of each instruction (needs -g).

  scripts/qemu_profile.py [--window FUNC] [--top N] [--annotate FUNC] [--callers FUNC] [--by-source] image.elf
"""

import argparse
import bisect
import os
import re
import subprocess
import sys
import tempfile
from collections import Counter


def symbols(image):
    out = subprocess.run(["arm-none-eabi-nm", "-C", "-n", "-S", "--defined-only", image], check=True,
                         capture_output=True, text=True).stdout
    starts, names = [], []
    for line in out.splitlines():
        m = re.match(r"([0-9a-f]+) (?:([0-9a-f]+) )?([tTwW]) (.*)$", line)
        if m:
            starts.append(int(m.group(1), 16) & ~1)
            names.append(m.group(4))
    return starts, names


def annotate(image, function, pcs, calls):
    out = subprocess.run(["arm-none-eabi-objdump", "-d", "-C", "--no-show-raw-insn", image], check=True,
                         capture_output=True, text=True).stdout
    printing = False
    for line in out.splitlines():
        if re.match(r"[0-9a-f]+ <.*>:$", line):
            printing = line.endswith(f"<{function}>:")
            if printing:
                print(line)
            continue
        if printing:
            m = re.match(r"\s*([0-9a-f]+):", line)
            n = pcs.get(int(m.group(1), 16), 0) if m else 0
            print(f"{n / max(calls, 1):8.2f} {line}")


def by_source(image, pcs, calls, top):
    addresses = sorted(pcs)
    out = subprocess.run(["arm-none-eabi-addr2line", "-a", "-i", "-f", "-C", "-e", image] + [hex(a) for a in addresses],
                         check=True, capture_output=True, text=True).stdout.splitlines()
    innermost = {}
    i = 0
    while i < len(out):
        address = int(out[i], 16)
        function, line = out[i + 1], out[i + 2]  # -i lists the innermost inlined function first
        innermost[address] = (re.sub(r"\(.*", "", function), os.path.basename(line.split(" ")[0]))
        i += 3
        while i < len(out) and not out[i].startswith("0x"):
            i += 1
    per_function = Counter()
    per_line = Counter()
    for address in addresses:
        function, line = innermost[address]
        per_function[function] += pcs[address]
        per_line[f"{line} {function}"] += pcs[address]
    print("by innermost inlined function:")
    for name, n in per_function.most_common(top):
        print(f"{n / max(calls, 1):9.1f}  {name}")
    print("by source line:")
    for name, n in per_line.most_common(top):
        print(f"{n / max(calls, 1):9.1f}  {name}")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--window", help="count only inside calls of this (demangled) function")
    p.add_argument("--top", type=int, default=40)
    p.add_argument("--min-call", type=int, default=0,
                   help="with --window: count only calls of at least this many instructions (e.g. frame cycles)")
    p.add_argument("--annotate", action="append", default=[],
                   help="print this function's disassembly with the executions of each instruction")
    p.add_argument("--by-source", action="store_true",
                   help="attribute instructions to the innermost inlined function and its source line")
    p.add_argument("--callers", help="also count the call sites (function+offset) of this function")
    p.add_argument("--timeout", type=int, default=1200)
    p.add_argument("image")
    args = p.parse_args()
    starts, names = symbols(args.image)
    entry = None
    if args.window:
        matches = [s for s, n in zip(starts, names) if n == args.window]
        if not matches:
            sys.exit(f"qemu_profile: no function named {args.window!r} in {args.image}")
        entry = matches[0]

    callee = None
    if args.callers:
        callee = next((s for s, n in zip(starts, names) if n == args.callers), None)
        if callee is None:
            sys.exit(f"qemu_profile: no function named {args.callers!r} in {args.image}")
    call_sites = Counter()

    tmp = tempfile.mkdtemp(prefix="qemu_profile.")
    fifo = os.path.join(tmp, "trace")
    os.mkfifo(fifo)
    qemu = subprocess.Popen(
        ["timeout", str(args.timeout), os.environ.get("QEMU_SYSTEM_ARM", "qemu-system-arm"),
         "-M", "mps2-an386", "-cpu", "cortex-m4", "-nodefaults", "-display", "none", "-monitor", "none",
         "-serial", "null", "-net", "none", "-chardev", "stdio,id=sh0,signal=off",
         "-semihosting-config", "enable=on,target=native,chardev=sh0",
         "-icount", "shift=0,align=off,sleep=off", "-singlestep", "-d", "exec,nochain", "-D", fifo,
         "-kernel", args.image], stdin=subprocess.DEVNULL, stdout=sys.stderr)
    pcs = Counter()
    per_call = []
    inside = entry is None
    call_pcs, call_sites_now = pcs, call_sites
    return_pc = None
    count = 0
    previous = None
    trace = re.compile(r"Trace \d+: 0x[0-9a-f]+ \[[0-9a-f]+/([0-9a-f]+)/")
    with open(fifo) as f:
        for line in f:
            m = trace.match(line)
            if not m:
                continue
            pc = int(m.group(1), 16)
            if entry is not None:
                if not inside and pc == entry and previous is not None:
                    inside, return_pc, count = True, previous + 4, 0
                    call_pcs, call_sites_now = Counter(), Counter()
                elif inside and pc == return_pc:
                    inside = False
                    if count >= args.min_call:
                        per_call.append(count)
                        pcs.update(call_pcs)
                        call_sites.update(call_sites_now)
            else:
                call_pcs, call_sites_now = pcs, call_sites
            if inside:
                if pc == callee and previous is not None:
                    call_sites_now[previous] += 1
                call_pcs[pc] += 1
                count += 1
            previous = pc
    qemu.wait()
    os.remove(fifo)
    os.rmdir(tmp)

    by_function = Counter()
    for pc, n in pcs.items():
        i = bisect.bisect_right(starts, pc) - 1
        by_function[names[i] if i >= 0 else hex(pc)] += n
    total = sum(by_function.values())
    calls = len(per_call) if entry is not None else 1
    print(f"qemu_profile: {total} instructions" + (f" in {calls} calls of {args.window}: mean "
          f"{total / max(calls, 1):.0f}, max {max(per_call, default=0)}" if entry is not None else ""))
    for name, n in by_function.most_common(args.top):
        print(f"{n / max(calls, 1):9.1f} {100.0 * n / max(total, 1):5.1f} %  {name}")
    if args.by_source:
        by_source(args.image, pcs, calls, args.top)
    for function in args.annotate:
        annotate(args.image, function, pcs, calls)
    for site, n in call_sites.most_common(args.top):
        i = bisect.bisect_right(starts, site) - 1
        print(f"{n / max(calls, 1):9.2f} calls from {names[i]}+{site - starts[i]:#x}")
    return qemu.returncode


if __name__ == "__main__":
    sys.exit(main())

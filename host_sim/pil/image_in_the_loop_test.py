#!/usr/bin/env python3
"""CTest pil.image_in_the_loop (cortex-m4f preset; docs/image_in_the_loop.md): a short image-in-the-loop run
(host_sim/pil/pil-short.json, 4.2 s simulated) against the host-compiled winches (scripts/image_in_the_loop.py:
L0 within 5 um, tracking within 0.05 mm, same states and faults, two image runs byte-identical), then the
link's bad input and the clear errors: a tick frame with a bad checksum, a bad length, out of sequence and a
skipped tick (silent link) each stop the run with exit 2 and a message naming winch 3 and the counter the
image reported, with the winch in hold (bus_off); a missing image, a host ELF, an ARM image that is not the
PIL image, the link's echo image (no winch), a missing QEMU each give exit 2 and their own message.

  image_in_the_loop_test.py --cdpr-sim PATH --image winch_pil_image.elf --other-image ANY_OTHER_ARM.elf
                            --echo-image pil_link_echo_image.elf

Exit 77 (CTest: skipped, with the reason) when the host's cdpr_sim is not built: it comes from the host
preset, which scripts/run_tests.sh builds before the cortex-m4f one.
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCENARIO = os.path.join(HERE, "pil-short.json")

failures = []


def check(name, ok, detail=""):
    print(f"{'ok  ' if ok else 'FAIL'} {name}" + (f": {detail}" if detail and not ok else ""))
    if not ok:
        failures.append(name)


def sim(cdpr_sim, *args, timeout=300):
    p = subprocess.run([cdpr_sim, "--scenario", SCENARIO, "--quiet", "--out", os.path.join(os.getcwd(), "pil_test_out"),
                        *args], capture_output=True, text=True, timeout=timeout)
    return p.returncode, p.stdout + p.stderr


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cdpr-sim", required=True)
    ap.add_argument("--image", required=True)
    ap.add_argument("--other-image", required=True, help="an ARM image that is not the PIL image")
    ap.add_argument("--echo-image", required=True, help="pil_link_echo_image.elf: speaks the link, is no winch")
    args = ap.parse_args()
    if not os.path.isfile(args.cdpr_sim):
        print(f"SKIP: the host simulator {args.cdpr_sim} is not built (build the host preset first: "
              "cmake --workflow --preset host)")
        return 77

    p = subprocess.run([sys.executable, os.path.join(ROOT, "scripts/image_in_the_loop.py"), "--cdpr-sim", args.cdpr_sim,
                        "--image", args.image, "--out", os.path.join(os.getcwd(), "pil_compare"),
                        "--scenario", SCENARIO], capture_output=True, text=True, timeout=600)
    print(p.stdout, end="")
    check("host-compiled vs images: every target met", p.returncode == 0 and "all targets met" in p.stdout, p.stderr)

    for kind, counter in (("checksum", "1 checksum error(s)"), ("length", "1 bad length"),
                          ("sequence", "1 out of sequence"), ("silent", "1 time gap(s) (silent link)")):
        rc, out = sim(args.cdpr_sim, "--winch-image", args.image, "--link-fault", f"{kind}:3@1.0")
        expected = f"winch 3 image: the image reports a link fault ({counter}) and holds; state hold, fault bus_off"
        check(f"link fault {kind}: run stops (2), node and counter named, winch holds", rc == 2 and expected in out,
              f"rc {rc}: {out.strip()[-400:]}")

    cases = (
        ("missing image", ["--winch-image", "/nonexistent/winch.elf"], "winch image '/nonexistent/winch.elf': No such file"),
        ("host ELF as image", ["--winch-image", args.cdpr_sim], "not a 32-bit little-endian ARM ELF"),
        ("another ARM image", ["--winch-image", args.other_image], "no ready message from the image (QEMU exited"),
        ("the link's echo image", ["--winch-image", args.echo_image], "not the image of this simulator"),
        ("missing QEMU", ["--winch-image", args.image, "--qemu", "/nonexistent/qemu-system-arm"],
         "QEMU '/nonexistent/qemu-system-arm' not found"),
    )
    for name, extra, message in cases:
        rc, out = sim(args.cdpr_sim, *extra, timeout=120)
        check(f"{name}: exit 2 and '{message}'", rc == 2 and message in out, f"rc {rc}: {out.strip()[-400:]}")

    print(f"{len(failures)} failure(s)" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""An unmodified python-can (Debian's python3-can, interface udp_multicast) on the UDP bus of an
image-in-the-loop run decodes the winch images' heartbeats and feedback with docs/cdpr.dbc
(python3-canmatrix). Checks, per winch of the run (one per cable of the scenario's robot, from the run's JSON
summary; the DBC may define more nodes, which must stay silent): heartbeats at the DBC's 100 ms cycle over the run with no
sequence gap, the states pre-operational -> operational -> hold in that order (the run's end:
the trajectory done, every winch holds), and feedback frames whose signals decode inside their DBC ranges.
Runs only inside a private lo-only network namespace (scripts/run_in_netns.sh; CTest pil.python_can_images).

  python_can_images_test.py <cdpr.dbc> <cdpr_sim> <winch_pil_image.elf> <scenario.json> <out dir>
"""
import json
import logging
import os
import subprocess
import sys
import threading
import warnings

warnings.simplefilter("ignore")
logging.disable(logging.CRITICAL)
import can  # noqa: E402
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

GROUP, PORT = "239.74.163.2", 43117
failures = []


def check(condition, message):
    print(("ok   " if condition else "FAIL ") + message)
    if not condition:
        failures.append(message)


def main():
    dbc, cdpr_sim, image, scenario, out = sys.argv[1:6]
    if not os.path.isfile(cdpr_sim):
        print(f"SKIP: the host simulator {cdpr_sim} is not built (build the host preset first)")
        return 77
    db = canmatrix.formats.loadp_flat(dbc)
    bus = can.Bus(interface="udp_multicast", channel=GROUP, port=PORT, receive_own_messages=False)
    messages = []
    done = threading.Event()

    def listen():
        while not done.is_set():
            m = bus.recv(timeout=0.1)
            if m is not None:
                messages.append(m)

    listener = threading.Thread(target=listen)
    listener.start()
    p = subprocess.run([cdpr_sim, "--quiet", "--json", "--scenario", scenario, "--bus", f"udp:{GROUP}:{PORT}", "--winch-image", image,
                        "--out", out], capture_output=True, text=True, timeout=600)
    done.set()
    listener.join()
    bus.shutdown()
    check(p.returncode == 0, f"cdpr_sim with images on udp: exit {p.returncode} {p.stderr.strip()[-300:]}")
    summary = json.loads(p.stdout) if p.returncode == 0 else {}
    check(summary.get("winches") == "images", "the run used the images")
    winches = len(summary.get("tensions", []))
    dbc_nodes = sorted(int(f.name.rsplit("_", 1)[1]) for f in db.frames if f.name.startswith("WinchHeartbeat_"))
    check(1 <= winches <= len(dbc_nodes) and dbc_nodes == list(range(1, len(dbc_nodes) + 1)),
          f"{winches} winches in the run, the DBC's winch nodes 1..{len(dbc_nodes)}")

    for node in dbc_nodes[winches:]:
        hb = db.frame_by_name(f"WinchHeartbeat_{node}")
        silent = not any(m.arbitration_id == hb.arbitration_id.id for m in messages)
        check(silent, f"node {node}: no heartbeat (not a winch of this robot)")
    for node in range(1, winches + 1):
        hb = db.frame_by_name(f"WinchHeartbeat_{node}")
        fb = db.frame_by_name(f"WinchFeedback_{node}")
        beats = [hb.decode(bytes(m.data)) for m in messages if m.arbitration_id == hb.arbitration_id.id]
        feedback = [fb.decode(bytes(m.data)) for m in messages if m.arbitration_id == fb.arbitration_id.id]
        seq = [int(b["sequence"].raw_value) for b in beats]
        gaps = sum(1 for a, b in zip(seq, seq[1:]) if (a + 1) % 16 != b)
        states = [int(b["state"].raw_value) for b in beats]
        order = [s for i, s in enumerate(states) if i == 0 or states[i - 1] != s]
        check(len(beats) >= 35, f"node {node}: {len(beats)} heartbeats (>= 35 in 4.2 s at 100 ms)")
        check(gaps == 0, f"node {node}: heartbeat sequence without gaps ({gaps} gaps)")
        check(order == [1, 2, 3], f"node {node}: states in order {order}: pre-operational, operational, hold")
        in_range = all(s.signal.min <= float(s.phys_value) <= s.signal.max for f in feedback for s in f.values())
        check(len(feedback) > 100 and in_range, f"node {node}: {len(feedback)} feedback frames, every signal in its DBC range")
    print(f"{len(failures)} failure(s)" if failures else "all passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""cdpr_sim --can-log, read back by an unmodified python-can (can.LogReader) and decoded with canmatrix and
the DBC: every frame of the run is there (as many as the summary's bus_frames), in time order, the Sync
frames at the DBC's cycle time with a counter that steps by one, each winch's feedback length agrees with the
plant's drum length in the CSV log, and each winch's last reported state is the summary's final state.
scripts/decode_can_log.py turns the same log into a CSV of signals.

  can_log_test.py CDPR_SIM SCENARIO OUT_DIR DBC DECODER
"""
import csv
import json
import os
import subprocess
import sys

import can
import canmatrix
import canmatrix.formats


def fail(message):
    print(f"FAIL: {message}")
    sys.exit(1)


def main():
    sim, scenario, out, dbc, decoder = sys.argv[1:6]
    os.makedirs(out, exist_ok=True)
    log_path = os.path.join(out, "bus.log")
    run = subprocess.run([sim, "--json", "--quiet", "--scenario", scenario, "--out", out, "--can-log", log_path],
                         capture_output=True, text=True)
    if run.returncode != 0:
        fail(f"cdpr_sim exit {run.returncode}: {run.stderr}")
    summary = json.loads(run.stdout)

    messages = list(can.LogReader(log_path))
    if len(messages) != summary["bus_frames"] or summary["can_log_frames"] != summary["bus_frames"]:
        fail(f"{len(messages)} frames in the log, summary: bus_frames {summary['bus_frames']}, "
             f"can_log_frames {summary['can_log_frames']}")
    times = [m.timestamp for m in messages]
    if times != sorted(times) or times[-1] > summary["simulated_s"] + 1e-9:
        fail("timestamps are not in order or go beyond the simulated time")

    db = canmatrix.formats.loadp_flat(dbc)
    by_id = {f.arbitration_id.id: f for f in db.frames}
    unknown = [hex(m.arbitration_id) for m in messages if m.arbitration_id not in by_id or m.is_extended_id]
    if unknown:
        fail(f"{len(unknown)} frames with ids the DBC does not have, e.g. {unknown[:3]}")

    # Sync: one every GenMsgCycleTime of the DBC, counter + 1 mod 256.
    sync_frame = db.frame_by_name("Sync")
    cycle_s = int(sync_frame.attributes["GenMsgCycleTime"]) / 1000.0
    syncs = [(m.timestamp, sync_frame.decode(bytearray(m.data))["counter"].raw_value)
             for m in messages if m.arbitration_id == sync_frame.arbitration_id.id]
    if len(syncs) < 100:
        fail(f"only {len(syncs)} Sync frames")
    for (t0, c0), (t1, c1) in zip(syncs, syncs[1:]):
        if abs((t1 - t0) - cycle_s) > 1e-6 or int(c1) != (int(c0) + 1) % 256:
            fail(f"Sync at {t0:.6f} (counter {c0}) then {t1:.6f} (counter {c1}): expected +{cycle_s} s, +1")

    # Feedback against the plant: the newest feedback of winch i at a CSV row's time t is at most one exchange
    # period (plus the tick it waits on the bus) old, so it may lag by |dL/dt| * that, plus the 10 um step.
    rows = list(csv.DictReader(open(os.path.join(out, "log.csv"))))
    feedback = {}
    last_state = {}
    for m in messages:
        frame = by_id[m.arbitration_id]
        if frame.name.startswith("WinchFeedback_"):
            node = int(frame.name.rsplit("_", 1)[1])
            decoded = frame.decode(bytearray(m.data))
            feedback.setdefault(node, []).append((m.timestamp, float(decoded["unstrained_length"].phys_value)))
            last_state[node] = frame.signal_by_name("state").values[int(decoded["state"].raw_value)]
    if sorted(feedback) != list(range(1, summary_count(summary) + 1)):
        fail(f"feedback from nodes {sorted(feedback)}")
    checked = 0
    worst = 0.0  # largest |feedback - drum| / tolerance
    for node, samples in feedback.items():
        col = f"drum_length_{node}_m"
        lengths = [(float(r["time_s"]), float(r[col])) for r in rows]
        speed = max(abs(b - a) / (tb - ta) for (ta, a), (tb, b) in zip(lengths, lengths[1:]))
        tolerance = speed * (cycle_s + 0.002) + 2e-5
        j = 0
        for t, drum in lengths:
            while j + 1 < len(samples) and samples[j + 1][0] <= t + 1e-9:
                j += 1
            if samples[j][0] > t + 1e-9:
                continue  # no feedback yet
            if abs(samples[j][1] - drum) > tolerance:
                fail(f"winch {node} at {t:.3f} s: feedback L0 {samples[j][1]:.5f} m, drum {drum:.5f} m "
                     f"(tolerance {tolerance * 1e3:.3f} mm)")
            checked += 1
            worst = max(worst, abs(samples[j][1] - drum) / tolerance)
    final = {w["node"]: w["state"] for w in summary["final_winch_states"]}
    if last_state != final:
        fail(f"last reported states {last_state}, summary {final}")

    decoded = subprocess.run([decoder, log_path, dbc], capture_output=True, text=True)
    if decoded.returncode != 0:
        fail(f"decode_can_log.py: {decoded.stderr}")
    signal_rows = list(csv.DictReader(decoded.stdout.splitlines()))
    # One row per signal: a frame's first signal starts its rows.
    decoded_frames = sum(r["signal"] == by_id[int(r["can_id"], 16)].signals[0].name for r in signal_rows)
    if decoded_frames != len(messages) or f"{len(messages)} frames, 0 with an id" not in decoded.stderr:
        fail(f"decode_can_log.py: {decoded_frames} frames decoded of {len(messages)}; {decoded.stderr.strip()}")
    print(f"PASS: {len(messages)} frames read by python-can, {len(syncs)} Sync at {cycle_s * 1e3:.0f} ms, "
          f"{checked} feedback lengths within the lag tolerance of the plant (worst {worst:.2f} of it), "
          "final states match")


def summary_count(summary):
    return len(summary["final_winch_states"])


if __name__ == "__main__":
    main()

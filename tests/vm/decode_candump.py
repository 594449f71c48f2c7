#!/usr/bin/python3
"""Decodes a candump -l log of a simulation run with docs/cdpr.dbc (Debian's python3-canmatrix, a DBC reader
independent of the project's codec) and checks it against the run.

Usage: decode_candump.py <cdpr.dbc> <candump.log> <frames the run's summary counted>

Passes when: the log holds exactly that many frames; every frame's id is a message of the DBC, with the
DBC's length, and decodes to values inside each signal's DBC range; every node's WinchSetpoint and
WinchFeedback frames are there; and the Sync counters run 0, 1, 2, ... (mod 256) without a gap, so the
decoded values mean what the DBC says, frame after frame. (log.csv holds no bus value verbatim to compare:
its commanded length is the winch's, after its tension correction.)
"""
import logging
import sys
import warnings

warnings.simplefilter("ignore")
logging.disable(logging.CRITICAL)
import canmatrix.formats  # noqa: E402

def read_candump(path):
    frames = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            parts = line.split()
            if len(parts) != 3 or "#" not in parts[2]:
                sys.exit(f"FAIL: {path}:{n}: not a candump -l line: {line!r}")
            ident, data = parts[2].split("#", 1)
            if data.startswith("#") or data.startswith("R"):
                sys.exit(f"FAIL: {path}:{n}: FD or remote frame on the classic bus: {line!r}")
            frames.append((int(ident, 16), len(ident) == 8, bytes.fromhex(data)))
    return frames


def main():
    dbc_path, dump_path, expected_count = sys.argv[1], sys.argv[2], int(sys.argv[3])
    db = canmatrix.formats.loadp_flat(dbc_path)
    by_id = {f.arbitration_id.id: f for f in db.frames}
    frames = read_candump(dump_path)
    if len(frames) != expected_count:
        sys.exit(f"FAIL: candump logged {len(frames)} frames, the run counted {expected_count}")
    counts = {}
    sync_counters = []
    for n, (ident, extended, data) in enumerate(frames, 1):
        message = by_id.get(ident)
        if message is None or extended != message.arbitration_id.extended:
            sys.exit(f"FAIL: frame {n}: id 0x{ident:X} is no message of {dbc_path}")
        if len(data) != message.size:
            sys.exit(f"FAIL: frame {n}: {message.name}: {len(data)} bytes, the DBC says {message.size}")
        for name, value in message.decode(data).items():
            signal = value.signal
            phys = float(value.phys_value)
            if not float(signal.min) <= phys <= float(signal.max):
                sys.exit(f"FAIL: frame {n}: {message.name}.{name} = {phys} outside [{signal.min}, {signal.max}]")
            if message.name == "Sync":
                sync_counters.append(int(value.raw_value))
        counts[message.name] = counts.get(message.name, 0) + 1
    for node in range(1, 9):
        for kind in ("WinchSetpoint", "WinchFeedback"):
            if counts.get(f"{kind}_{node}", 0) == 0:
                sys.exit(f"FAIL: no {kind}_{node} frame in the log")
    if not sync_counters:
        sys.exit("FAIL: no Sync frame in the log")
    for previous, current in zip(sync_counters, sync_counters[1:]):
        if current != (previous + 1) % 256:
            sys.exit(f"FAIL: Sync counter {previous} followed by {current}")
    summary = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()) if not k[-1].isdigit() or k.endswith("_1"))
    print(f"PASS: {len(frames)} frames decode with the DBC, inside its ranges ({summary}, ...); "
          f"{len(sync_counters)} Sync counters without a gap")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Decodes a candump log (cdpr_sim --can-log, or `candump -l` of a real bus) with the protocol's DBC into a
CSV of signals, one row per signal of every frame: time_s, can_id, message, signal, value, unit.

  decode_can_log.py LOG [DBC] [-o OUT.csv]      DBC defaults to docs/cdpr.dbc; OUT defaults to stdout

Reads the log with python-can's own reader (can.LogReader) and decodes with canmatrix, both Debian's, so it is
an independent check of what cdpr_sim wrote. Frames whose id the DBC does not know are counted and reported on
stderr, never silently dropped; a malformed log line stops it with the line's text.
"""
import argparse
import csv
import os
import sys

import can
import canmatrix
import canmatrix.formats

DEFAULT_DBC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "cdpr.dbc")


def decode(log_path, dbc_path):
    """Yields (message, frame, {signal: (value, unit)}) for every frame of the log, in order."""
    db = canmatrix.formats.loadp_flat(dbc_path)
    by_id = {(f.arbitration_id.id, f.arbitration_id.extended): f for f in db.frames}
    for message in can.LogReader(log_path):
        frame = by_id.get((message.arbitration_id, message.is_extended_id))
        if frame is None:
            yield message, None, {}
            continue
        signals = frame.decode(bytearray(message.data))
        yield message, frame, {name: (float(s.phys_value), s.signal.unit or "") for name, s in signals.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log")
    parser.add_argument("dbc", nargs="?", default=DEFAULT_DBC)
    parser.add_argument("-o", "--output", default="-")
    args = parser.parse_args()
    out = sys.stdout if args.output == "-" else open(args.output, "w", newline="")
    writer = csv.writer(out)
    writer.writerow(["time_s", "can_id", "message", "signal", "value", "unit"])
    frames = unknown = 0
    try:
        for message, frame, signals in decode(args.log, args.dbc):
            frames += 1
            if frame is None:
                unknown += 1
                continue
            for name, (value, unit) in signals.items():
                writer.writerow([f"{message.timestamp:.6f}", f"0x{message.arbitration_id:03X}", frame.name, name,
                                 repr(value), unit])
    except ValueError as e:  # python-can's reader on a line that is not candump format
        sys.exit(f"decode_can_log: {args.log}: {e}")
    print(f"decode_can_log: {frames} frames, {unknown} with an id the DBC does not know", file=sys.stderr)


if __name__ == "__main__":
    main()

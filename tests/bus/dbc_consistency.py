#!/usr/bin/python3
"""Checks the C++ codec against the DBC through an independent DBC parser (Debian's python3-canmatrix).

Usage: dbc_consistency.py <cdpr.dbc> <protocol_vectors executable>

The executable prints the codec's catalog (every message and signal as the generated code has them) and
encodings of test vectors for every message and node. For each, canmatrix's reading of the DBC must agree:
ids, sizes, cycle times, every signal's start bit, length, signedness, float type, scale, offset, range and
unit; the bytes must decode (canmatrix) to the values the codec decoded; the raw value must be the input
rounded to the nearest step and clamped to the signal's range (saturation, never wrap-around); and
canmatrix must encode those raw values into exactly the codec's bytes.
"""
import decimal
import json
import logging
import math
import struct
import subprocess
import sys
import warnings

warnings.simplefilter("ignore")
logging.disable(logging.CRITICAL)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

failures = []


def fail(msg):
    failures.append(msg)
    if len(failures) <= 30:
        print("FAIL:", msg)


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def main():
    dbc_path, vectors_exe = sys.argv[1], sys.argv[2]
    db = canmatrix.formats.loadp_flat(dbc_path)
    by_id = {f.arbitration_id.id: f for f in db.frames}
    lines = subprocess.run([vectors_exe], check=True, capture_output=True, text=True).stdout.splitlines()
    records = [json.loads(line) for line in lines]
    catalog = {r["name"]: r for r in records if r["type"] == "message"}
    vectors = [r for r in records if r["type"] == "vector"]

    # 1. Every DBC frame is in the catalog with the same layout, and nothing else is.
    covered = set()
    for name, m in catalog.items():
        nodes = [None] if m["first_node"] == 0 else range(m["first_node"], m["last_node"] + 1)
        for node in nodes:
            mid = m["base_id"] + (node or 0)
            frame = by_id.get(mid)
            expected_name = name if node is None else f"{name}_{node}"
            if frame is None or frame.name != expected_name:
                fail(f"catalog {expected_name} id {mid:#x}: DBC has {frame.name if frame else 'nothing'}")
                continue
            covered.add(mid)
            if frame.size != m["size"] or frame.arbitration_id.extended:
                fail(f"{frame.name}: size {frame.size} extended {frame.arbitration_id.extended}, codec {m['size']}")
            cycle = int(frame.attributes.get("GenMsgCycleTime", 0))
            if cycle != m["cycle_time_ms"]:
                fail(f"{frame.name}: cycle time {cycle} ms, codec {m['cycle_time_ms']}")
            dbc_signals = {s.name: s for s in frame.signals}
            if sorted(dbc_signals) != sorted(s["name"] for s in m["signals"]):
                fail(f"{frame.name}: signals {sorted(dbc_signals)} vs codec {[s['name'] for s in m['signals']]}")
                continue
            for cs in m["signals"]:
                s = dbc_signals[cs["name"]]
                checks = [("start_bit", s.start_bit, cs["start_bit"]), ("length", s.size, cs["length"]),
                          ("little-endian", s.is_little_endian, True),
                          ("is_float", bool(s.is_float), cs["is_float"]),
                          ("scale", float(s.factor), cs["scale"]), ("offset", float(s.offset), cs["offset"]),
                          ("unit", s.unit, cs["unit"])]
                if not s.is_float:
                    checks += [("is_signed", bool(s.is_signed), cs["is_signed"]),
                               ("minimum", float(s.min), cs["minimum"]), ("maximum", float(s.max), cs["maximum"])]
                for what, dbc_value, codec_value in checks:
                    if dbc_value != codec_value:
                        fail(f"{frame.name}.{s.name} {what}: DBC {dbc_value!r}, codec {codec_value!r}")
    missing = set(by_id) - covered
    for mid in sorted(missing):
        fail(f"DBC frame {by_id[mid].name} ({mid:#x}) has no codec")

    # 2. Every vector: canmatrix decodes the codec's bytes to the codec's values, the raw values are the
    #    inputs rounded and saturated, and canmatrix packs them into the same bytes.
    checked_signals = saturated = 0
    for v in vectors:
        m = catalog[v["message"]]
        frame = by_id.get(v["id"])
        if frame is None:
            fail(f"vector id {v['id']:#x} not in the DBC")
            continue
        data = bytes.fromhex(v["data"])
        if len(data) != frame.size:
            fail(f"{frame.name}: {len(data)} bytes, DBC {frame.size}")
            continue
        if v["decode_status"] != "ok":
            fail(f"{frame.name}: codec could not decode its own frame: {v['decode_status']}")
        decoded = frame.decode(data)
        raw_values = {}
        any_outside = False
        for i, cs in enumerate(m["signals"]):
            s = next(x for x in frame.signals if x.name == cs["name"])
            cm = decoded[s.name]
            raw_values[s.name] = cm.raw_value
            checked_signals += 1
            given = v["input"][i]
            codec_decoded = v["decoded"][i]
            where = f"{frame.name}.{s.name} input {given!r}"
            if s.is_float:
                if f32(float(cm.raw_value)) != f32(given) or f32(codec_decoded) != f32(given):
                    fail(f"{where}: canmatrix {cm.raw_value}, codec {codec_decoded}")
                continue
            phys = float(cm.phys_value)
            if abs(phys - codec_decoded) > 1.2e-7 * abs(phys) + 1e-12:
                fail(f"{where}: canmatrix decodes {phys!r}, the codec {codec_decoded!r}")
            # The raw value must be the nearest step to the input, clamped to the DBC range.
            factor, offset = float(s.factor), float(s.offset)
            raw_min = round((float(s.min) - offset) / factor)
            raw_max = round((float(s.max) - offset) / factor)
            exact = (decimal.Decimal(given) - decimal.Decimal(offset)) / decimal.Decimal(s.factor)
            if exact > raw_max + decimal.Decimal("0.5") or exact < raw_min - decimal.Decimal("0.5"):
                any_outside = True
                saturated += 1
                expected = raw_max if exact > 0 else raw_min
                if cm.raw_value != expected:
                    fail(f"{where}: raw {cm.raw_value}, expected saturation at {expected} (no wrap-around)")
                continue
            # The codec works in float: the product carries up to half a float ulp of error.
            magnitude = abs(float(exact))
            float_ulp = 2.0 ** (math.floor(math.log2(magnitude)) - 23) if magnitude >= 1 else 2.0 ** -24
            slack = 0.5 + float_ulp
            if abs(decimal.Decimal(cm.raw_value) - exact) > decimal.Decimal(slack):
                fail(f"{where}: raw {cm.raw_value} is not the nearest step to {exact}")
        if any_outside and v["encode_status"] != "out_of_range":
            fail(f"{frame.name}: a value beyond its range was encoded with status {v['encode_status']}")
        if not any_outside and v["encode_status"] not in ("ok", "out_of_range"):
            fail(f"{frame.name}: encode status {v['encode_status']}")
        repacked = frame.encode(raw_values)
        if bytes(repacked) != data:
            fail(f"{frame.name}: canmatrix packs {bytes(repacked).hex()}, the codec {data.hex()}")

    print(f"{len(catalog)} messages ({len(covered)} ids), {len(vectors)} vectors, {checked_signals} signal values "
          f"({saturated} saturated) checked against canmatrix's reading of {dbc_path}")
    if not vectors or not covered:
        fail("nothing was checked")
    if failures:
        print(f"{len(failures)} failures")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz targets (tests/fuzz/corpus/<target>/seed_*): valid cases of each input
kind, so that the fuzzers start from inputs that reach the solvers' and parsers' deep paths. The byte layouts
match the LLVMFuzzerTestOneInput of each target. Re-run after changing a layout:
    python3 tests/fuzz/make_seeds.py"""
import json
import math
import os
import shutil
import struct

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))


def write(target, name, data):
    d = os.path.join(here, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "seed_" + name), "wb") as f:
        f.write(data)


def frame(can_id, data, size=None, flags=0):
    size = len(data) if size is None else size
    return struct.pack("<IBB", can_id, size, flags) + bytes(data)


# protocol_decoder: one frame of every message of docs/cdpr.dbc (ids and sizes from docs/protocol.md), a few
# with bad headers.
messages = {
    "state_command": (0x000, 3), "sync": (0x080, 1), "fault_report_3": (0x083, 6), "feedback_1": (0x181, 8),
    "setpoint_3": (0x203, 7), "parameter_response_8": (0x588, 8), "parameter_request_3": (0x603, 7),
    "coordinator_heartbeat": (0x700, 3), "winch_heartbeat_5": (0x705, 3),
}
for name, (can_id, size) in messages.items():
    write("protocol_decoder", name, frame(can_id, [(17 * i + 5) & 0xFF for i in range(size)]))
    write("protocol_decoder", name + "_ones", frame(can_id, [0xFF] * size))
write("protocol_decoder", "setpoint_extended", frame(0x203, [1] * 7, flags=1))
write("protocol_decoder", "setpoint_short", frame(0x203, [1] * 6))
write("protocol_decoder", "fd_64", frame(0x181, [0xA5] * 64, flags=2))
write("protocol_decoder", "unknown_id", frame(0x7FF, [0] * 8))

# catenary_solvers: mode (bits 0-1 forward/inverse/from tension, 0x10 EA = inf, 0x20 warm start, 0x40 end A),
# X, Z, L0 | H | T, w, EA, warm H, FBz, L0.
w, ea = 0.62784, 35e9 * 8.2051e-6  # CoGiRo's cable (host_sim/data/cogiro.json)
for name, (mode, x, z, v) in {
    "forward_down": (0, 10.0, -4.0, 10.8), "forward_up": (0, 12.0, 5.0, 13.5), "forward_taut": (0, 10.0, 0.0, 10.0),
    "inverse": (1, 10.0, -4.0, 1000.0), "inverse_slack": (1, 30.0, 2.0, 5.0),
    "tension_b": (2, 10.0, -4.0, 1000.0), "tension_a": (2 | 0x40, 10.0, 4.0, 500.0),
    "inextensible": (0x10, 100.0, -18.0, 110.0), "warm": (0x20, 10.0, -4.0, 10.8),
}.items():
    write("catenary_solvers", name, struct.pack("<B8d", mode, x, z, v, w, ea, 900.0, -300.0, 10.5))

# forward_statics: mode (bit 0 camera robot; bits 1-2 rotation: identity, Euler, raw 3x3), L0 per cable, mass,
# centre of mass (rigid only), start position, rotation values. L0 just below the chord: the cables stretch.
for robot_file, mode, mass, pose in [("cogiro.json", 0, 500.0, (0.0, 0.0, 1.0)), ("cogiro.json", 0, 210.0, (2.0, 1.0, 2.0)),
                                     ("camera_robot.json", 1, 50.0, (25.0, 25.0, 5.0))]:
    r = json.load(open(os.path.join(root, "host_sim", "data", robot_file)))
    a = r["exit_points_A"]
    b = r.get("platform_attachment_points_B", [[0, 0, 0]] * len(a))
    lengths = [math.dist(ai, [pose[k] + bi[k] for k in range(3)]) * (0.9999 if mode == 0 else 1.002)
               for ai, bi in zip(a, b)]
    data = struct.pack("<B", mode) + struct.pack("<%dd" % len(lengths), *lengths) + struct.pack("<d", mass)
    if mode == 0:
        data += struct.pack("<3d", 0.0, 0.0, 0.3)
    data += struct.pack("<3d", *pose)
    write("forward_statics", "%s_%g" % (robot_file.split(".")[0], mass), data)

# The loaders: the real files.
for target, files in {"robot_model_loader": ["host_sim/data/cogiro.json", "host_sim/data/camera_robot.json"],
                      "scenario_loader": ["host_sim/sim/scenarios/cogiro-trajectory.json",
                                          "host_sim/sim/scenarios/cogiro-table1.json",
                                          "host_sim/sim/scenarios/cogiro-payload-sweep.json",
                                          "host_sim/sim/scenarios/feedback-ea0-minus-10.json",
                                          "host_sim/sim/scenarios/camera-robot-dynamic.json",
                                          "host_sim/sim/scenarios/cogiro-self-calibration.json",
                                          "tests/sim/scenarios/short-move.json"]}.items():
    for f in files:
        os.makedirs(os.path.join(here, "corpus", target), exist_ok=True)
        shutil.copyfile(os.path.join(root, f), os.path.join(here, "corpus", target, "seed_" + os.path.basename(f)))

# pil_link_parser: a chunk-size byte, then a link byte stream (hal/backends/pil_link/link_frame.h: 'PL', type,
# version 1, u32 sequence, u16 length, payload, CRC-32 = zlib.crc32) of a start message and ticks, good and bad.
import zlib


def link_frame(msg_type, sequence, payload):
    head = b"PL" + struct.pack("<BBIH", msg_type, 1, sequence, len(payload))
    return head + payload + struct.pack("<I", zlib.crc32(head + payload))


def link_tick(time_ns, frames):
    p = struct.pack("<qB", time_ns, 0) + struct.pack("<qq", 1000 + time_ns // 1000, time_ns)
    p += struct.pack("<Bfq", 0, 1500.0, time_ns) + struct.pack("<Bfq", 0, -0.45, time_ns)
    p += struct.pack("<BffB", 0, 80.0, 30.0, 0) + struct.pack("<B", len(frames))
    for can_id, data in frames:
        p += struct.pack("<IBBq", can_id, 0, len(data), time_ns) + bytes(data)
    return p


start = link_frame(0x01, 0, struct.pack("<H", 2) + struct.pack("<Hf", 0, 3.0) + struct.pack("<Hf", 1, 1000.0))
ticks = [link_frame(0x02, k + 1, link_tick(k * 1_000_000, [(0x080, [k & 0xFF]), (0x201, [1, 2, 3, 4, 5, 6, 7, 8])]))
         for k in range(4)]
good = start + b"".join(ticks)
write("pil_link_parser", "start_4_ticks", b"\x00" + good)
write("pil_link_parser", "start_4_ticks_bytewise", b"\x40" + good)  # 1-byte reads ((0x40 % 64) * 37 + 1)
bad_crc = bytearray(good)
bad_crc[len(start) + 20] ^= 0x01
write("pil_link_parser", "bad_checksum", b"\x00" + bytes(bad_crc))
write("pil_link_parser", "out_of_sequence", b"\x00" + start + ticks[1] + ticks[0])
write("pil_link_parser", "time_gap", b"\x00" + start + ticks[0] + ticks[2])
write("pil_link_parser", "stop", b"\x00" + start + ticks[0] + link_frame(0x03, 2, b""))

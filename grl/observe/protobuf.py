"""foxglove.PoseInFrame and foxglove.LaserScan encoded by hand, for the channels written
every cycle (/grl/pose, /grl/sonar): building them through foxglove.messages costs
more than all of a cycle's other messages together (bench/observe.py).

Every field is written, zeros too (which a proto3 reader takes as it takes a field left
out), so that a message is a few fixed-layout packs; tests/observe decodes each and
compares it with foxglove-sdk's own `encode()` of the same message. Field numbers are
those of Foxglove's schemas:
  PoseInFrame  timestamp 1, frame_id 2, pose 3
  LaserScan    timestamp 1, frame_id 2, pose 3, start_angle 4, end_angle 5, ranges 6
  Pose         position 1 (Vector3 x 1, y 2, z 3), orientation 2 (Quaternion x 1 .. w 4)
  Timestamp    seconds 1, nanos 2
"""

from __future__ import annotations

import math
import struct

_DOUBLE = struct.Struct("<d")


# Pose {position {x y}, orientation {z w}}: the robot is on the floor, turned about z
_POSE = struct.Struct("<BB BdBd BB BdBd")
_ANGLES = struct.Struct("<BdBd")  # LaserScan's start_angle (4) and end_angle (5)


def pose_in_frame(frame: bytes, t: float, x: float, y: float, heading: float) -> bytes:
    """A PoseInFrame at (x, y) metres, turned `heading` radians about z."""
    return _head(frame, t, x, y, heading)


def laser_scan(
    frame: bytes,
    t: float,
    x: float,
    y: float,
    heading: float,
    end_angle: float,
    ranges: bytes,
) -> bytes:
    """A LaserScan from (x, y, heading), from angle 0 to `end_angle`; `ranges`: float64
    bytes in metres, little-endian (numpy's on every machine grl runs on)."""
    return b"".join(
        (
            _head(frame, t, x, y, heading),
            _ANGLES.pack(0x21, 0.0, 0x29, end_angle),
            b"\x32",
            _varint(len(ranges)),
            ranges,
        )
    )


_stamped: tuple[float, bytes] = (math.nan, b"")  # the last time stamped, its fields (one
# tuple, read and replaced whole: the live server's latch thread encodes too)


def _stamp(t: float) -> bytes:
    """A Timestamp's fields (a cycle's pose and scan share one: made once)."""
    global _stamped
    last, stamp = _stamped
    if t == last:
        return stamp
    sec = math.floor(t)
    nsec = min(round((t - sec) * 1e9), 999_999_999)
    stamp = b"\x08" + _varint(sec) + b"\x10" + _varint(nsec)
    _stamped = (t, stamp)
    return stamp


def _head(frame: bytes, t: float, x: float, y: float, heading: float) -> bytes:
    """timestamp, frame_id and pose: the first three fields of both messages."""
    stamp = _stamp(t)
    h = heading / 2
    pose = _POSE.pack(0x0A, 18, 0x09, x, 0x11, y, 0x12, 18, 0x19, math.sin(h), 0x21, math.cos(h))
    return b"".join(
        (
            b"\x0a",
            bytes((len(stamp),)),  # at most 17 bytes
            stamp,
            b"\x12",
            _varint(len(frame)),
            frame,
            b"\x1a\x28",  # the pose: 40 bytes
            pose,
        )
    )


def _varint(n: int) -> bytes:
    if 0 <= n < 0x80:
        return bytes((n,))
    if 0 < n < 0x4000:
        return bytes((n & 0x7F | 0x80, n >> 7))
    if n < 0:  # an int64 below zero: ten bytes of two's complement
        n += 1 << 64
    out = bytearray()
    while n >= 0x80:
        out.append(n & 0x7F | 0x80)
        n >>= 7
    out.append(n)
    return bytes(out)

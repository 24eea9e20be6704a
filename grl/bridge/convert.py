"""From a message to an input's value, and from an output's value to a message.

`InputReader` and `OutputWriter` are a profile's mappings bound to one program:
binding checks that the field can carry the signal's value (a LaserScan's sectors
into a vector of numbers, a Bool into a boolean), so a mismatch is refused before
anything runs, at the profile's file:line. A message that cannot become a value (the
wrong length) raises GrlError; the bridge counts it and keeps the input's previous
value. A message that holds no valid reading (a NaN range, a scan with every range
NaN or out of range, or no ranges at all) raises NoReading: a failed sensor, which
the bridge does not let refresh the input, so it goes stale (SPEC §10.1).

Readings follow REP 117: in a range, +inf means nothing in range (the cap, `max`),
-inf means too close (0), NaN is an invalid reading.
"""

from __future__ import annotations

import math

import numpy as np

from grl.errors import GrlError
from grl.reader import Symbol, display_string

from . import messages
from .messages import DTYPES, Leaf
from .profile import InputMap, OutputMap

TAU = 2 * math.pi


class NoReading(GrlError):
    """A message with no valid reading in it: a failed sensor, not a value."""


def _kind(value: object) -> tuple[str, tuple]:
    """A signal's value type, as the runtime's defaults and zero commands have them."""
    if isinstance(value, np.ndarray):
        return ("bool" if value.dtype == bool else "number"), tuple(value.shape)
    if type(value) is bool or isinstance(value, np.bool_):
        return "bool", ()
    if isinstance(value, (int, float, np.integer, np.floating)):
        return "number", ()
    return ("symbol" if isinstance(value, Symbol) else "any"), ()


def _say(kind: tuple[str, tuple]) -> str:
    what, shape = kind
    if shape:
        return f"a vector of {shape[0]} {'booleans' if what == 'bool' else 'numbers'}"
    return {"number": "a number", "bool": "a boolean", "symbol": "a symbol"}.get(what, "a value")


class InputReader:
    """Turns each message of an input's topic into the input's value."""

    def __init__(self, m: InputMap, default: object) -> None:
        self.map = m
        self.default = default
        self.kind = _kind(default)
        self.integer = self.kind == ("number", ()) and type(default) is int
        self._check()
        self._sectors: tuple | None = None  # (angle_min, increment, beams) -> sector of each
        self._last: tuple[float, float] | None = None  # the distance conversion's last point
        self.total = 0.0

    def _check(self) -> None:
        m, (what, shape) = self.map, self.kind
        leaf = m.leaf
        if m.convert == "sectors":
            ok = what == "number" and len(shape) == 1 and shape[0] > 0
            carries = "a vector of numbers (one per sector)"
        elif m.convert in ("yaw", "distance"):
            ok, carries = (what, shape) == ("number", ()), "a number"
        elif leaf.kind == "numbers":
            ok = what == "number" and len(shape) == 1 and leaf.length in (None, shape[0])
            carries = f"a vector of {leaf.length or 'any number of'} numbers"
        else:
            want = {"number": "number", "bool": "bool", "string": "symbol"}[leaf.kind]
            ok, carries = (what, shape) == (want, ()), _say((want, ()))
        if not ok:
            where = m.at.get("convert") if m.convert != "field" else m.at.get("field")
            source = (
                f"convert = {m.convert!r}"
                if m.convert != "field"
                else f"{m.msgtype} field {'.'.join(m.path)}"
            )
            raise GrlError(
                f"the input {m.name} holds {_say(self.kind)}, but {source} gives {carries}",
                where or m.where,
            )

    def value(self, message: object) -> object:
        """The input's value from one message; a GrlError if the message has none."""
        m = self.map
        if m.convert == "sectors":
            return self._sector_ranges(message)
        raw = messages.get(message, m.path)
        if m.convert == "yaw":
            return _yaw(raw)
        if m.convert == "distance":
            return self._distance(raw)
        kind = m.leaf.kind
        if kind == "bool":
            return bool(raw)
        if kind == "string":
            return str(raw)
        if kind == "numbers":
            v = np.asarray(raw, dtype=float)
            if v.shape != self.kind[1]:
                raise GrlError(
                    f"{'.'.join(m.path)} has {v.size} values, {m.name} holds {self.kind[1][0]}"
                )
            return self._bounded(v * m.scale + m.offset)
        if self.integer and m.leaf.integer and m.scale == 1.0 and m.offset == 0.0:
            return int(raw)
        return float(self._bounded(np.float64(raw) * m.scale + m.offset))

    def _bounded(self, v):
        if np.any(np.isnan(v)):
            raise NoReading(f"{'.'.join(self.map.path)} is not a number (NaN)")
        if self.map.low is not None or self.map.high is not None:
            v = np.clip(v, self.map.low, self.map.high)
        return v

    def _sector_ranges(self, scan: object) -> np.ndarray:
        m, n = self.map, self.kind[1][0]
        ranges = np.asarray(scan.ranges, dtype=float)
        key = (float(scan.angle_min), float(scan.angle_increment), ranges.size)
        if self._sectors is None or self._sectors[0] != key:
            if not (math.isfinite(key[0]) and math.isfinite(key[1])):
                raise GrlError("the scan's angle_min or angle_increment is not finite")
            angles = key[0] + key[1] * np.arange(ranges.size)
            # each beam in the sector whose axis (k * 2pi/n, counter-clockwise) is nearest
            self._sectors = (key, np.floor(np.mod(angles, TAU) / (TAU / n) + 0.5).astype(int) % n)
        sector = self._sectors[1]
        low = float(scan.range_min) if math.isfinite(scan.range_min) else 0.0
        high = float(scan.range_max) if math.isfinite(scan.range_max) else math.inf
        valid = ~np.isnan(ranges) & (np.isinf(ranges) | ((ranges >= low) & (ranges <= high)))
        if not valid.any():  # nothing seen at all is a failed sensor, not a wall at the rim
            raise NoReading(
                "the scan has no ranges"
                if ranges.size == 0
                else f"none of the scan's {ranges.size} ranges is valid"
            )
        top = m.high if m.high is not None else math.inf
        with np.errstate(invalid="ignore"):
            v = ranges * m.scale + m.offset
        v = np.where(ranges == math.inf, top, np.where(ranges == -math.inf, 0.0, v))
        if m.low is not None or m.high is not None:
            v = np.where(np.isinf(ranges), v, np.clip(v, m.low, m.high))
        out = np.full(n, math.inf)
        np.minimum.at(out, sector[valid], v[valid])
        # a sector with no valid reading in a scan that has some: an obstacle at the rim
        out[np.bincount(sector[valid], minlength=n) == 0] = 0.0
        return out

    def _distance(self, point: object) -> float:
        x, y = float(point.x), float(point.y)
        if not (math.isfinite(x) and math.isfinite(y)):
            raise NoReading("the position is not finite")
        if self._last is not None:
            self.total += math.hypot(x - self._last[0], y - self._last[1]) * self.map.scale
        self._last = (x, y)
        return self.total + self.map.offset


def _yaw(q: object) -> float:
    x, y, z, w = (float(q.x), float(q.y), float(q.z), float(q.w))
    if not all(map(math.isfinite, (x, y, z, w))) or x == y == z == w == 0.0:
        raise NoReading("the orientation is not a rotation (a NaN, inf or zero quaternion)")
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)) % TAU
    return 0.0 if yaw >= TAU else yaw  # -1e-17 % 2pi rounds to 2pi


class OutputWriter:
    """Turns an output's value into the message published on its topic."""

    def __init__(self, m: OutputMap, zero: object) -> None:
        self.map = m
        self.zero = zero
        self._check(zero)

    def _check(self, zero: object) -> None:
        m = self.map
        fields = getattr(zero, "fields", None)
        if fields is None and None not in m.parts:
            raise GrlError(
                f"the output {m.name} is {_say(_kind(zero))}, not a group: map it "
                'with field = "...", not fields',
                m.at.get("fields") or m.where,
            )
        if fields is not None:
            if None in m.parts:
                raise GrlError(
                    f"the output {m.name} is a group of {', '.join(fields)}: map "
                    'each with fields = { FIELD = "message.field" }',
                    m.at.get("field") or m.where,
                )
            for part in m.parts:
                if part not in fields:
                    raise GrlError(
                        f"the output {m.name} has no field {part} (its fields: "
                        f"{', '.join(fields)})",
                        m.at.get(f"fields.{part}") or m.where,
                    )
            for part in fields:
                if part not in m.parts:
                    raise GrlError(
                        f"fields does not map {m.name}'s field {part}: every part "
                        "of a command must reach the robot",
                        m.at.get("fields") or m.where,
                    )
        for part, (path, leaf, _) in m.parts.items():
            kind = _kind(zero[part] if part is not None else zero)
            if not _carries(leaf, kind):
                name = f"{m.name}.{part}" if part else m.name
                raise GrlError(
                    f"{m.msgtype} field {'.'.join(path)} is "
                    f"{messages.describe(leaf)}: it cannot carry {name}, "
                    f"{_say(kind)}",
                    m.at.get(f"fields.{part}" if part else "field") or m.where,
                )

    def message(self, value: object) -> object:
        """The message for one value of the output (a GrlError if it cannot be one)."""
        m = self.map
        msg = messages.new_message(m.msgtype)
        for part, (path, leaf, scale) in m.parts.items():
            v = value[part] if part is not None else value
            messages.put(
                msg, path, _field_value(v, leaf, scale, f"{m.name}" + (f".{part}" if part else ""))
            )
        messages.stamp(msg)
        return msg

    def zero_message(self) -> object | None:
        """The zero command's message (strings left empty), or None if the output
        has nothing but strings, which no robot moves by."""
        m = self.map
        if all(leaf.kind == "string" for _, leaf, _ in m.parts.values()):
            return None
        msg = messages.new_message(m.msgtype)
        for part, (path, leaf, scale) in m.parts.items():
            if leaf.kind != "string":
                v = self.zero[part] if part is not None else self.zero
                messages.put(msg, path, _field_value(v, leaf, scale, m.name))
        messages.stamp(msg)
        return msg


def _carries(leaf: Leaf, kind: tuple[str, tuple]) -> bool:
    what, shape = kind
    if leaf.kind == "string":
        return not shape
    if leaf.kind == "numbers":
        return what == "number" and len(shape) == 1 and leaf.length in (None, shape[0])
    if leaf.kind == "bool":
        return (what, shape) == ("bool", ())
    return (what, shape) == ("number", ())


def _field_value(v: object, leaf: Leaf, scale: float, name: str) -> object:
    if leaf.kind == "string":
        return display_string(v)
    if leaf.kind == "bool":
        return bool(v)
    if leaf.kind == "numbers":
        arr = np.asarray(v, dtype=float) * scale
        if leaf.base.startswith("float"):
            return arr.astype(DTYPES[leaf.base])
        return np.array([_integer(x, leaf, name) for x in arr], dtype=DTYPES[leaf.base])
    if type(v) is bool or not isinstance(v, (int, float, np.integer, np.floating)):
        raise GrlError(f"{name} is {display_string(v)}, not a number for a {leaf.base} field")
    if leaf.base.startswith("float"):
        return float(v) * scale
    return _integer(float(v) * scale, leaf, name)


def _integer(x: float, leaf: Leaf, name: str) -> int:
    info = np.iinfo(DTYPES[leaf.base])
    if not math.isfinite(x) or not info.min <= round(x) <= info.max:
        raise GrlError(f"{name} is {x:g}, which a {leaf.base} field cannot hold")
    return int(round(x))

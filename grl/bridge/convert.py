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

import numpy as np

from grl import GroupValue
from grl.errors import GrlError
from grl.reader import Symbol, display_string

from . import messages
from .conversions import CONVERSIONS, FIELD_KINDS, Kind, NoReading, say
from .messages import Leaf
from .profile import InputMap, OutputMap

__all__ = ["InputReader", "NoReading", "OutputWriter"]


def _kind(value: object) -> Kind:
    """A signal's value type, as the runtime's defaults and zero commands have them."""
    if isinstance(value, np.ndarray):
        return ("bool" if value.dtype == bool else "number"), tuple(value.shape)
    if type(value) is bool or isinstance(value, np.bool_):
        return "bool", ()
    if isinstance(value, (int, float, np.integer, np.floating)):
        return "number", ()
    return ("symbol" if isinstance(value, Symbol) else "any"), ()


class InputReader:
    """Turns each message of an input's topic into the input's value, by its conversion
    (grl/bridge/conversions.py)."""

    def __init__(self, m: InputMap, default: object) -> None:
        self.map = m
        self.default = default
        self.kind = _kind(default)
        self.conversion = CONVERSIONS[m.convert]
        self._check()
        self._read = self.conversion.reader(m, self.kind, default)

    def _check(self) -> None:
        m = self.map
        gives = self.conversion.fits(self.kind, m.leaf)
        if gives is not None:
            where = m.at.get("convert") if m.convert != "field" else m.at.get("field")
            source = (
                f"convert = {m.convert!r}"
                if m.convert != "field"
                else f"{m.msgtype} field {'.'.join(m.path)}"
            )
            raise GrlError(
                f"the input {m.name} holds {say(self.kind)}, but {source} gives {gives}",
                where or m.where,
            )

    def value(self, message: object) -> object:
        """The input's value from one message; a GrlError if the message has none."""
        if self.conversion.whole:
            return self._read(message)
        return self._read(messages.get(message, self.map.path))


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
                f"the output {m.name} is {say(_kind(zero))}, not a group: map it "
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
            kind = _kind(_part(zero, part, m.name))
            if not FIELD_KINDS[leaf.kind].carries(leaf, kind):
                name = f"{m.name}.{part}" if part else m.name
                raise GrlError(
                    f"{m.msgtype} field {'.'.join(path)} is "
                    f"{messages.describe(leaf)}: it cannot carry {name}, "
                    f"{say(kind)}",
                    m.at.get(f"fields.{part}" if part else "field") or m.where,
                )

    def message(self, value: object) -> object:
        """The message for one value of the output (a GrlError if it cannot be one)."""
        m = self.map
        msg = messages.new_message(m.msgtype)
        for part, (path, leaf, scale) in m.parts.items():
            v = _part(value, part, m.name)
            messages.put(
                msg, path, _field_value(v, leaf, scale, f"{m.name}" + (f".{part}" if part else ""))
            )
        messages.stamp(msg)
        return msg

    def zero_message(self) -> object | None:
        """The zero command's message (strings left empty), or None if the output
        has nothing but strings, which no robot moves by."""
        m = self.map
        if not any(FIELD_KINDS[leaf.kind].zero for _, leaf, _ in m.parts.values()):
            return None
        msg = messages.new_message(m.msgtype)
        for part, (path, leaf, scale) in m.parts.items():
            if FIELD_KINDS[leaf.kind].zero:
                v = _part(self.zero, part, m.name)
                messages.put(msg, path, _field_value(v, leaf, scale, m.name))
        messages.stamp(msg)
        return msg


def _part(value: object, part: str | None, name: str) -> object:
    """The value of one mapped part of an output: the whole (None) or a group's field."""
    if part is None:
        return value
    if not isinstance(value, GroupValue):
        raise GrlError(f"{name} is {display_string(value)}, not a group with a field {part}")
    return value[part]


def _field_value(v: object, leaf: Leaf, scale: float, name: str) -> object:
    return FIELD_KINDS[leaf.kind].write(v, leaf, scale, name)

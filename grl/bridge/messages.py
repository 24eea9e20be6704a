"""ROS 2 message types, their fields by path, and CDR, through `rosbags` (no ROS install).

A field path names a field inside a message, dots between the levels:
`pose.pose.position.x` in a nav_msgs/msg/Odometry. `leaf(type, path)` says what the
field holds, so a profile is checked against the message definitions before anything
runs; `get` and `put` read and write a field of a message object.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from grl.errors import GrlError

# rosbags' node kinds in a field definition
_BASE, _NAME, _ARRAY, _SEQUENCE = 1, 2, 3, 4

DTYPES = {
    "bool": np.bool_,
    "byte": np.uint8,
    "char": np.uint8,
    "int8": np.int8,
    "uint8": np.uint8,
    "int16": np.int16,
    "uint16": np.uint16,
    "int32": np.int32,
    "uint32": np.uint32,
    "int64": np.int64,
    "uint64": np.uint64,
    "float32": np.float32,
    "float64": np.float64,
}


@dataclass(frozen=True)
class Leaf:
    """What a field holds: `kind` is "number", "bool", "string", "message" (a nested
    message of type `msgtype`), or "numbers" (an array or sequence of numbers, of
    fixed `length` or None for a sequence); `base` is the ROS base type."""

    kind: str
    base: str = ""
    msgtype: str = ""
    length: int | None = None

    @property
    def integer(self) -> bool:
        return self.base.startswith(("int", "uint", "byte", "char"))


@cache
def typestore():
    """The message definitions of ROS 2 Humble (the standard messages are the same
    in the later distributions)."""
    try:
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        from grl.bridge.session import EXTRA

        raise GrlError(EXTRA) from None
    return get_typestore(Stores.ROS2_HUMBLE)


def known(msgtype: str) -> bool:
    return msgtype in typestore().fielddefs


def field_names(msgtype: str) -> list[str]:
    return [name for name, _ in typestore().fielddefs[msgtype][1]]


def leaf(msgtype: str, path: str) -> Leaf:
    """What the field at `path` of `msgtype` holds; a GrlError naming the part of the
    path that does not exist and the fields there are."""
    here = Leaf("message", msgtype=msgtype)
    for i, part in enumerate(path.split(".")):
        if here.kind != "message":
            done = ".".join(path.split(".")[:i])
            raise GrlError(f"{msgtype} field {done} is {describe(here)}: it has no field {part}")
        defs = dict(typestore().fielddefs[here.msgtype][1])
        if part not in defs:
            raise GrlError(
                f"{here.msgtype} has no field {part!r} (its fields: "
                f"{', '.join(field_names(here.msgtype))})"
            )
        here = _leaf_of(defs[part])
    return here


def _leaf_of(desc: tuple) -> Leaf:
    kind, rest = desc
    if kind == _BASE:
        base = rest[0]
        return Leaf("string" if base == "string" else "bool" if base == "bool" else "number", base)
    if kind == _NAME:
        return Leaf("message", msgtype=rest)
    inner, size = rest
    length = size if kind == _ARRAY else None
    if inner[0] == _BASE and inner[1][0] in DTYPES and inner[1][0] != "bool":
        return Leaf("numbers", inner[1][0], length=length)
    item = _leaf_of(inner)
    return Leaf("sequence", item.base, item.msgtype, length)  # not a signal's shape


def _what(x: Leaf) -> str:
    return {
        "number": f"number ({x.base})",
        "bool": "boolean",
        "string": "string",
        "numbers": f"{'array' if x.length else 'sequence'} of {x.base}",
        "sequence": "sequence of messages",
    }.get(x.kind, x.kind)


def describe(x: Leaf) -> str:
    """A field's kind in a sentence: 'a number (float32)', 'a sequence of float32'."""
    return ("an " if _what(x)[0] in "aeiou" else "a ") + _what(x)


def new_message(msgtype: str) -> Any:  # a rosbags message class made at run time
    """A message of `msgtype` with every field zero, false, empty or of zero length."""
    ts = typestore()
    return ts.types[msgtype](**{name: _zero(desc) for name, desc in ts.fielddefs[msgtype][1]})


def _zero(desc: tuple) -> object:
    kind, rest = desc
    if kind == _BASE:
        base = rest[0]
        return (
            ""
            if base == "string"
            else False
            if base == "bool"
            else 0.0
            if base.startswith("float")
            else 0
        )
    if kind == _NAME:
        return new_message(rest)
    inner, size = rest
    n = size if kind == _ARRAY else 0
    if inner[0] == _BASE and inner[1][0] in DTYPES:
        return np.zeros(n, dtype=DTYPES[inner[1][0]])
    return [_zero(inner) for _ in range(n)]


def get(message: Any, path: tuple[str, ...]) -> Any:
    for part in path:
        message = getattr(message, part)
    return message


def put(message: object, path: tuple[str, ...], value: object) -> None:
    for part in path[:-1]:
        message = getattr(message, part)
    setattr(message, path[-1], value)


def stamp(message: object) -> None:
    """Give a message with a std_msgs/Header the current time, as ROS stamps it."""
    header = getattr(message, "header", None)
    if header is not None and hasattr(header, "stamp"):
        ns = time.time_ns()
        header.stamp.sec, header.stamp.nanosec = ns // 1_000_000_000, ns % 1_000_000_000


def encode(message: object, msgtype: str) -> bytes:
    """The message as CDR bytes (little-endian, with the 4-byte encapsulation header)."""
    return bytes(typestore().serialize_cdr(message, msgtype, little_endian=True))


def decode(data: bytes, msgtype: str) -> Any:
    """The message in CDR bytes; a GrlError for anything that is not one."""
    from rosbags.serde import SerdeError

    try:
        return typestore().deserialize_cdr(data, msgtype)
    except (SerdeError, ValueError, TypeError, IndexError, OverflowError, MemoryError) as e:
        raise GrlError(f"not a {msgtype} in CDR: {e}") from None

"""Protobuf read by hand, for the tests that check grl's Foxglove messages against the wire
format itself (not through grl's encoder or the Foxglove SDK's decoder).

A module of the tests folder, so the bridge and observe tests both import it
(`from protobuf_helpers import fields`): tests/ has no __init__.py, so pytest puts it on
sys.path when it loads tests/conftest.py, as it puts each folder there for its own helpers.
"""

from __future__ import annotations

import struct

VARINT, FIXED64, LENGTH = 0, 1, 2  # the wire types Foxglove's messages use


def fields(data: bytes) -> dict[int, object]:
    """One message's fields by number: varints as ints, 64-bit fields as doubles, and
    length-delimited ones (strings, packed arrays, messages) as bytes, which `fields`
    reads again for a nested message. A field given twice keeps its last value."""
    out: dict[int, object] = {}
    i = 0

    def varint() -> int:
        nonlocal i
        n = shift = 0
        while True:
            b = data[i]
            i += 1
            n |= (b & 0x7F) << shift
            shift += 7
            if b < 0x80:
                return n

    while i < len(data):
        key = varint()
        field, wire = key >> 3, key & 7
        if wire == VARINT:
            out[field] = varint()
        elif wire == FIXED64:
            (out[field],) = struct.unpack_from("<d", data, i)
            i += 8
        elif wire == LENGTH:
            n = varint()
            out[field] = data[i : i + n]
            i += n
        else:
            raise ValueError(f"field {field} has wire type {wire}, which these tests do not read")
    return out

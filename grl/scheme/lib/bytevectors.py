"""R7RS bytevectors (6.9). A bytevector is a Python `bytearray`."""

from __future__ import annotations

from grl.reader.datum import UNSPECIFIED, MString
from grl.scheme.lib.args import destination, index, length_arg, span, string_arg
from grl.scheme.primitives import fail, primitive, wrong_type


def bytevector_arg(proc: str, bytevector: object, position: int | None = 1) -> bytearray:
    """`b`, which must be a bytevector."""
    if type(bytevector) is not bytearray:
        raise wrong_type(proc, "a bytevector", bytevector, position)
    return bytevector


def byte(proc: str, x: object, position: int | None = None) -> int:
    """`x`, which must be an exact integer from 0 to 255."""
    if type(x) is not int or not 0 <= x <= 255:
        raise wrong_type(proc, "an exact integer from 0 to 255", x, position)
    return x


@primitive("bytevector?", 1)
def is_bytevector(x: object) -> bool:
    return type(x) is bytearray


@primitive("make-bytevector", 1, 2)
def make_bytevector(k: object, fill: object = 0) -> bytearray:
    n = length_arg("make-bytevector", k, 1)
    return bytearray([byte("make-bytevector", fill, 2)]) * n


@primitive("bytevector", 0, None)
def bytevector(*items: object) -> bytearray:
    return bytearray(byte("bytevector", x, i) for i, x in enumerate(items, 1))


@primitive("bytevector-length", 1)
def bytevector_length(bytevector: object) -> int:
    return len(bytevector_arg("bytevector-length", bytevector, None))


@primitive("bytevector-u8-ref", 2)
def bytevector_u8_ref(bytevector: object, k: object) -> int:
    bv = bytevector_arg("bytevector-u8-ref", bytevector)
    return bv[index("bytevector-u8-ref", k, len(bv), "bytevector")]


@primitive("bytevector-u8-set!", 3)
def bytevector_u8_set(bytevector: object, k: object, x: object) -> object:
    bv = bytevector_arg("bytevector-u8-set!", bytevector)
    i = index("bytevector-u8-set!", k, len(bv), "bytevector")
    bv[i] = byte("bytevector-u8-set!", x, 3)
    return UNSPECIFIED


def _slice(
    proc: str, bytevector: object, start: object, end: object, position: int = 1
) -> bytearray:
    bv = bytevector_arg(proc, bytevector, position)
    i, j = span(proc, len(bv), "bytevector", start, end, position + 1)
    return bv[i:j]


@primitive("bytevector-copy", 1, 3)
def bytevector_copy(bytevector: object, start: object = None, end: object = None) -> bytearray:
    return _slice("bytevector-copy", bytevector, start, end)


@primitive("bytevector-copy!", 3, 5)
def bytevector_copy_into(
    to: object, at: object, source: object, start: object = None, end: object = None
) -> object:
    target = bytevector_arg("bytevector-copy!", to)
    piece = _slice("bytevector-copy!", source, start, end, position=3)
    k = destination("bytevector-copy!", at, len(target), len(piece))
    target[k : k + len(piece)] = piece
    return UNSPECIFIED


@primitive("bytevector-append", 0, None)
def bytevector_append(*items: object) -> bytearray:
    out = bytearray()
    for i, b in enumerate(items, 1):
        out += bytevector_arg("bytevector-append", b, i)
    return out


@primitive("utf8->string", 1, 3)
def utf8_to_string(bytevector: object, start: object = None, end: object = None) -> MString:
    data = _slice("utf8->string", bytevector, start, end)
    try:
        return MString(data.decode("utf-8"))
    except UnicodeDecodeError as e:
        raise fail(f"utf8->string: invalid UTF-8 at byte {e.start}") from None


@primitive("string->utf8", 1, 3)
def string_to_utf8(s: object, start: object = None, end: object = None) -> bytearray:
    text = string_arg("string->utf8", s, 1).s
    i, j = span("string->utf8", len(text), "string", start, end)
    try:
        return bytearray(text[i:j].encode("utf-8"))
    except UnicodeEncodeError as e:  # a lone surrogate cannot be encoded
        raise fail(f"string->utf8: character {i + e.start} has no UTF-8 encoding") from None

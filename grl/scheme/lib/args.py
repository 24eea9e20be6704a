"""Argument checks shared by the standard procedures: indices and start/end ranges.

Every check raises a SchemeError naming the procedure, so a bad Scheme argument never
surfaces as a Python IndexError or TypeError.
"""

from __future__ import annotations

from grl.reader.datum import Char, MString
from grl.scheme.primitives import fail, wrong_type


def exact_nonneg(
    proc: str, x: object, position: int | None = None, what: str = "an exact non-negative integer"
) -> int:
    """`x` as a Python int, which it must be (and not a boolean), and >= 0."""
    if type(x) is not int or x < 0:
        raise wrong_type(proc, what, x, position)
    return x


MAX_LENGTH = 1 << 24
"""The largest list, vector, string or bytevector the make- procedures will build: a
limit of memory (a vector of 2**24 elements is 128 MiB of references and a tenth of a
second to make), so a typo's 100,000,000 is an error at once, not a second and 800 MB."""


def length_arg(proc: str, k: object, position: int | None = 1) -> int:
    """The length argument of a make- procedure: exact, >= 0, and not absurdly large."""
    n = exact_nonneg(proc, k, position)
    if n > MAX_LENGTH:
        raise fail(f"{proc}: length {n} out of range (at most {MAX_LENGTH})")
    return n


def index(proc: str, k: object, length: int, kind: str, position: int | None = 2) -> int:
    """A valid index into a sequence of `length` elements (a `kind`: "vector", ...)."""
    if type(k) is not int:
        raise wrong_type(proc, "an exact integer index", k, position)
    if not 0 <= k < length:
        raise fail(f"{proc}: index {k} out of range for a {kind} of length {length}")
    return k


def span(
    proc: str, length: int, kind: str, start: object = None, end: object = None, position: int = 2
) -> tuple[int, int]:
    """The (start, end) of an optional start/end pair of arguments, checked.

    `position` is the argument number of `start` (for messages); None means absent.
    """
    s = 0 if start is None else _bound(proc, start, position, "start")
    e = length if end is None else _bound(proc, end, position + 1, "end")
    if s > length:
        raise fail(f"{proc}: start {s} out of range for a {kind} of length {length}")
    if e > length:
        raise fail(f"{proc}: end {e} out of range for a {kind} of length {length}")
    if s > e:
        raise fail(
            f"{proc}: start {s} out of range (after end {e}) for a {kind} of length {length}"
        )
    return s, e


def _bound(proc: str, x: object, position: int, which: str) -> int:
    if type(x) is not int:
        raise wrong_type(proc, f"an exact integer {which}", x, position)
    if x < 0:
        raise fail(f"{proc}: {which} {x} out of range (negative)")
    return x


def destination(proc: str, at: object, length: int, count: int) -> int:
    """The destination index of a copy of `count` elements into a sequence of `length`."""
    if type(at) is not int:
        raise wrong_type(proc, "an exact integer index", at, 2)
    if not 0 <= at <= length - count:
        raise fail(
            f"{proc}: destination index {at} out of range: {count} elements "
            f"do not fit in a sequence of length {length}"
        )
    return at


def string_arg(proc: str, x: object, position: int | None = None) -> MString:
    """`x`, which must be a Scheme string."""
    if type(x) is not MString:
        raise wrong_type(proc, "a string", x, position)
    return x


def char_arg(proc: str, x: object, position: int | None = None) -> str:
    """The Python one-character str of the Scheme character `x`."""
    if type(x) is not Char:
        raise wrong_type(proc, "a character", x, position)
    return x.ch

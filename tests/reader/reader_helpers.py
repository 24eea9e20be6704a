"""Shared helpers for the reader tests: building expected data and reading one datum."""

from __future__ import annotations

import pytest

from grl.errors import GrlSyntaxError, IncompleteInput
from grl.reader import NIL, Char, MString, Pair, equal, make_list, read_all, sym


def L(*items: object, tail: object = NIL) -> object:  # reads like Scheme's list
    """A Scheme list of `items`: Python strs stand for symbols, tuples for sublists."""
    return make_list([_conv(x) for x in items], _conv(tail))


def _conv(x: object) -> object:
    if isinstance(x, str):
        return sym(x)
    if isinstance(x, tuple):
        return L(*x)
    return x


def S(text: str) -> MString:
    return MString(text)


def C(ch: str) -> Char:
    return Char(ch)


def read_one(text: str) -> object:
    """The only datum of `text`."""
    data = read_all(text, "<test>")
    assert len(data) == 1, f"expected one datum in {text!r}, got {len(data)}"
    return data[0]


def same(a: object, b: object) -> bool:
    """Scheme equal?, with booleans never equal to numbers and exact types checked."""
    return equal(a, b)


def syntax_error(text: str) -> GrlSyntaxError:
    """The error reading `text` raises (asserting it is a complete-input error)."""
    with pytest.raises(GrlSyntaxError) as info:
        read_all(text, "<test>")
    assert not isinstance(info.value, IncompleteInput), info.value.format()
    return info.value


def incomplete(text: str) -> IncompleteInput:
    with pytest.raises(IncompleteInput) as info:
        read_all(text, "<test>")
    return info.value


__all__ = ["C", "L", "Pair", "S", "incomplete", "read_one", "same", "syntax_error", "sym"]

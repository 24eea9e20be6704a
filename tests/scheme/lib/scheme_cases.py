"""Shared by the tests of grl.scheme.lib: Scheme data written as Python literals.

In a case table, a Python `str` stands for a Scheme string, a tuple for a proper
list, a Python list for a vector, `bytes` for a bytevector, `Ch("a")` for a
character, `Sy("a")` for a symbol and `Dot((1, 2), 3)` for `(1 2 . 3)`; numbers and
booleans are themselves. grl is imported only when a test runs, so collecting the
tests never depends on a module that is still being written.
"""

from __future__ import annotations

from dataclasses import dataclass

import pytest


@dataclass(frozen=True)
class Ch:
    ch: str


@dataclass(frozen=True)
class Sy:
    name: str


@dataclass(frozen=True)
class Dot:
    items: tuple
    tail: object


def scm(x: object) -> object:
    """The Scheme datum a case-table literal stands for (fresh on every call)."""
    from grl.reader.datum import Char, MString, make_list, sym

    if isinstance(x, str):
        return MString(x)
    if isinstance(x, tuple):
        return make_list([scm(e) for e in x])
    if isinstance(x, list):
        return [scm(e) for e in x]
    if isinstance(x, bytes):
        return bytearray(x)
    if isinstance(x, Ch):
        return Char(x.ch)
    if isinstance(x, Sy):
        return sym(x.name)
    if isinstance(x, Dot):
        return make_list([scm(e) for e in x.items], scm(x.tail))
    return x


def prim(name: str):
    """The registered primitive `name`."""
    import grl.scheme.lib  # noqa: F401  # registers the procedures
    from grl.scheme.primitives import PRIMITIVES

    return PRIMITIVES[name]


def apply(name: str, args: tuple) -> object:
    """Call primitive `name` on the Scheme data of `args`."""
    return prim(name)(*[scm(a) for a in args])


def check(name: str, args: tuple, expected: object) -> None:
    """Assert that (name . args) is `equal?` to `expected` (so exactness counts)."""
    from grl.reader.datum import equal
    from grl.reader.printer import write_string

    result = apply(name, args)
    want = scm(expected)
    assert equal(result, want), (
        f"({name} ...) gave {write_string(result)}, not {write_string(want)}"
    )


def check_error(name: str, args: tuple, fragment: str) -> str:
    """Assert that (name . args) raises a SchemeError whose text contains `fragment`."""
    from grl.errors import SchemeError

    with pytest.raises(SchemeError) as info:
        apply(name, args)
    text = info.value.sentence()
    assert fragment in text, text
    return text

"""R7RS strings (6.7). A string is an `MString`; mutation replaces its `.s`.

Every string a procedure returns is a fresh MString, so mutating a result never
changes an argument.
"""

from __future__ import annotations

import itertools
import operator
from collections.abc import Callable

from grl.reader.datum import UNSPECIFIED, Char, MString
from grl.scheme.lib.args import (
    char_arg,
    destination,
    index,
    length_arg,
    span,
    string_arg,
)
from grl.scheme.lib.lists import elements
from grl.scheme.primitives import primitive, wrong_type


@primitive("string?", 1)
def is_string(x: object) -> bool:
    return type(x) is MString


@primitive("make-string", 1, 2)
def make_string(k: object, fill: object = None) -> MString:
    n = length_arg("make-string", k, 1)
    ch = " " if fill is None else char_arg("make-string", fill, 2)
    return MString(ch * n)


@primitive("string", 0, None)
def string(*chars: object) -> MString:
    return MString("".join(char_arg("string", c, i) for i, c in enumerate(chars, 1)))


@primitive("string-length", 1)
def string_length(s: object) -> int:
    return len(string_arg("string-length", s).s)


@primitive("string-ref", 2)
def string_ref(s: object, k: object) -> Char:
    text = string_arg("string-ref", s, 1).s
    return Char(text[index("string-ref", k, len(text), "string")])


@primitive("string-set!", 3)
def string_set(s: object, k: object, char: object) -> object:
    ms = string_arg("string-set!", s, 1)
    i = index("string-set!", k, len(ms.s), "string")
    ms.s = ms.s[:i] + char_arg("string-set!", char, 3) + ms.s[i + 1 :]
    return UNSPECIFIED


# --- comparison -------------------------------------------------------------------------


def _comparison(proc: str, op: Callable[[str, str], bool], key: Callable[[str], str]) -> None:
    def compare(*args: object) -> bool:
        keys = [key(string_arg(proc, s, i).s) for i, s in enumerate(args, 1)]
        return all(op(a, b) for a, b in itertools.pairwise(keys))

    compare.__name__ = proc.replace("-", "_").replace("?", "_p")
    primitive(proc, 1, None)(compare)


for _suffix, _op in (
    ("=?", operator.eq),
    ("<?", operator.lt),
    (">?", operator.gt),
    ("<=?", operator.le),
    (">=?", operator.ge),
):
    _comparison(f"string{_suffix}", _op, str)  # Python orders str by code point
    _comparison(f"string-ci{_suffix}", _op, str.casefold)


# --- pieces -----------------------------------------------------------------------------


def _slice(proc: str, s: object, start: object, end: object) -> str:
    text = string_arg(proc, s, 1).s
    i, j = span(proc, len(text), "string", start, end)
    return text[i:j]


@primitive("substring", 2, 3)
def substring(s: object, start: object, end: object = None) -> MString:
    return MString(_slice("substring", s, start, end))


@primitive("string-copy", 1, 3)
def string_copy(s: object, start: object = None, end: object = None) -> MString:
    return MString(_slice("string-copy", s, start, end))


@primitive("string-append", 0, None)
def string_append(*strings: object) -> MString:
    return MString("".join(string_arg("string-append", s, i).s for i, s in enumerate(strings, 1)))


@primitive("string->list", 1, 3)
def string_to_list(s: object, start: object = None, end: object = None) -> object:
    from grl.reader.datum import make_list

    return make_list(Char(c) for c in _slice("string->list", s, start, end))


@primitive("list->string", 1)
def list_to_string(lst: object) -> MString:
    chars = elements("list->string", lst)
    out = []
    for c in chars:
        if type(c) is not Char:
            raise wrong_type("list->string", "a list of characters", lst)
        out.append(c.ch)
    return MString("".join(out))


@primitive("string->vector", 1, 3)
def string_to_vector(s: object, start: object = None, end: object = None) -> list[object]:
    return [Char(c) for c in _slice("string->vector", s, start, end)]


@primitive("vector->string", 1, 3)
def vector_to_string(v: object, start: object = None, end: object = None) -> MString:
    if type(v) is not list:
        raise wrong_type("vector->string", "a vector", v, 1)
    i, j = span("vector->string", len(v), "vector", start, end)
    out = []
    for c in v[i:j]:
        if type(c) is not Char:
            raise wrong_type("vector->string", "a vector of characters", v, 1)
        out.append(c.ch)
    return MString("".join(out))


# --- mutation ---------------------------------------------------------------------------


@primitive("string-copy!", 3, 5)
def string_copy_into(
    to: object, at: object, source: object, start: object = None, end: object = None
) -> object:
    target = string_arg("string-copy!", to, 1)
    piece = _slice_at("string-copy!", source, start, end)
    k = destination("string-copy!", at, len(target.s), len(piece))
    target.s = target.s[:k] + piece + target.s[k + len(piece) :]
    return UNSPECIFIED


def _slice_at(proc: str, s: object, start: object, end: object) -> str:
    # Like _slice, but the source string is argument 3 and its range arguments 4 and 5.
    text = string_arg(proc, s, 3).s
    i, j = span(proc, len(text), "string", start, end, position=4)
    return text[i:j]


@primitive("string-fill!", 2, 4)
def string_fill(s: object, fill: object, start: object = None, end: object = None) -> object:
    target = string_arg("string-fill!", s, 1)
    ch = char_arg("string-fill!", fill, 2)
    i, j = span("string-fill!", len(target.s), "string", start, end, position=3)
    target.s = target.s[:i] + ch * (j - i) + target.s[j:]
    return UNSPECIFIED


# --- case -------------------------------------------------------------------------------


@primitive("string-upcase", 1)
def string_upcase(s: object) -> MString:
    return MString(string_arg("string-upcase", s).s.upper())


@primitive("string-downcase", 1)
def string_downcase(s: object) -> MString:
    return MString(string_arg("string-downcase", s).s.lower())


@primitive("string-foldcase", 1)
def string_foldcase(s: object) -> MString:
    return MString(string_arg("string-foldcase", s).s.casefold())

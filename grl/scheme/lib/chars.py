"""R7RS characters (6.6), Unicode-aware through Python's str methods and unicodedata."""

from __future__ import annotations

import itertools
import operator
import unicodedata
from collections.abc import Callable

from grl.reader.datum import Char
from grl.scheme.lib.args import char_arg
from grl.scheme.primitives import fail, primitive, wrong_type


def _single(mapped: str, original: str) -> str:
    # Full case mappings can give several characters (upcase of "ß" is "SS"); a
    # character maps to itself then, as the simple Unicode mappings say.
    return mapped if len(mapped) == 1 else original


def fold(ch: str) -> str:
    """Simple case folding of one character."""
    folded = ch.casefold()
    if len(folded) == 1:
        return folded
    lower = ch.lower()
    return lower if len(lower) == 1 else ch


@primitive("char?", 1)
def is_char(x: object) -> bool:
    return type(x) is Char


def _chars(proc: str, args: tuple[object, ...]) -> list[str]:
    return [char_arg(proc, x, i) for i, x in enumerate(args, 1)]


def _comparison(proc: str, op: Callable[[int, int], bool], key: Callable[[str], int]) -> None:
    """Define `proc`, which compares characters by `op` on their `key` (a code point)."""

    def compare(*args: object) -> bool:
        keys = [key(c) for c in _chars(proc, args)]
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
    _comparison(f"char{_suffix}", _op, ord)
    _comparison(f"char-ci{_suffix}", _op, lambda c: ord(fold(c)))


def _char_predicate(proc: str, test: Callable[[str], bool]) -> None:
    def predicate(x: object) -> bool:
        return test(char_arg(proc, x))

    predicate.__name__ = proc.replace("-", "_").replace("?", "_p")
    primitive(proc, 1)(predicate)


_NOT_WHITE = frozenset("\x1c\x1d\x1e\x1f")  # Python counts these separators as spaces

_char_predicate("char-alphabetic?", str.isalpha)
_char_predicate("char-numeric?", lambda c: unicodedata.category(c) == "Nd")
_char_predicate("char-whitespace?", lambda c: c.isspace() and c not in _NOT_WHITE)
_char_predicate("char-upper-case?", str.isupper)
_char_predicate("char-lower-case?", str.islower)


@primitive("digit-value", 1)
def digit_value(x: object) -> object:
    ch = char_arg("digit-value", x)
    if unicodedata.category(ch) != "Nd":
        return False
    return unicodedata.decimal(ch)


@primitive("char->integer", 1)
def char_to_integer(x: object) -> int:
    return ord(char_arg("char->integer", x))


@primitive("integer->char", 1)
def integer_to_char(n: object) -> Char:
    if type(n) is not int:
        raise wrong_type("integer->char", "an exact integer", n)
    if not 0 <= n <= 0x10FFFF or 0xD800 <= n <= 0xDFFF:
        raise fail(
            f"integer->char: {n} out of range: not a Unicode scalar value "
            "(0 to #x10FFFF, excluding #xD800 to #xDFFF)"
        )
    return Char(chr(n))


@primitive("char-upcase", 1)
def char_upcase(x: object) -> Char:
    ch = char_arg("char-upcase", x)
    return Char(_single(ch.upper(), ch))


@primitive("char-downcase", 1)
def char_downcase(x: object) -> Char:
    ch = char_arg("char-downcase", x)
    return Char(_single(ch.lower(), ch))


@primitive("char-foldcase", 1)
def char_foldcase(x: object) -> Char:
    return Char(fold(char_arg("char-foldcase", x)))

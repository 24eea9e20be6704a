"""Number syntax: the one home for reading and writing Scheme numbers.

The reader's grammar hands every number-like token to `parse_number`; the Scheme
layer's `string->number` and `number->string` call the same two functions, so the
syntax a program can write and the syntax `read` accepts never drift apart.

Supported: the R7RS real numbers. Exact integers of any size, rationals (`1/2`,
normalized: `4/2` is the integer 2), decimals with an optional `e` exponent, the
special floats `+inf.0 -inf.0 +nan.0 -nan.0`, and the prefixes `#x #b #o #d` (radix)
and `#e #i` (exactness) in either order. Case is not significant (`#X1F`, `1E3`).

Not supported: complex numbers (`1+2i`, `+i`, `1@2`); `parse_number` returns None
for them, so the reader treats `+i` as an identifier. Exact numbers written with huge
exponents (`#e1e999999`) are refused (None) instead of exhausting memory.
"""

from __future__ import annotations

import math
import re
import sys
from fractions import Fraction

Number = int | Fraction | float

_DIGITS = {2: "[01]", 8: "[0-7]", 10: "[0-9]", 16: "[0-9a-f]"}
_RATIONAL = {
    radix: re.compile(rf"([+-]?)({d}+)(?:/({d}+))?", re.ASCII)
    for radix, d in _DIGITS.items()
}
_DECIMAL = re.compile(r"([+-]?)([0-9]*)(?:\.([0-9]*))?(?:e([+-]?[0-9]+))?", re.ASCII)
_PLAIN_DECIMAL = re.compile(
    r"[+-]?[0-9]+|([+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)", re.ASCII
)
_SPECIAL = {"+inf.0": math.inf, "-inf.0": -math.inf, "+nan.0": math.nan, "-nan.0": math.nan}
_RADIX_PREFIX = {"x": 16, "b": 2, "o": 8, "d": 10}

# Exact numbers with exponents beyond this are refused: 10**100000 is already a
# 100000-digit integer, and a typo should not cost minutes.
_MAX_EXACT_EXPONENT = 100_000


def parse_number(text: str, radix: int = 10) -> Number | None:
    """The number `text` denotes, or None if it is not number syntax.

    Args:
        text: the characters of the number, prefixes included (`#x-ff`, `#e1.5`).
        radix: the radix used when `text` has no radix prefix (2, 8, 10 or 16).

    Raises:
        ValueError: if `radix` is not 2, 8, 10 or 16 (a caller's mistake).
    """
    if radix not in _DIGITS:
        raise ValueError(f"radix must be 2, 8, 10 or 16, not {radix}")
    if radix == 10:
        # The common cases (plain decimal integers and decimals) without the prefix
        # and exactness machinery below: numbers are a third of a program's atoms.
        m = _PLAIN_DECIMAL.fullmatch(text)
        if m is not None:
            if m.group(1) is not None:
                return float(text)
            if len(text) < 4000:
                return int(text)
    s = text.lower()
    exactness = ""
    radix_given = False
    while s.startswith("#"):
        flag = s[1:2]
        if flag in ("e", "i") and not exactness:
            exactness = flag
        elif flag in _RADIX_PREFIX and not radix_given:
            radix, radix_given = _RADIX_PREFIX[flag], True
        else:
            return None
        s = s[2:]
    if not s:
        return None
    special = _SPECIAL.get(s)
    if special is not None:
        return None if exactness == "e" else special
    m = _RATIONAL[radix].fullmatch(s)
    if m is not None:
        return _rational(m, radix, exactness)
    if radix == 10:
        m = _DECIMAL.fullmatch(s)
        if m is not None and (m.group(2) or m.group(3)):
            return _decimal(s, m, exactness)
    return None


def _rational(m: re.Match, radix: int, exactness: str) -> Number | None:
    sign, num_text, den_text = m.groups()
    num = _parse_int(num_text, radix)
    den = 1 if den_text is None else _parse_int(den_text, radix)
    if den == 0:
        return None  # 1/0 is no number; the reader reports it
    if exactness == "i":
        value = _to_float(num, den)
        return -value if sign == "-" else value
    if sign == "-":
        num = -num
    return num if den == 1 else _normalize(Fraction(num, den))


def _decimal(s: str, m: re.Match, exactness: str) -> Number | None:
    if exactness != "e":
        return float(s)
    sign, whole, frac, exp = m.groups()
    frac = frac or ""
    exponent = int(exp or "0") - len(frac)
    if abs(exponent) > _MAX_EXACT_EXPONENT:
        return None
    mantissa = _parse_int((whole or "") + frac or "0", 10)
    if sign == "-":
        mantissa = -mantissa
    if exponent >= 0:
        return mantissa * 10**exponent
    return _normalize(Fraction(mantissa, 10**-exponent))


def _normalize(q: Fraction) -> int | Fraction:
    """Exact rationals with denominator 1 are integers in the data model."""
    return q.numerator if q.denominator == 1 else q


def _to_float(num: int, den: int) -> float:
    """num/den correctly rounded, with overflow to infinity instead of an exception."""
    try:
        return num / den
    except OverflowError:
        return math.inf


def _digit_limit() -> int:
    """How many decimal digits int() and str() may convert at once (Python 3.11+)."""
    limit = sys.get_int_max_str_digits() if hasattr(sys, "get_int_max_str_digits") else 0
    return limit - 1 if limit else 1 << 30


def _parse_int(digits: str, radix: int) -> int:
    # Python refuses decimal conversions longer than sys.get_int_max_str_digits();
    # exact integers of any size must still read, so convert long ones in halves.
    if radix != 10 or len(digits) <= _digit_limit():
        return int(digits, radix)
    half = len(digits) // 2
    return _parse_int(digits[:half], 10) * 10 ** (len(digits) - half) + _parse_int(
        digits[half:], 10
    )


def _int_to_decimal(n: int) -> str:
    """str(n) for a non-negative int of any size (see _parse_int)."""
    limit = _digit_limit()
    if n.bit_length() < limit * 3:  # fewer than `limit` digits: log2(10) > 3
        return str(n)
    k = int(n.bit_length() * 0.30103) // 2
    high, low = divmod(n, 10**k)
    return _int_to_decimal(high) + _int_to_decimal(low).zfill(k)


_RADIX_FORMAT = {2: "b", 8: "o", 16: "x"}


def _format_int(n: int, radix: int) -> str:
    sign = "-" if n < 0 else ""
    n = abs(n)
    if radix == 10:
        return sign + _int_to_decimal(n)
    return sign + format(n, _RADIX_FORMAT[radix])


def format_number(x: Number, radix: int = 10) -> str:
    """The external representation of `x`, which `parse_number` reads back exactly.

    Floats use the shortest text that reads back to the same value (`1.0`, `-0.0`,
    `1e+100`, `+inf.0`, `+nan.0`); they can only be written in radix 10.

    Raises:
        ValueError: for a radix other than 2, 8, 10, 16, or a float in radix != 10.
        TypeError: if `x` is not an int, Fraction or float (booleans are not numbers).
    """
    if radix not in _DIGITS:
        raise ValueError(f"radix must be 2, 8, 10 or 16, not {radix}")
    if isinstance(x, bool):
        raise TypeError("booleans are not numbers")
    if isinstance(x, int):
        return _format_int(x, radix)
    if isinstance(x, Fraction):
        return f"{_format_int(x.numerator, radix)}/{_format_int(x.denominator, radix)}"
    if isinstance(x, float):
        if radix != 10:
            raise ValueError("inexact numbers can only be written in radix 10")
        if x != x:
            return "+nan.0"
        if x in (math.inf, -math.inf):
            return "+inf.0" if x > 0 else "-inf.0"
        return repr(x)  # shortest round-trip text, always valid R7RS decimal syntax
    raise TypeError(f"not a real number: {x!r}")

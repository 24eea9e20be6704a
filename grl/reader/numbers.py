"""Number syntax: the one home for reading and writing Scheme numbers.

The reader's grammar hands every number-like token to `parse_number`; the Scheme
layer's `string->number` and `number->string` call the same two functions, so the
syntax a program can write and the syntax `read` accepts never drift apart.

All of R7RS 7.1.1: exact integers of any size, rationals (`1/2`, normalized: `4/2` is
the integer 2), decimals with an exponent (`1e3`; R5RS's markers `s f d l` read like
`e`), the special floats `+inf.0 -inf.0 +nan.0 -nan.0`, complex numbers in
rectangular (`1+2i`, `-2.5+0.0i`, `+i`, `3.0+inf.0i`) and polar (`1@2`) notation, and
the prefixes `#x #b #o #d` (radix) and `#e #i` (exactness) in either order. Case is
not significant (`#X1F`, `1E3`, `1+2I`).

Values: `int`, `Fraction`, `float`; `ExactComplex` for exact complex numbers and
Python's `complex` for inexact ones. A complex number whose imaginary part is an
exact zero is a real (`1.0+0i` is 1.0); an inexact zero keeps it complex
(`1+0.0i` is the complex 1.0+0.0i). Exact numbers written with huge exponents
(`#e1e999999`) are refused (None) instead of exhausting memory.
"""

from __future__ import annotations

import math
import re
import sys
from fractions import Fraction
from typing import cast

from grl.reader.exact_complex import ExactComplex, rectangular

Real = int | Fraction | float
Number = int | Fraction | float | ExactComplex | complex

_DIGITS = {2: "[01]", 8: "[0-7]", 10: "[0-9]", 16: "[0-9a-f]"}
_RATIONAL = {
    radix: re.compile(rf"([+-]?)({d}+)(?:/({d}+))?", re.ASCII) for radix, d in _DIGITS.items()
}
_DECIMAL = re.compile(r"([+-]?)([0-9]*)(?:\.([0-9]*))?(?:[esfdl]([+-]?[0-9]+))?", re.ASCII)
_PLAIN_DECIMAL = re.compile(
    r"[+-]?[0-9]+|([+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)", re.ASCII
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
    value = _real(s, radix, exactness)
    if value is None and (s[-1] == "i" or "@" in s):
        return _complex(s, radix, exactness)
    return value


def _real(s: str, radix: int, exactness: str) -> Real | None:
    """The real number `s` (lower case, no prefixes) denotes, or None."""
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


def _complex_syntax(radix: int) -> tuple[re.Pattern[str], re.Pattern[str]]:
    """Regular expressions for R7RS's rectangular and polar <complex R> (lower case).

    One match finds the parts (no part of a number is tried twice: a long malformed
    token costs linear time); `_real` then converts each part.
    """
    d = _DIGITS[radix]
    ureal = rf"{d}+(?:/{d}+)?"
    if radix == 10:
        ureal = rf"(?:{ureal}|(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[esfdl][+-]?[0-9]+)?)"
    real = rf"(?:[+-]?{ureal}|[+-](?:inf|nan)\.0)"
    rectangular = re.compile(rf"({real})?([+-](?:{ureal}|(?:inf|nan)\.0)?)i", re.ASCII)
    polar = re.compile(rf"({real})@({real})", re.ASCII)
    return rectangular, polar


_COMPLEX_SYNTAX = {radix: _complex_syntax(radix) for radix in _DIGITS}


def _complex(s: str, radix: int, exactness: str) -> Number | None:
    """A complex number in rectangular (`1+2i`, `+i`) or polar (`1@2`) notation."""
    rectangular_syntax, polar_syntax = _COMPLEX_SYNTAX[radix]
    m = rectangular_syntax.fullmatch(s)
    if m is not None:
        re_text, im_text = m.groups()
        re_part = 0 if re_text is None else _real(re_text, radix, exactness)
        im_part = _imaginary(im_text, radix, exactness)
        if re_part is None or im_part is None:  # #e+inf.0i, 1/0+i
            return None
        return make_rectangular(re_part, im_part)
    m = polar_syntax.fullmatch(s)
    if m is not None:
        magnitude = _real(m.group(1), radix, exactness)
        angle = _real(m.group(2), radix, exactness)
        if magnitude is not None and angle is not None:
            return _polar(magnitude, angle, exactness)
    return None


def _imaginary(t: str, radix: int, exactness: str) -> Real | None:
    """The imaginary part written `t` before the `i`: a sign, then digits or nothing."""
    if t[:1] not in ("+", "-"):
        return None
    if len(t) == 1:
        unit = 1 if t == "+" else -1
        return float(unit) if exactness == "i" else unit
    return _real(t, radix, exactness)


def make_rectangular(re_part: Real, im_part: Real) -> Real | ExactComplex | complex:
    """re + im·i: exact if both parts are, a real if `im` is an exact zero."""
    t = type(im_part)
    if (t is int or t is Fraction) and im_part == 0:
        return re_part
    if t is not float and type(re_part) is not float:
        return rectangular(re_part, im_part)  # type: ignore[arg-type]
    return complex(_to_float_part(re_part), _to_float_part(im_part))


def _to_float_part(x: Real) -> float:
    if type(x) is float:
        return x
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def make_polar(magnitude: Real, angle: Real) -> Real | complex:
    """The number with this magnitude and angle: inexact unless the angle is exact 0."""
    if type(angle) is not float and angle == 0:
        return magnitude
    m, a = _to_float_part(magnitude), _to_float_part(angle)
    if not math.isfinite(a):
        return complex(math.nan, math.nan)
    return complex(m * math.cos(a), m * math.sin(a))


def _polar(magnitude: Real, angle: Real, exactness: str) -> Number | None:
    z = make_polar(magnitude, angle)
    if exactness != "e" or type(z) is not complex:
        return z
    if not (math.isfinite(z.real) and math.isfinite(z.imag)):
        return None
    return rectangular(_normalize(Fraction(z.real)), _normalize(Fraction(z.imag)))


def _rational(m: re.Match[str], radix: int, exactness: str) -> Real | None:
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


def _decimal(s: str, m: re.Match[str], exactness: str) -> Real | None:
    sign, whole, frac, exp = m.groups()
    if exactness != "e":
        if exp is not None and "e" not in s:  # 1s2, 1d2: Python spells them 1e2
            s = f"{sign}{whole}.{frac or ''}e{exp}"
        return float(s)
    frac = frac or ""
    exponent = int(exp or "0") - len(frac)
    if abs(exponent) > _MAX_EXACT_EXPONENT:
        return None
    mantissa = _parse_int((whole or "") + frac or "0", 10)
    if sign == "-":
        mantissa = -mantissa
    if exponent >= 0:
        return mantissa * cast(int, 10**exponent)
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
    return _parse_int(digits[:half], 10) * cast(int, 10 ** (len(digits) - half)) + _parse_int(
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

    Floats are written the Scheme way: the shortest digits that read back to the same
    value, always with a point, and an exponent without `+` or leading zeros (`1.0`,
    `-0.0`, `1.5e-7`, `1.0e21`, `5.0e-324`, `+inf.0`, `+nan.0`). Complex numbers are
    written in rectangular notation: `1+2i`, `+2i` and `-i` (an exact zero real part
    is left out), `0.0+2.0i`, `1.5-inf.0i`. Inexact numbers can only be written in
    radix 10.

    Raises:
        ValueError: for a radix other than 2, 8, 10, 16, or an inexact number in
            radix != 10.
        TypeError: if `x` is not a number (booleans are not numbers).
    """
    if radix not in _DIGITS:
        raise ValueError(f"radix must be 2, 8, 10 or 16, not {radix}")
    if isinstance(x, bool):
        raise TypeError("booleans are not numbers")
    if isinstance(x, int):
        return _format_int(x, radix)
    if isinstance(x, Fraction):
        return _format_rational(x, radix)
    if isinstance(x, float):
        if radix != 10:
            raise ValueError("inexact numbers can only be written in radix 10")
        return format_float(x)
    if type(x) is ExactComplex:
        re_text = "" if x.re == 0 else _format_rational(x.re, radix)
        if x.im == 1 or x.im == -1:
            return f"{re_text}{'+' if x.im > 0 else '-'}i"
        im_text = _format_rational(x.im, radix)
        return f"{re_text}{'' if x.im < 0 else '+'}{im_text}i"
    if isinstance(x, complex):
        if radix != 10:
            raise ValueError("inexact numbers can only be written in radix 10")
        im_text = format_float(x.imag)
        return f"{format_float(x.real)}{'' if im_text[0] in '+-' else '+'}{im_text}i"
    raise TypeError(f"not a number: {x!r}")


def _format_rational(q: int | Fraction, radix: int) -> str:
    if type(q) is int:
        return _format_int(q, radix)
    return f"{_format_int(q.numerator, radix)}/{_format_int(q.denominator, radix)}"


def format_float(x: float) -> str:
    """A float as Scheme writes it (see format_number)."""
    if x != x:
        return "+nan.0"
    if x in (math.inf, -math.inf):
        return "+inf.0" if x > 0 else "-inf.0"
    text = repr(x)  # Python's shortest round-trip digits: 1.5e-07, 1e+21, 0.001
    if "e" not in text:
        return text
    mantissa, exponent = text.split("e")
    if "." not in mantissa:
        mantissa += ".0"
    return f"{mantissa}e{int(exponent)}"

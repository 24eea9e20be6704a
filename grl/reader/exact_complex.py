"""Exact complex numbers: `1+2i`, `1/2-3/4i`, `+i` (R7RS 6.2).

Python's `complex` holds the inexact ones; an exact complex number needs parts that
are exact rationals, so it has this small type of its own. An `ExactComplex`
always has a nonzero imaginary part: `rectangular(re, 0)` is the exact real `re`,
which keeps `(real? 1+0i)` true and every exact real an `int` or a `Fraction`.

Arithmetic with the operators `+ - * / **` and `==` works across the tower:
with an `int`, a `Fraction` or another `ExactComplex` the result is exact (and
normalized); with a `float` or a `complex` it is a Python `complex`. Division by
an exact zero raises ZeroDivisionError, as it does for Fractions.
"""

from __future__ import annotations

import sys
from fractions import Fraction

Rational = int | Fraction

_HASH_MODULUS = 1 << sys.hash_info.width


def _norm(q: Rational) -> Rational:
    return q.numerator if type(q) is Fraction and q.denominator == 1 else q


def rectangular(re: Rational, im: Rational) -> Rational | ExactComplex:
    """The exact number re + im·i: an exact real when `im` is zero."""
    if im == 0:
        return _norm(re)
    return ExactComplex(_norm(re), _norm(im))


def _float(q: Rational) -> float:
    try:
        return float(q)
    except OverflowError:
        return float("inf") if q > 0 else float("-inf")


class ExactComplex:
    """An exact complex number with rational parts `re` and `im` (`im` never 0).

    Make one with `rectangular`, which normalizes; the constructor trusts its caller.
    """

    __slots__ = ("re", "im")

    def __init__(self, re: Rational, im: Rational) -> None:
        self.re = re
        self.im = im

    # --- conversions ----------------------------------------------------------------

    def __complex__(self) -> complex:
        return complex(_float(self.re), _float(self.im))

    def __repr__(self) -> str:
        return f"ExactComplex({self.re!r}, {self.im!r})"

    def __eq__(self, other: object) -> bool:
        if type(other) is ExactComplex:
            return self.re == other.re and self.im == other.im
        if type(other) is complex:
            return self.re == other.real and self.im == other.imag
        t = type(other)
        if t is int or t is Fraction or t is float:
            return False  # the imaginary part is never zero
        return NotImplemented

    def __hash__(self) -> int:
        # Python's rule for complex (hash(re) + sys.hash_info.imag * hash(im), wrapped
        # to a machine word), so that an ExactComplex equal to a complex hashes alike.
        h = (hash(self.re) + sys.hash_info.imag * hash(self.im)) % _HASH_MODULUS
        if h >= _HASH_MODULUS >> 1:
            h -= _HASH_MODULUS
        return -2 if h == -1 else h

    # --- arithmetic -----------------------------------------------------------------

    def _parts(self, other: object) -> tuple[Rational, Rational] | None:
        """`other` as exact parts, or None if it is inexact or not a number."""
        if type(other) is ExactComplex:
            return other.re, other.im
        if type(other) is int or type(other) is Fraction:
            return other, 0
        return None

    def _inexact(self, other: object) -> complex | None:
        t = type(other)
        if t is float or t is complex:
            return complex(self)
        return None

    def __neg__(self) -> ExactComplex:
        return ExactComplex(-self.re, -self.im)

    def __pos__(self) -> ExactComplex:
        return self

    def __add__(self, other: object) -> object:
        p = self._parts(other)
        if p is not None:
            return rectangular(self.re + p[0], self.im + p[1])
        z = self._inexact(other)
        return NotImplemented if z is None else z + other  # type: ignore[operator]

    __radd__ = __add__

    def __sub__(self, other: object) -> object:
        p = self._parts(other)
        if p is not None:
            return rectangular(self.re - p[0], self.im - p[1])
        z = self._inexact(other)
        return NotImplemented if z is None else z - other  # type: ignore[operator]

    def __rsub__(self, other: object) -> object:
        p = self._parts(other)
        if p is not None:
            return rectangular(p[0] - self.re, p[1] - self.im)
        z = self._inexact(other)
        return NotImplemented if z is None else other - z  # type: ignore[operator]

    def __mul__(self, other: object) -> object:
        p = self._parts(other)
        if p is not None:
            c, d = p
            return rectangular(self.re * c - self.im * d, self.re * d + self.im * c)
        z = self._inexact(other)
        return NotImplemented if z is None else z * other  # type: ignore[operator]

    __rmul__ = __mul__

    @staticmethod
    def _divide(a: Rational, b: Rational, c: Rational, d: Rational) -> object:
        """(a + bi) / (c + di), exactly."""
        den = c * c + d * d
        if den == 0:
            raise ZeroDivisionError("exact complex division by zero")
        return rectangular(Fraction(a * c + b * d, den), Fraction(b * c - a * d, den))

    def __truediv__(self, other: object) -> object:
        p = self._parts(other)
        if p is not None:
            return self._divide(self.re, self.im, *p)
        z = self._inexact(other)
        return NotImplemented if z is None else z / other  # type: ignore[operator]

    def __rtruediv__(self, other: object) -> object:
        p = self._parts(other)
        if p is not None:
            return self._divide(p[0], p[1], self.re, self.im)
        z = self._inexact(other)
        return NotImplemented if z is None else other / z  # type: ignore[operator]

    def __pow__(self, power: object) -> object:
        """Exact for an exact integer power (by repeated squaring), else inexact."""
        if type(power) is not int:
            return complex(self) ** complex(power)  # type: ignore[call-overload]
        base: Rational | ExactComplex = self
        if power < 0:
            base, power = 1 / self, -power  # type: ignore[assignment]
        result: object = 1
        while power:
            if power & 1:
                result = result * base  # type: ignore[operator]
            power >>= 1
            if power:
                base = base * base  # type: ignore[assignment]
        return result

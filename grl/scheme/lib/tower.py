"""The number tower of the standard procedures: its types, the argument checks, and the
conversions and exact roots that numbers.py, math_procedures.py and complexes.py share.

The types: int and Fraction (exact reals), float (inexact reals), ExactComplex (exact
complex numbers, grl.reader.exact_complex) and complex (inexact ones); a number is of
one of them exactly (`type(x) is int`, never isinstance, keeps True from passing for 1),
so where a check has passed, isinstance tells them apart as a type test would.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import cast

from grl.reader.exact_complex import ExactComplex
from grl.reader.numbers import Number, Real
from grl.scheme.primitives import wrong_type

REAL_TYPES = frozenset((int, Fraction, float))
COMPLEX_TYPES = frozenset((ExactComplex, complex))
NUMBER_TYPES = REAL_TYPES | COMPLEX_TYPES


def norm(x: int | Fraction) -> int | Fraction:
    """An exact result with an integral Fraction turned into an int."""
    if type(x) is Fraction and x.denominator == 1:
        return x.numerator
    return x


def to_float(x: Fraction | float) -> float:
    """`x` as a float; an exact number too large for a float becomes +/-inf.0."""
    if type(x) is float:
        return x
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


def not_real(proc: str, x: object, position: int | None = None) -> Exception:
    """The error for `x` where a real number is expected."""
    what = "a real number" if type(x) in COMPLEX_TYPES else "a number"
    return wrong_type(proc, what, x, position)


def real(proc: str, x: object, position: int | None = None) -> Real:
    """`x`, which must be a real number."""
    if type(x) is int or type(x) is float or type(x) is Fraction:
        return x
    raise not_real(proc, x, position)


def number(proc: str, x: object, position: int | None = None) -> Number:
    """`x`, which must be a number (complex numbers too)."""
    if type(x) is int or type(x) is float or type(x) is Fraction:
        return x
    if type(x) is complex or type(x) is ExactComplex:
        return x
    raise wrong_type(proc, "a number", x, position)


def check_reals(proc: str, args: tuple[object, ...]) -> bool:
    """Check that every argument is a real number; True if any is inexact."""
    inexact = False
    for i, x in enumerate(args, 1):
        t = type(x)
        if t is float:
            inexact = True
        elif t is not int and t is not Fraction:
            raise not_real(proc, x, i if len(args) > 1 else None)
    return inexact


def check_numbers(proc: str, args: tuple[object, ...]) -> bool | None:
    """Check that every argument is a number. True: all are real and one is inexact;
    False: all are exact reals; None: one is complex. (The tests on real arguments
    are check_reals' own: complex numbers cost the real cases nothing.)"""
    inexact: bool | None = False
    for i, x in enumerate(args, 1):
        t = type(x)
        if t is float:
            if inexact is False:
                inexact = True
        elif t is not int and t is not Fraction:
            if t is not complex and t is not ExactComplex:
                raise wrong_type(proc, "a number", x, i if len(args) > 1 else None)
            inexact = None
    return inexact


def as_real(x: object) -> Real:
    """`x`, whose type the caller has found in REAL_TYPES (one set lookup, where `real`
    makes up to three type tests)."""
    return cast(Real, x)


def as_reals(args: tuple[object, ...]) -> tuple[Real, ...]:
    """`args`, each of which `check_reals` (or `check_numbers`, answering True or False)
    has found to be a real number."""
    return cast(tuple[Real, ...], args)


def as_rationals(args: tuple[object, ...]) -> tuple[int | Fraction, ...]:
    """`args`, each of which `check_numbers` (answering False) has found exact and real."""
    return cast(tuple[int | Fraction, ...], args)


def as_numbers(args: tuple[object, ...]) -> tuple[Number, ...]:
    """`args`, each of which `check_numbers` has found to be a number."""
    return cast(tuple[Number, ...], args)


def inexact_number(x: Number) -> float | complex:
    """A number made inexact: a float, or a complex for a complex number."""
    if type(x) is int or type(x) is float or type(x) is Fraction:
        return to_float(x)
    if type(x) is complex:
        return x
    return complex(x)  # an ExactComplex


def complex_div(a: Number, b: Number) -> Number:
    """a / b where either is complex; by an (exact or inexact) zero, IEEE-style
    infinities and NaNs unless both are exact (the caller has refused that)."""
    if b == 0:
        z = inexact_number(a)
        re, im = (z.real, z.imag) if isinstance(z, complex) else (z, 0.0)
        return complex(float_div(re, 0.0), float_div(im, 0.0))
    return cast(Number, a / b)  # ExactComplex's operators are typed to return object


def float_div(a: float, b: float) -> float:
    """IEEE division: x/0.0 is +/-inf.0 (by the signs), 0/0.0 is +nan.0."""
    try:
        return a / b
    except ZeroDivisionError:
        if a == 0 or math.isnan(a):
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)


def iroot(k: int, n: int) -> int | None:
    """The exact n-th root of k >= 0, or None if it is not an integer."""
    if k < 2:
        return k
    if n > k.bit_length():
        return None
    x = 1 << -(-k.bit_length() // n)  # an upper bound; Newton's method descends from it
    while True:
        y = ((n - 1) * x + k // x ** (n - 1)) // n
        if y >= x:
            break
        x = y
    return x if x**n == k else None


def exact_sqrt(q: int | Fraction) -> int | Fraction | None:
    """The exact square root of a rational q >= 0, or None if it is irrational."""
    q = Fraction(q)
    n, d = iroot(q.numerator, 2), iroot(q.denominator, 2)
    return None if n is None or d is None else norm(Fraction(n, d))


def inexact_sqrt(q: Fraction) -> float:
    """The square root of a rational q >= 0 as a float, also for a q beyond the floats'
    range (which would be 0.0 or inf.0 as a float): then the root of its parts."""
    f = to_float(q)
    if f == 0 or math.isinf(f):
        return float_div(to_float(math.isqrt(q.numerator)), to_float(math.isqrt(q.denominator)))
    return math.sqrt(f)


def integer_value(proc: str, x: object, position: int | None = None) -> int:
    """The exact value of an integer argument (an int or an integral float)."""
    if type(x) is int:
        return x
    if type(x) is float and x.is_integer():
        return int(x)
    raise wrong_type(proc, "an integer", x, position)

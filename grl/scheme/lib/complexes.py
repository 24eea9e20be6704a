"""R7RS complex numbers (6.2.6): their procedures, and the complex side of the
transcendental functions that `math_procedures.py` calls for complex arguments or results.

Branch cuts follow R7RS's definitions in terms of `log` and `sqrt`: the imaginary
part of `(log z)` is in (-pi, pi], `(sqrt z)` has a positive real part or a zero real
part and a non-negative imaginary part, and `asin`, `acos` and `atan` are the
formulas of R7RS 6.2.6 (continuous with quadrant II below -1 and quadrant IV above 1
for `asin` and `acos`). Python's `cmath` follows C99, which lets the sign of a zero
imaginary part choose the side of a cut; here a point on a cut takes R7RS's side
whatever the sign of its zero.
"""

from __future__ import annotations

import cmath
import math
from fractions import Fraction

from grl.reader.exact_complex import ExactComplex, rectangular
from grl.reader.numbers import Number, Real
from grl.reader.numbers import make_polar as _make_polar
from grl.reader.numbers import make_rectangular as _make_rectangular
from grl.scheme.lib.tower import (
    exact_sqrt,
    inexact_number,
    inexact_sqrt,
    number,
    real,
    to_float,
)
from grl.scheme.primitives import fail, primitive


def as_complex(x: Number) -> complex:
    """A number as an inexact complex number."""
    z = inexact_number(x)
    return z if isinstance(z, complex) else complex(z, 0.0)


def _undefined(proc: str, x: object) -> Exception:
    from grl.reader.printer import write_string

    return fail(f"{proc}: undefined for {write_string(x)}")


# --- construction and parts -------------------------------------------------------------


@primitive("make-rectangular", 2)
def make_rectangular(x: object, y: object) -> object:
    return _make_rectangular(real("make-rectangular", x, 1), real("make-rectangular", y, 2))


@primitive("make-polar", 2)
def make_polar(magnitude: object, angle: object) -> object:
    return _make_polar(real("make-polar", magnitude, 1), real("make-polar", angle, 2))


@primitive("real-part", 1)
def real_part(z: object) -> Real:
    return _real_part(number("real-part", z))


def _real_part(z: Number) -> Real:
    # number() gives one of its five types exactly, so isinstance is a type test here
    if isinstance(z, ExactComplex):
        return z.re
    return z.real if isinstance(z, complex) else z


@primitive("imag-part", 1)
def imag_part(z: object) -> Real:
    w = number("imag-part", z)
    if isinstance(w, ExactComplex):
        return w.im
    return w.imag if isinstance(w, complex) else 0


@primitive("magnitude", 1)
def magnitude(z: object) -> object:
    w = number("magnitude", z)
    if isinstance(w, ExactComplex):
        root = exact_sqrt(w.re * w.re + w.im * w.im)
        if root is not None:
            return root
        return math.hypot(to_float(w.re), to_float(w.im))
    if isinstance(w, complex):
        return math.hypot(w.real, w.imag)
    return abs(w)


@primitive("angle", 1)
def angle(z: object) -> Real:
    w = number("angle", z)
    if isinstance(w, (int, Fraction)):
        return 0 if w >= 0 else math.pi
    if isinstance(w, float):
        return math.atan2(0.0, w)
    v = as_complex(w)
    return math.atan2(v.imag, v.real)


# --- roots, exponentials, logarithms ---------------------------------------------------------


def _on_cut(z: complex) -> complex:
    """`z` with a zero imaginary part made +0.0, so that a cut along the real axis
    takes R7RS's side (log -1.0-0.0i is +pi i, as for -1)."""
    return complex(z.real, 0.0) if z.imag == 0 else z


def complex_sqrt(x: Number) -> Number:
    """The principal square root of a complex number or a negative real; exact when
    an exact argument has an exact root (`(sqrt -4)` is +2i, `(sqrt -3-4i)` 1-2i)."""
    # x is one of the number types exactly, so isinstance is a type test here
    if isinstance(x, (int, Fraction)):  # a negative exact real
        root = exact_sqrt(-x)
        if root is not None:
            return rectangular(0, root)
        return complex(0.0, inexact_sqrt(Fraction(-x)))
    if isinstance(x, ExactComplex):
        a, b = x.re, x.im
        m = exact_sqrt(a * a + b * b)
        if m is not None:
            # Fraction(n, 2), not n / 2: a float there loses the exactness of large parts
            re, im = exact_sqrt(Fraction(m + a, 2)), exact_sqrt(Fraction(m - a, 2))
            if re is not None and im is not None:
                return rectangular(re, im if b > 0 else -im)
    return cmath.sqrt(_on_cut(as_complex(x)))


def complex_log(x: Number) -> complex:
    """The natural logarithm of a complex number or a negative real."""
    z = as_complex(x)
    if z == 0:
        return complex(-math.inf, math.atan2(z.imag, z.real))
    return cmath.log(_on_cut(z))


def complex_exp(x: Number) -> complex:
    z = as_complex(x)
    try:
        return cmath.exp(z)
    except OverflowError:  # e^re beyond the floats: infinite parts, by the angle's signs
        c, s = math.cos(z.imag), math.sin(z.imag)
        return complex(
            math.copysign(math.inf, c) if c else 0.0, math.copysign(math.inf, s) if s else 0.0
        )


def complex_expt(base: Number, power: Number) -> object:
    """base^power when either is complex or the result is (a negative base to a
    non-integral power): exact for an exact complex base and an exact integer power,
    and for an exact negative base to a power n/2 whose root is exact."""
    if type(power) is int:
        if base == 0 and power < 0:
            raise fail("expt: division by zero")
        return base**power
    if base == 0:  # R7RS: 0^0 is 1, 0^z is 0 when z's real part is positive
        exact = type(base) is not complex and type(power) is not complex
        if power == 0 or _real_part(power) > 0:
            value = 1 if power == 0 else 0
            return value if exact and type(base) is not float else float(value)
        from grl.reader.printer import write_string

        raise fail(f"expt: 0 to the power {write_string(power)} is undefined")
    if type(power) is Fraction and power.denominator == 2 and type(base) is not complex:
        root = complex_sqrt(base) if type(base) is not float else None
        if type(root) is ExactComplex:
            return root**power.numerator
    return complex_exp(as_complex(power) * complex_log(base))


# --- trigonometry -------------------------------------------------------------------------


def complex_sin(x: Number) -> complex:
    return cmath.sin(as_complex(x))


def complex_cos(x: Number) -> complex:
    return cmath.cos(as_complex(x))


def complex_tan(x: Number) -> complex:
    return cmath.tan(as_complex(x))


def _real_axis_side(z: complex) -> complex:
    # asin and acos cut the real axis beyond -1 and 1: R7RS's formulas make the
    # point below -1 continuous with quadrant II and the point above 1 with IV
    if z.imag == 0:
        return complex(z.real, -0.0 if z.real > 1 else 0.0)
    return z


def complex_asin(x: Number) -> complex:
    return cmath.asin(_real_axis_side(as_complex(x)))


def complex_acos(x: Number) -> complex:
    return cmath.acos(_real_axis_side(as_complex(x)))


def complex_atan(x: Number) -> complex:
    z = as_complex(x)
    if z.real == 0 and abs(z.imag) > 1:  # the cut along the imaginary axis
        z = complex(0.0 if z.imag > 0 else -0.0, z.imag)
    try:
        return cmath.atan(z)
    except ValueError:  # +i and -i, where log(1 +- iz) is log 0
        raise _undefined("atan", x) from None

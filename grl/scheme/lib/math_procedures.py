"""R7RS numbers (6.2), continued: integer division, rounding, roots and powers,
exponentials and trigonometry. Helpers and the exactness rules are in `numbers.py`;
complex arguments, and real ones whose result is complex (`(sqrt -4)` is exactly
+2i, `(log -1)` is 0.0+3.141592653589793i), go to `complexes.py`.

Run-time values are real (SPEC §5): the `compute` that generated step functions call
for `sqrt`, `log`, `expt`, `asin` and `acos` (see `_real_at_run_time`) refuses a
complex result with a clear error instead of letting it into the signal network.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction

from grl.reader.numbers import Number
from grl.scheme.lib import complexes
from grl.scheme.lib.args import exact_nonneg
from grl.scheme.lib.tower import (
    COMPLEX_TYPES,
    REAL_TYPES,
    as_real,
    as_reals,
    complex_div,
    exact_sqrt,
    float_div,
    inexact_number,
    inexact_sqrt,
    integer_value,
    iroot,
    norm,
    number,
    real,
    to_float,
)
from grl.scheme.primitives import Lifting, fail, primitive, runtime_primitive, wrong_type

_MAX_EXACT_BITS = 1 << 26  # refuse to build exact powers larger than this (8 MB)


def _values(*xs: object) -> object:
    from grl.scheme.values import values

    return values(*xs)


def _real_at_run_time(prim: Lifting) -> None:
    """Make the run-time `compute` of `prim` refuse complex results (SPEC §5)."""
    compute = prim.compute
    name = prim.scheme_name

    def real_valued(*args: object) -> object:
        result = compute(*args)
        if type(result) in COMPLEX_TYPES:
            from grl.reader.printer import write_string

            shown = " ".join(write_string(a) for a in args)
            raise fail(
                f"{name}: ({name} {shown}) is the complex number "
                f"{write_string(result)}, and run-time values are real numbers"
            )
        return result

    real_valued.__name__ = f"{compute.__name__}_real"
    prim.compute = real_valued


# --- integer division -------------------------------------------------------------------


def _operands(proc: str, a: object, b: object) -> tuple[int, int, bool]:
    """Both integer operands exactly, and whether the result is inexact."""
    inexact = type(a) is float or type(b) is float
    n = integer_value(proc, a, 1)
    d = integer_value(proc, b, 2)
    if d == 0:
        raise fail(f"{proc}: division by zero")
    return n, d, inexact


def _result(x: int, inexact: bool) -> int | float:
    return to_float(x) if inexact else x


def _floor_div(proc: str, a: object, b: object) -> tuple[int | float, int | float]:
    n, d, inexact = _operands(proc, a, b)
    q, r = divmod(n, d)  # Python's // and % already floor
    return _result(q, inexact), _result(r, inexact)


def _truncate_div(proc: str, a: object, b: object) -> tuple[int | float, int | float]:
    n, d, inexact = _operands(proc, a, b)
    q = n // d
    if q < 0 and q * d != n:  # floor went one below truncation
        q += 1
    return _result(q, inexact), _result(n - q * d, inexact)


@primitive("floor/", 2)
def floor_slash(a: object, b: object) -> object:
    return _values(*_floor_div("floor/", a, b))


@primitive("floor-quotient", 2)
def floor_quotient(a: object, b: object) -> int | float:
    return _floor_div("floor-quotient", a, b)[0]


@primitive("floor-remainder", 2)
def floor_remainder(a: object, b: object) -> int | float:
    return _floor_div("floor-remainder", a, b)[1]


@runtime_primitive("modulo", 2)
def modulo(a: object, b: object) -> int | float:
    return _floor_div("modulo", a, b)[1]


@primitive("truncate/", 2)
def truncate_slash(a: object, b: object) -> object:
    return _values(*_truncate_div("truncate/", a, b))


@primitive("truncate-quotient", 2)
def truncate_quotient(a: object, b: object) -> int | float:
    return _truncate_div("truncate-quotient", a, b)[0]


@primitive("truncate-remainder", 2)
def truncate_remainder(a: object, b: object) -> int | float:
    return _truncate_div("truncate-remainder", a, b)[1]


@runtime_primitive("quotient", 2)
def quotient(a: object, b: object) -> int | float:
    return _truncate_div("quotient", a, b)[0]


@runtime_primitive("remainder", 2)
def remainder(a: object, b: object) -> int | float:
    return _truncate_div("remainder", a, b)[1]


def _integers(proc: str, args: tuple[object, ...]) -> tuple[list[int], bool]:
    ints = [integer_value(proc, x, i if len(args) > 1 else None) for i, x in enumerate(args, 1)]
    return ints, any(type(x) is float for x in args)


@primitive("gcd", 0, None)
def gcd(*args: object) -> int | float:
    ints, inexact = _integers("gcd", args)
    return _result(math.gcd(*ints), inexact)


@primitive("lcm", 0, None)
def lcm(*args: object) -> int | float:
    ints, inexact = _integers("lcm", args)
    return _result(math.lcm(*ints), inexact)


def _rational(proc: str, x: object) -> tuple[Fraction, bool]:
    if type(x) is int or type(x) is Fraction:
        return Fraction(x), False
    if type(x) is float and math.isfinite(x):
        return Fraction(x), True
    raise wrong_type(proc, "a rational number", x)


@primitive("numerator", 1)
def numerator(x: object) -> int | float:
    q, inexact = _rational("numerator", x)
    return _result(q.numerator, inexact)


@primitive("denominator", 1)
def denominator(x: object) -> int | float:
    q, inexact = _rational("denominator", x)
    return _result(q.denominator, inexact)


# --- rounding ---------------------------------------------------------------------------


def _rounding(proc: str, to_int: Callable[[Fraction | float], int]) -> Lifting:
    def rounded(x: object) -> object:
        if type(x) is int:
            return x
        if type(x) is Fraction:
            return to_int(x)  # exact stays exact
        if type(x) is float:
            if not math.isfinite(x):
                return x
            y = float(to_int(x))
            return y if y != 0 else math.copysign(0.0, x)
        raise wrong_type(proc, "a real number" if type(x) in COMPLEX_TYPES else "a number", x)

    rounded.__name__ = f"num_{proc}"
    return runtime_primitive(proc, 1)(rounded)


num_floor = _rounding("floor", math.floor)
num_ceiling = _rounding("ceiling", math.ceil)
num_truncate = _rounding("truncate", math.trunc)
num_round = _rounding("round", round)  # Python's round is round-half-to-even, as R7RS asks


@primitive("rationalize", 2)
def rationalize(x: object, y: object) -> object:
    """The simplest rational within `y` of `x`."""
    rx, ry = real("rationalize", x, 1), real("rationalize", y, 2)
    if type(rx) is float or type(ry) is float:
        fx, fy = to_float(rx), to_float(ry)
        if math.isnan(fx) or math.isnan(fy):
            return math.nan
        if math.isinf(fy):
            return math.nan if math.isinf(fx) else 0.0
        if math.isinf(fx):
            return fx
        return to_float(
            _simplest(Fraction(fx) - abs(Fraction(fy)), Fraction(fx) + abs(Fraction(fy)))
        )
    qx, qy = Fraction(rx), abs(Fraction(ry))  # exact: neither is a float
    return norm(_simplest(qx - qy, qx + qy))


def _simplest(lo: Fraction, hi: Fraction) -> Fraction:
    if lo > 0:
        return _simplest_positive(lo, hi)
    if hi < 0:
        return -_simplest_positive(-hi, -lo)
    return Fraction(0)


def _simplest_positive(lo: Fraction, hi: Fraction) -> Fraction:
    # Continued fractions, iteratively: float-sized fractions can have long expansions.
    terms = []
    while True:
        fl = math.floor(lo)
        if fl == lo:
            terms.append(fl)
            break
        if fl < math.floor(hi):
            terms.append(fl + 1)
            break
        terms.append(fl)
        lo, hi = 1 / (hi - fl), 1 / (lo - fl)
    result = Fraction(terms[-1])
    for t in reversed(terms[:-1]):
        result = t + 1 / result
    return result


# --- roots and powers -------------------------------------------------------------------


@runtime_primitive("sqrt", 1)
def sqrt(x: object) -> object:
    """An exact root for exact perfect squares (also of rationals), else inexact."""
    if type(x) is float:
        if x >= 0:
            return math.sqrt(x)
        return math.nan if x != x else complex(0.0, math.sqrt(-x))
    if type(x) is not int and type(x) is not Fraction:
        return complexes.complex_sqrt(number("sqrt", x))
    q = Fraction(x)
    if q < 0:
        return complexes.complex_sqrt(x)  # (sqrt -4) is exactly +2i
    root = exact_sqrt(q)
    if root is not None:
        return root
    return inexact_sqrt(q)


@primitive("exact-integer-sqrt", 1)
def exact_integer_sqrt(k: object) -> object:
    n = exact_nonneg("exact-integer-sqrt", k)
    s = math.isqrt(n)
    return _values(s, n - s * s)


def _exact_expt(base: int | Fraction, power: int | Fraction) -> object:
    # both exactly int or Fraction (expt tested their types), so isinstance is a type test
    if isinstance(power, Fraction):
        if base == 0:
            return 0
        if base < 0:
            return complexes.complex_expt(base, power)
        q = Fraction(base)
        n = iroot(q.numerator, power.denominator)
        d = iroot(q.denominator, power.denominator)
        if n is None or d is None:
            return None  # not exact: the caller computes a float
        base, exponent = norm(Fraction(n, d)), power.numerator
    else:
        exponent = power
    if base == 0 and exponent < 0:
        raise fail("expt: division by zero")
    q = Fraction(base)
    size = max(q.numerator.bit_length(), q.denominator.bit_length())
    if abs(q) != 1 and abs(exponent) * size > _MAX_EXACT_BITS:
        raise fail(f"expt: the exact result would be too large ({abs(exponent) * size} bits)")
    return norm(q**exponent) if exponent < 0 or type(base) is Fraction else base**exponent


@runtime_primitive("expt", 2)
def expt(base: object, power: object) -> object:
    # real arguments first, with the one type test real() made: complex numbers must
    # not slow the common case
    if type(base) not in REAL_TYPES or type(power) not in REAL_TYPES:
        return complexes.complex_expt(number("expt", base, 1), number("expt", power, 2))
    rb, rp = as_reals((base, power))
    if not isinstance(rb, float) and not isinstance(rp, float):  # type tests: exact types
        result = _exact_expt(rb, rp)
        if result is not None:
            return result
    b, p = to_float(rb), to_float(rp)
    if b < 0 and math.isfinite(p) and not p.is_integer():
        return complexes.complex_expt(b, p)
    try:
        return math.pow(b, p)
    except ValueError:  # 0.0 to a negative power
        return float_div(1.0, math.pow(b, -p))
    except OverflowError:
        odd = p.is_integer() and int(p) % 2 == 1
        return -math.inf if b < 0 and odd else math.inf


# --- exponentials and trigonometry ------------------------------------------------------


@runtime_primitive("exp", 1)
def exp(x: object) -> float | complex:
    if type(x) not in REAL_TYPES:
        return complexes.complex_exp(number("exp", x))
    try:
        return math.exp(to_float(as_real(x)))
    except OverflowError:
        return math.inf


def _log(x: object, position: int | None = None) -> float | complex:
    if type(x) not in REAL_TYPES:
        return complexes.complex_log(number("log", x, position))
    r = as_real(x)
    if r < 0:
        return complexes.complex_log(r)
    if r == 0:
        return -math.inf
    if type(r) is Fraction:  # tiny or huge rationals would not survive float()
        return math.log(r.numerator) - math.log(r.denominator)
    return math.log(r)  # ints of any size are fine


@runtime_primitive("log", 1, 2)
def log(x: object, base: object = None) -> float | complex:
    if base is None:
        return _log(x)
    if type(x) not in REAL_TYPES or type(base) not in REAL_TYPES:
        return inexact_number(complex_div(_log(x, 1), _log(base, 2)))
    r = as_real(x)
    if type(r) is not Fraction and r > 0 and base in (2, 10):  # exact for powers of 2, 10
        return math.log2(r) if base == 2 else math.log10(r)
    lx, lb = _log(r, 1), _log(base, 2)
    if isinstance(lx, complex) or isinstance(lb, complex):
        return inexact_number(complex_div(lx, lb))
    return float_div(lx, lb)


def _periodic(proc: str, f: Callable[[float], float], cf: Callable[[Number], complex]) -> Lifting:
    def fn(x: object) -> float | complex:
        if type(x) not in REAL_TYPES:
            return cf(number(proc, x))
        v = to_float(as_real(x))
        return f(v) if math.isfinite(v) else math.nan

    fn.__name__ = f"num_{proc}"
    return runtime_primitive(proc, 1)(fn)


num_sin = _periodic("sin", math.sin, complexes.complex_sin)
num_cos = _periodic("cos", math.cos, complexes.complex_cos)
num_tan = _periodic("tan", math.tan, complexes.complex_tan)


def _inverse(
    proc: str, f: Callable[[float], float], cf: Callable[[Number], float | complex]
) -> Lifting:
    def fn(x: object) -> float | complex:
        if type(x) not in REAL_TYPES:
            return cf(number(proc, x))
        v = to_float(as_real(x))
        if abs(v) > 1:
            return cf(v)
        return f(v)

    fn.__name__ = f"num_{proc}"
    return runtime_primitive(proc, 1)(fn)


num_asin = _inverse("asin", math.asin, complexes.complex_asin)
num_acos = _inverse("acos", math.acos, complexes.complex_acos)


@runtime_primitive("atan", 1, 2)
def atan(y: object, x: object = None) -> float | complex:
    if x is None:
        if type(y) not in REAL_TYPES:
            return complexes.complex_atan(number("atan", y))
        return math.atan(to_float(as_real(y)))
    return math.atan2(to_float(real("atan", y, 1)), to_float(real("atan", x, 2)))


for _prim in (sqrt, log, expt, num_asin, num_acos):
    _real_at_run_time(_prim)

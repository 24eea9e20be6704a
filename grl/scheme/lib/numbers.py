"""R7RS numbers (6.2): predicates, arithmetic, comparison, conversion.

The tower (int, Fraction, float, ExactComplex, complex) and the argument checks are in
`tower.py`. Exact results are normalized: a Fraction whose denominator is 1 becomes an int, an
exact complex number whose imaginary part is 0 becomes a real. Any inexact argument
makes the result inexact (contagion). Booleans are not numbers, and `type(x) is int`
(never isinstance) keeps True from passing for 1.

Every arithmetic procedure first tries two ints, then two or more reals; complex
numbers are only looked for on the slow path, so they cost the fast ones nothing.
Integer division, rounding and the transcendental functions are in `math_procedures.py`,
the complex procedures (`make-rectangular`, `magnitude` ...) in `complexes.py`.
"""

from __future__ import annotations

import functools
import itertools
import math
import operator
from collections.abc import Callable, Iterable
from fractions import Fraction

from grl.reader.datum import MString
from grl.reader.exact_complex import ExactComplex, rectangular
from grl.reader.numbers import Number, Real
from grl.scheme.lib.args import string_arg
from grl.scheme.lib.tower import (
    NUMBER_TYPES,
    REAL_TYPES,
    as_numbers,
    as_rationals,
    as_reals,
    check_numbers,
    check_reals,
    complex_div,
    float_div,
    inexact_number,
    integer_value,
    norm,
    number,
    real,
)
from grl.scheme.lib.tower import (
    to_float as to_float,  # re-exported: grl/compiler/support.py imports it from here
)
from grl.scheme.primitives import fail, primitive, runtime_primitive, wrong_type

_EXACT_TYPES = frozenset((int, Fraction, ExactComplex))
_MISSING = object()  # marks an absent optional argument


# --- predicates -----------------------------------------------------------------------


@primitive("number?", 1)
def is_number(x: object) -> bool:
    return type(x) in NUMBER_TYPES


@primitive("complex?", 1)
def is_complex(x: object) -> bool:
    return type(x) in NUMBER_TYPES  # every number is a complex number


@primitive("real?", 1)
def is_real(x: object) -> bool:
    return type(x) in REAL_TYPES


@primitive("rational?", 1)
def is_rational(x: object) -> bool:
    return type(x) is int or type(x) is Fraction or (type(x) is float and math.isfinite(x))


@primitive("integer?", 1)
def is_integer(x: object) -> bool:
    return type(x) is int or (type(x) is float and x.is_integer())


@primitive("exact-integer?", 1)
def is_exact_integer(x: object) -> bool:
    return type(x) is int


@primitive("exact?", 1)
def is_exact(x: object) -> bool:
    t = type(number("exact?", x))
    return t is not float and t is not complex


@primitive("inexact?", 1)
def is_inexact(x: object) -> bool:
    t = type(number("inexact?", x))
    return t is float or t is complex


@primitive("finite?", 1)
def is_finite(x: object) -> bool:
    z = number("finite?", x)
    if type(z) is complex:
        return math.isfinite(z.real) and math.isfinite(z.imag)
    return type(z) is not float or math.isfinite(z)


@primitive("infinite?", 1)
def is_infinite(x: object) -> bool:
    z = number("infinite?", x)
    if type(z) is complex:
        return math.isinf(z.real) or math.isinf(z.imag)
    return type(z) is float and math.isinf(z)


@primitive("nan?", 1)
def is_nan(x: object) -> bool:
    z = number("nan?", x)
    if type(z) is complex:
        return math.isnan(z.real) or math.isnan(z.imag)
    return type(z) is float and math.isnan(z)


@runtime_primitive("zero?", 1, checks_first=True)
def is_zero(x: object) -> bool:
    return number("zero?", x) == 0


@runtime_primitive("positive?", 1, checks_first=True)
def is_positive(x: object) -> bool:
    return real("positive?", x) > 0


@runtime_primitive("negative?", 1, checks_first=True)
def is_negative(x: object) -> bool:
    return real("negative?", x) < 0


@runtime_primitive("odd?", 1)
def is_odd(x: object) -> bool:
    return integer_value("odd?", x) % 2 == 1


@runtime_primitive("even?", 1)
def is_even(x: object) -> bool:
    return integer_value("even?", x) % 2 == 0


# --- comparison -------------------------------------------------------------------------


def _compare(proc: str, op: Callable[[Real, Real], bool], args: tuple[object, ...]) -> bool:
    check_reals(proc, args)
    # All arguments are checked first, so (< 2 1 'a) is an error, not #f.
    return all(op(a, b) for a, b in itertools.pairwise(as_reals(args)))


# Written out one by one (not made by a factory around `operator.lt`) so that the
# fast path for two small ints is one comparison, with no extra call: `(< n 2)` is
# in every loop.


@runtime_primitive("=", 1, None, checks_first=True)
def num_eq(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a == b
    args = (a,) if b is _MISSING else (a, b, *rest)
    check_numbers("=", args)  # complex numbers too
    return all(x == y for x, y in itertools.pairwise(args))


@runtime_primitive("<", 1, None, checks_first=True)
def num_lt(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a < b
    return _compare("<", operator.lt, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive(">", 1, None, checks_first=True)
def num_gt(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a > b
    return _compare(">", operator.gt, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive("<=", 1, None, checks_first=True)
def num_le(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a <= b
    return _compare("<=", operator.le, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive(">=", 1, None, checks_first=True)
def num_ge(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a >= b
    return _compare(">=", operator.ge, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive("max", 1, None, checks_first=True)
def num_max(*args: object) -> object:
    return _extreme("max", max, args)


@runtime_primitive("min", 1, None, checks_first=True)
def num_min(*args: object) -> object:
    return _extreme("min", min, args)


def _extreme(proc: str, pick: Callable[[Iterable[Real]], Real], args: tuple[object, ...]) -> Real:
    inexact = check_reals(proc, args)
    reals = as_reals(args)
    if inexact:
        floats = [to_float(x) for x in reals]
        if any(math.isnan(x) for x in floats):
            return math.nan
        return pick(floats)
    return pick(reals)


@runtime_primitive("clamp", 3, checks_first=True)
def clamp(x: object, lo: object, hi: object) -> object:
    """(clamp x lo hi) is (min (max x lo) hi), with the same inexact contagion."""
    check_reals("clamp", (x, lo, hi))
    return _extreme("clamp", min, (_extreme("clamp", max, (x, lo)), hi))


# --- arithmetic -------------------------------------------------------------------------


@runtime_primitive("+", 0, None, checks_first=True)
def add(a: object = 0, b: object = 0, *rest: object) -> object:
    if type(a) is int and type(b) is int and not rest:
        return a + b
    args = (a, b, *rest)
    inexact = check_numbers("+", args)
    if inexact:
        total = 0.0
        for x in as_reals(args):
            total += to_float(x)
        return total
    if inexact is False:
        return norm(sum(as_rationals(args)))
    return functools.reduce(operator.add, as_numbers(args))


@runtime_primitive("*", 0, None, checks_first=True)
def mul(a: object = 1, b: object = 1, *rest: object) -> object:
    if type(a) is int and type(b) is int and not rest:
        return a * b
    args = (a, b, *rest)
    inexact = check_numbers("*", args)
    if inexact:
        product = 1.0
        for x in as_reals(args):
            product *= to_float(x)
        return product
    if inexact is False:
        return norm(math.prod(as_rationals(args)))
    return functools.reduce(operator.mul, as_numbers(args))


@runtime_primitive("-", 1, None, checks_first=True)
def sub(a: object, b: object = _MISSING, *rest: object) -> object:
    if type(a) is int and type(b) is int and not rest:
        return a - b
    if b is _MISSING:
        return -number("-", a)
    args = (a, b, *rest)
    inexact = check_numbers("-", args)
    if inexact:
        reals = as_reals(args)
        difference = to_float(reals[0])
        for x in reals[1:]:
            difference -= to_float(x)
        return difference
    if inexact is None:
        return functools.reduce(operator.sub, as_numbers(args))
    rationals = as_rationals(args)
    acc = rationals[0]
    for q in rationals[1:]:
        acc = acc - q
    return norm(acc)


@runtime_primitive("/", 1, None, checks_first=True)
def div(a: object, b: object = _MISSING, *rest: object) -> object:
    args = (1, a) if b is _MISSING else (a, b, *rest)
    inexact = check_numbers("/", args if b is not _MISSING else (a,))
    if inexact:
        reals = as_reals(args)
        quotient = to_float(reals[0])
        for x in reals[1:]:
            quotient = float_div(quotient, to_float(x))
        return quotient
    if inexact is None:
        return _complex_quotient(as_numbers(args))
    rationals = as_rationals(args)
    acc = Fraction(rationals[0])
    for q in rationals[1:]:
        if q == 0:
            raise fail("/: division by zero")
        acc /= q
    return norm(acc)


def _complex_quotient(args: tuple[Number, ...]) -> object:
    acc = args[0]
    for x in args[1:]:
        if type(x) is int and x == 0 and type(acc) in _EXACT_TYPES:
            raise fail("/: division by zero")
        acc = complex_div(acc, x)
    return acc


@runtime_primitive("abs", 1, checks_first=True)
def num_abs(x: object) -> object:
    return abs(real("abs", x))  # R7RS: for complex numbers, see magnitude


@runtime_primitive("square", 1, checks_first=True)
def square(x: object) -> object:
    z = number("square", x)
    return z * z  # a non-integral rational's square is not integral


# --- conversion -------------------------------------------------------------------------


def _exact(proc: str, x: object) -> int | Fraction | ExactComplex:
    z = number(proc, x)  # one of the five types exactly, so isinstance is a type test
    if isinstance(z, float):
        return _exact_real(proc, z)
    if isinstance(z, complex):
        return rectangular(_exact_real(proc, z.real), _exact_real(proc, z.imag))
    return z


def _exact_real(proc: str, x: float) -> int | Fraction:
    if not math.isfinite(x):
        from grl.reader.printer import write_string

        raise fail(f"{proc}: {write_string(x)} has no exact representation")
    return norm(Fraction(x))


@runtime_primitive("exact", 1)
def exact(x: object) -> object:
    return _exact("exact", x)


@runtime_primitive("inexact", 1)
def inexact(x: object) -> float | complex:
    return inexact_number(number("inexact", x))


@primitive("inexact->exact", 1)
def inexact_to_exact(x: object) -> object:
    return _exact("inexact->exact", x)


@primitive("exact->inexact", 1)
def exact_to_inexact(x: object) -> float | complex:
    return inexact_number(number("exact->inexact", x))


_RADIXES = (2, 8, 10, 16)


def _radix(proc: str, radix: object) -> int:
    if type(radix) is not int or radix not in _RADIXES:
        raise wrong_type(proc, "a radix of 2, 8, 10 or 16", radix, 2)
    return radix


@primitive("number->string", 1, 2)
def number_to_string(x: object, radix: object = 10) -> MString:
    from grl.reader.numbers import format_number

    x = number("number->string", x, 1)
    r = _radix("number->string", radix)
    if r != 10 and (type(x) is float or type(x) is complex):
        raise fail(f"number->string: an inexact number can only be written in radix 10, not {r}", x)
    return MString(format_number(x, r))


@primitive("string->number", 1, 2)
def string_to_number(s: object, radix: object = 10) -> object:
    from grl.reader.numbers import parse_number

    text = string_arg("string->number", s, 1).s
    result = parse_number(text, _radix("string->number", radix))
    return False if result is None else result

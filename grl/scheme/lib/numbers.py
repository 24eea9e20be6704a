"""R7RS numbers (6.2) without complex numbers: predicates, arithmetic, comparison.

The tower is int and Fraction (exact) and float (inexact). Exact results are
normalized: a Fraction whose denominator is 1 becomes an int. Any float among the
arguments makes the result a float (inexact contagion). Booleans are not numbers,
and `type(x) is int` (never isinstance) keeps True from passing for 1.

Integer division, rounding and the transcendental functions are in `numeric.py`.
"""

from __future__ import annotations

import itertools
import math
import operator
from collections.abc import Callable
from fractions import Fraction

from grl.reader.datum import MString
from grl.scheme.lib.args import string_arg
from grl.scheme.primitives import fail, primitive, runtime_primitive, wrong_type

REAL_TYPES = frozenset((int, Fraction, float))
_MISSING = object()  # marks an absent optional argument


# --- helpers shared with numeric.py ------------------------------------------------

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


def real(proc: str, x: object, position: int | None = None) -> int | Fraction | float:
    """`x`, which must be a (real) number."""
    if type(x) not in REAL_TYPES:
        raise wrong_type(proc, "a number", x, position)
    return x  # type: ignore[return-value]


def check_reals(proc: str, args: tuple) -> bool:
    """Check that every argument is a number; True if any is inexact."""
    inexact = False
    for i, x in enumerate(args, 1):
        t = type(x)
        if t is float:
            inexact = True
        elif t is not int and t is not Fraction:
            raise wrong_type(proc, "a number", x, i if len(args) > 1 else None)
    return inexact


def float_div(a: float, b: float) -> float:
    """IEEE division: x/0.0 is +/-inf.0 (by the signs), 0/0.0 is +nan.0."""
    try:
        return a / b
    except ZeroDivisionError:
        if a == 0 or math.isnan(a):
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)


# --- predicates -----------------------------------------------------------------------

@primitive("number?", 1)
def is_number(x: object) -> bool:
    return type(x) in REAL_TYPES


@primitive("complex?", 1)
def is_complex(x: object) -> bool:
    return type(x) in REAL_TYPES  # no complex numbers: every number is real


@primitive("real?", 1)
def is_real(x: object) -> bool:
    return type(x) in REAL_TYPES


@primitive("rational?", 1)
def is_rational(x: object) -> bool:
    t = type(x)
    return t is int or t is Fraction or (t is float and math.isfinite(x))


@primitive("integer?", 1)
def is_integer(x: object) -> bool:
    t = type(x)
    return t is int or (t is float and x.is_integer())


@primitive("exact-integer?", 1)
def is_exact_integer(x: object) -> bool:
    return type(x) is int


@primitive("exact?", 1)
def is_exact(x: object) -> bool:
    return type(real("exact?", x)) is not float


@primitive("inexact?", 1)
def is_inexact(x: object) -> bool:
    return type(real("inexact?", x)) is float


@primitive("finite?", 1)
def is_finite(x: object) -> bool:
    x = real("finite?", x)
    return type(x) is not float or math.isfinite(x)


@primitive("infinite?", 1)
def is_infinite(x: object) -> bool:
    x = real("infinite?", x)
    return type(x) is float and math.isinf(x)


@primitive("nan?", 1)
def is_nan(x: object) -> bool:
    x = real("nan?", x)
    return type(x) is float and math.isnan(x)


@runtime_primitive("zero?", 1)
def is_zero(x: object) -> bool:
    return real("zero?", x) == 0


@runtime_primitive("positive?", 1)
def is_positive(x: object) -> bool:
    return real("positive?", x) > 0


@runtime_primitive("negative?", 1)
def is_negative(x: object) -> bool:
    return real("negative?", x) < 0


def integer_value(proc: str, x: object, position: int | None = None) -> int:
    """The exact value of an integer argument (an int or an integral float)."""
    t = type(x)
    if t is int:
        return x  # type: ignore[return-value]
    if t is float and x.is_integer():  # type: ignore[union-attr]
        return int(x)  # type: ignore[arg-type]
    raise wrong_type(proc, "an integer", x, position)


@runtime_primitive("odd?", 1)
def is_odd(x: object) -> bool:
    return integer_value("odd?", x) % 2 == 1


@runtime_primitive("even?", 1)
def is_even(x: object) -> bool:
    return integer_value("even?", x) % 2 == 0


# --- comparison -------------------------------------------------------------------------

def _compare(proc: str, op: Callable[[object, object], bool], args: tuple) -> bool:
    check_reals(proc, args)
    # All arguments are checked first, so (< 2 1 'a) is an error, not #f.
    return all(op(a, b) for a, b in itertools.pairwise(args))


# Written out one by one (not made by a factory around `operator.lt`) so that the
# fast path for two small ints is one comparison, with no extra call: `(< n 2)` is
# in every loop.

@runtime_primitive("=", 1, None)
def num_eq(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a == b
    return _compare("=", operator.eq, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive("<", 1, None)
def num_lt(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a < b  # type: ignore[operator]
    return _compare("<", operator.lt, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive(">", 1, None)
def num_gt(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a > b  # type: ignore[operator]
    return _compare(">", operator.gt, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive("<=", 1, None)
def num_le(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a <= b  # type: ignore[operator]
    return _compare("<=", operator.le, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive(">=", 1, None)
def num_ge(a: object, b: object = _MISSING, *rest: object) -> bool:
    if type(a) is int and type(b) is int and not rest:
        return a >= b  # type: ignore[operator]
    return _compare(">=", operator.ge, (a,) if b is _MISSING else (a, b, *rest))


@runtime_primitive("max", 1, None)
def num_max(*args: object) -> object:
    return _extreme("max", max, args)


@runtime_primitive("min", 1, None)
def num_min(*args: object) -> object:
    return _extreme("min", min, args)


def _extreme(proc: str, pick: Callable, args: tuple) -> object:
    if check_reals(proc, args):
        floats = [to_float(x) for x in args]
        if any(math.isnan(x) for x in floats):
            return math.nan
        return pick(floats)
    return pick(args)


@runtime_primitive("clamp", 3)
def clamp(x: object, lo: object, hi: object) -> object:
    """(clamp x lo hi) is (min (max x lo) hi), with the same inexact contagion."""
    check_reals("clamp", (x, lo, hi))
    return _extreme("clamp", min, (_extreme("clamp", max, (x, lo)), hi))


# --- arithmetic -------------------------------------------------------------------------

@runtime_primitive("+", 0, None)
def add(a: object = 0, b: object = 0, *rest: object) -> object:
    if type(a) is int and type(b) is int and not rest:
        return a + b  # type: ignore[operator]
    args = (a, b, *rest)
    if check_reals("+", args):
        total = 0.0
        for x in args:
            total += to_float(x)
        return total
    return norm(sum(args))  # type: ignore[arg-type]


@runtime_primitive("*", 0, None)
def mul(a: object = 1, b: object = 1, *rest: object) -> object:
    if type(a) is int and type(b) is int and not rest:
        return a * b  # type: ignore[operator]
    args = (a, b, *rest)
    if check_reals("*", args):
        product = 1.0
        for x in args:
            product *= to_float(x)
        return product
    return norm(math.prod(args))  # type: ignore[arg-type]


@runtime_primitive("-", 1, None)
def sub(a: object, b: object = _MISSING, *rest: object) -> object:
    if type(a) is int and type(b) is int and not rest:
        return a - b  # type: ignore[operator]
    if b is _MISSING:
        return -real("-", a)
    args = (a, b, *rest)
    if check_reals("-", args):
        acc = to_float(a)  # type: ignore[arg-type]
        for x in args[1:]:
            acc -= to_float(x)
        return acc
    acc = a
    for x in args[1:]:
        acc = acc - x  # type: ignore[operator]
    return norm(acc)  # type: ignore[arg-type]


@runtime_primitive("/", 1, None)
def div(a: object, b: object = _MISSING, *rest: object) -> object:
    args = (1, a) if b is _MISSING else (a, b, *rest)
    if check_reals("/", args if b is not _MISSING else (a,)):
        acc = to_float(args[0])
        for x in args[1:]:
            acc = float_div(acc, to_float(x))
        return acc
    acc = Fraction(args[0])
    for x in args[1:]:
        if x == 0:
            raise fail("/: division by zero")
        acc /= x
    return norm(acc)


@runtime_primitive("abs", 1)
def num_abs(x: object) -> object:
    return abs(real("abs", x))


@runtime_primitive("square", 1)
def square(x: object) -> object:
    x = real("square", x)
    return x * x  # the square of a non-integral rational is never integral


# --- conversion -------------------------------------------------------------------------

def _exact(proc: str, x: object) -> int | Fraction:
    x = real(proc, x)
    if type(x) is not float:
        return x  # type: ignore[return-value]
    if not math.isfinite(x):
        from grl.reader.printer import write_string

        raise fail(f"{proc}: {write_string(x)} has no exact representation")
    return norm(Fraction(x))


@runtime_primitive("exact", 1)
def exact(x: object) -> int | Fraction:
    return _exact("exact", x)


@runtime_primitive("inexact", 1)
def inexact(x: object) -> float:
    return to_float(real("inexact", x))


@primitive("inexact->exact", 1)
def inexact_to_exact(x: object) -> int | Fraction:
    return _exact("inexact->exact", x)


@primitive("exact->inexact", 1)
def exact_to_inexact(x: object) -> float:
    return to_float(real("exact->inexact", x))


_RADIXES = (2, 8, 10, 16)


def _radix(proc: str, radix: object) -> int:
    if type(radix) is not int or radix not in _RADIXES:
        raise wrong_type(proc, "a radix of 2, 8, 10 or 16", radix, 2)
    return radix


@primitive("number->string", 1, 2)
def number_to_string(x: object, radix: object = 10) -> MString:
    from grl.reader.numbers import format_number

    x = real("number->string", x, 1)
    r = _radix("number->string", radix)
    if r != 10 and type(x) is float:
        raise fail(f"number->string: an inexact number can only be written in radix 10, "
                   f"not {r}", x)
    return MString(format_number(x, r))


@primitive("string->number", 1, 2)
def string_to_number(s: object, radix: object = 10) -> object:
    from grl.reader.numbers import parse_number

    text = string_arg("string->number", s, 1).s
    result = parse_number(text, _radix("string->number", radix))
    return False if result is None else result

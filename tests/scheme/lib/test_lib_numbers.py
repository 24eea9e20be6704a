"""R7RS 6.2 numbers: exactness, the tower, and the errors (complex numbers in detail:
tests/scheme/test_r7rs_6_2_complex_numbers.py)."""

from __future__ import annotations

import math
from fractions import Fraction as Q

import pytest
from scheme_cases import Sy, apply, check, check_error, prim

INF, NAN = math.inf, math.nan

PREDICATES = [
    ("number?", (1,), True),
    ("number?", (Q(1, 2),), True),
    ("number?", (1.5,), True),
    ("number?", (True,), False),
    ("number?", ("1",), False),
    ("complex?", (2,), True),
    ("real?", (NAN,), True),
    ("rational?", (Q(1, 3),), True),
    ("rational?", (INF,), False),
    ("rational?", (0.5,), True),
    ("integer?", (2.0,), True),
    ("integer?", (2.5,), False),
    ("integer?", (Q(4, 3),), False),
    ("integer?", (True,), False),
    ("integer?", (INF,), False),
    ("exact?", (Q(1, 3),), True),
    ("exact?", (1.0,), False),
    ("inexact?", (1.0,), True),
    ("exact-integer?", (5,), True),
    ("exact-integer?", (5.0,), False),
    ("exact-integer?", (False,), False),
    ("finite?", (INF,), False),
    ("finite?", (1,), True),
    ("infinite?", (-INF,), True),
    ("infinite?", (NAN,), False),
    ("nan?", (NAN,), True),
    ("nan?", (1,), False),
    ("zero?", (0,), True),
    ("zero?", (-0.0,), True),
    ("zero?", (1,), False),
    ("positive?", (Q(1, 2),), True),
    ("positive?", (0,), False),
    ("negative?", (-1.5,), True),
    ("odd?", (3,), True),
    ("odd?", (-3,), True),
    ("odd?", (2.0,), False),
    ("even?", (0,), True),
    ("even?", (-4.0,), True),
]

ARITHMETIC = [
    ("+", (), 0),
    ("+", (1, 2), 3),
    ("+", (1, 2, 3, 4), 10),
    ("+", (1, 0.5), 1.5),
    ("+", (Q(1, 2), Q(1, 2)), 1),
    ("+", (Q(1, 3), 1), Q(4, 3)),
    ("+", (5,), 5),
    ("+", (1.5,), 1.5),
    ("*", (), 1),
    ("*", (2, 3), 6),
    ("*", (Q(2, 3), Q(3, 2)), 1),
    ("*", (2, 0.5), 1.0),
    ("*", (4,), 4),
    ("-", (5,), -5),
    ("-", (Q(1, 2),), Q(-1, 2)),
    ("-", (10, 1, 2), 7),
    ("-", (1, 0.5), 0.5),
    ("-", (1, Q(1, 2)), Q(1, 2)),
    ("-", (0.0,), -0.0),
    ("/", (1, 3), Q(1, 3)),
    ("/", (6, 3), 2),
    ("/", (2,), Q(1, 2)),
    ("/", (0.5,), 2.0),
    ("/", (1, 2, 2), Q(1, 4)),
    ("/", (1.0, 0), INF),
    ("/", (-1, 0.0), -INF),
    ("/", (0.0, 0), NAN),
    ("/", (6, 4.0), 1.5),
    ("abs", (-7,), 7),
    ("abs", (Q(-7, 2),), Q(7, 2)),
    ("abs", (-0.5,), 0.5),
    ("square", (Q(1, 2),), Q(1, 4)),
    ("square", (-3,), 9),
    ("square", (1.5,), 2.25),
    ("+", (10**30, 1), 10**30 + 1),
    ("*", (10**20, 10**20), 10**40),
]

COMPARISONS = [
    ("=", (1, 1.0), True),
    ("=", (1, 2), False),
    ("=", (Q(1, 2), 0.5), True),
    ("=", (1, 1, 1), True),
    ("=", (1, 1, 2), False),
    ("=", (NAN, NAN), False),
    ("=", (5,), True),
    ("<", (1, 2), True),
    ("<", (1, 2, 3), True),
    ("<", (1, 3, 2), False),
    ("<", (Q(1, 3), 0.34), True),
    ("<", (-INF, 10**400), True),
    (">", (3, 2, 1), True),
    (">", (3, 3), False),
    ("<=", (1, 1, 2), True),
    ("<=", (2, 1), False),
    (">=", (2, 2.0, 1), True),
    (">=", (1, 2), False),
    ("<", (NAN, 1), False),
    ("max", (1, 2.0), 2.0),
    ("max", (1, 3, 2), 3),
    ("max", (Q(1, 2), Q(1, 3)), Q(1, 2)),
    ("min", (1, 2.0), 1.0),
    ("min", (3,), 3),
    ("max", (1, NAN), NAN),
    ("clamp", (5, 0, 10), 5),
    ("clamp", (-5, 0, 10), 0),
    ("clamp", (50, 0, 10), 10),
    ("clamp", (5, 0, 2.0), 2.0),
    ("clamp", (Q(1, 2), 0, 1), Q(1, 2)),
]

INTEGER_DIVISION = [
    ("quotient", (7, 2), 3),
    ("quotient", (-7, 2), -3),
    ("quotient", (7, -2), -3),
    ("quotient", (-7, -2), 3),
    ("quotient", (7.0, 2), 3.0),
    ("remainder", (-7, 2), -1),
    ("remainder", (7, -2), 1),
    ("remainder", (6, 3), 0),
    ("modulo", (-7, 2), 1),
    ("modulo", (7, -2), -1),
    ("modulo", (-7.0, 2), 1.0),
    ("modulo", (13, 4), 1),
    ("floor-quotient", (-7, 2), -4),
    ("floor-remainder", (-7, 2), 1),
    ("truncate-quotient", (-7, 2), -3),
    ("truncate-remainder", (-7, -2), -1),
    ("quotient", (10**30 + 1, 10**15), 10**15),
    ("gcd", (), 0),
    ("gcd", (12, 18), 6),
    ("gcd", (-12, 18), 6),
    ("gcd", (4.0, 6), 2.0),
    ("gcd", (0, 5), 5),
    ("lcm", (), 1),
    ("lcm", (4, 6), 12),
    ("lcm", (-4, 6), 12),
    ("lcm", (0, 5), 0),
    ("numerator", (Q(6, 4),), 3),
    ("denominator", (Q(6, 4),), 2),
    ("numerator", (5,), 5),
    ("denominator", (5,), 1),
    ("denominator", (0,), 1),
    ("denominator", (0.5,), 2.0),
    ("numerator", (0.75,), 3.0),
]

ROUNDING = [
    ("floor", (-3.5,), -4.0),
    ("floor", (Q(7, 2),), 3),
    ("floor", (3,), 3),
    ("ceiling", (3.2,), 4.0),
    ("ceiling", (Q(-7, 2),), -3),
    ("truncate", (-2.7,), -2.0),
    ("truncate", (Q(-7, 2),), -3),
    ("round", (2.5,), 2.0),
    ("round", (3.5,), 4.0),
    ("round", (-2.5,), -2.0),
    ("round", (Q(7, 2),), 4),
    ("round", (Q(5, 2),), 2),
    ("round", (7,), 7),
    ("round", (-0.4,), -0.0),
    ("truncate", (-0.5,), -0.0),
    ("floor", (INF,), INF),
    ("round", (NAN,), NAN),
    ("floor", (2.5,), 2.0),
    ("rationalize", (Q(3, 10), Q(1, 10)), Q(1, 3)),
    ("rationalize", (0.3, Q(1, 10)), 1 / 3),
    ("rationalize", (3, 10), 0),
    ("rationalize", (Q(-3, 10), Q(1, 10)), Q(-1, 3)),
    ("rationalize", (5, 0), 5),
]

ROOTS_AND_POWERS = [
    ("sqrt", (16,), 4),
    ("sqrt", (Q(1, 4),), Q(1, 2)),
    ("sqrt", (Q(9, 4),), Q(3, 2)),
    ("sqrt", (0,), 0),
    ("sqrt", (16.0,), 4.0),
    ("sqrt", (2,), math.sqrt(2)),
    ("sqrt", (10**40,), 10**20),
    ("sqrt", (INF,), INF),
    ("sqrt", (-0.0,), -0.0),
    ("expt", (2, 10), 1024),
    ("expt", (2, -2), Q(1, 4)),
    ("expt", (Q(1, 2), 2), Q(1, 4)),
    ("expt", (Q(2, 3), -2), Q(9, 4)),
    ("expt", (4, Q(1, 2)), 2),
    ("expt", (8, Q(2, 3)), 4),
    ("expt", (2.0, 3), 8.0),
    ("expt", (2, 0.5), math.sqrt(2)),
    ("expt", (0, 0), 1),
    ("expt", (0.0, 0), 1.0),
    ("expt", (0, 5), 0),
    ("expt", (0.0, -1), INF),
    ("expt", (-2, 3), -8),
    ("expt", (-2.0, 2), 4.0),
    ("expt", (1, 10**100), 1),
    ("expt", (-1, 10**100 + 1), -1),
    ("expt", (10.0, 400), INF),
    ("expt", (2, Q(1, 2)), 2**0.5),
]

CONVERSION = [
    ("exact", (2.5,), Q(5, 2)),
    ("exact", (2.0,), 2),
    ("exact", (Q(1, 3),), Q(1, 3)),
    ("exact", (0.1,), Q(3602879701896397, 36028797018963968)),
    ("inexact", (Q(1, 3),), 1 / 3),
    ("inexact", (2,), 2.0),
    ("inexact", (10**400,), INF),
    ("exact->inexact", (Q(1, 4),), 0.25),
    ("inexact->exact", (0.25,), Q(1, 4)),
    ("number->string", (255, 16), "ff"),
    ("number->string", (-255, 2), "-11111111"),
    ("number->string", (42,), "42"),
    ("number->string", (Q(1, 3),), "1/3"),
    ("string->number", ("42",), 42),
    ("string->number", ("ff", 16), 255),
    ("string->number", ("1/2",), Q(1, 2)),
    ("string->number", ("abc",), False),
    ("string->number", ("1e2",), 100.0),
]

INEXACT = [
    ("exp", (0,), 1.0),
    ("exp", (1,), math.e),
    ("exp", (1000,), INF),
    ("log", (1,), 0.0),
    ("log", (math.e,), 1.0),
    ("log", (0,), -INF),
    ("log", (8, 2), 3.0),
    ("log", (100, 10), 2.0),
    ("log", (27, 3), 3.0),
    ("log", (10**400,), 400 * math.log(10)),
    ("log", (Q(1, 10**400),), -400 * math.log(10)),
    ("sin", (0,), 0.0),
    ("cos", (0,), 1.0),
    ("tan", (0,), 0.0),
    ("asin", (1,), math.pi / 2),
    ("acos", (1,), 0.0),
    ("atan", (1,), math.pi / 4),
    ("atan", (1, 1), math.pi / 4),
    ("atan", (1, -1), 3 * math.pi / 4),
    ("sin", (INF,), NAN),
]


@pytest.mark.parametrize(
    ("name", "args", "expected"),
    PREDICATES
    + ARITHMETIC
    + COMPARISONS
    + INTEGER_DIVISION
    + ROUNDING
    + ROOTS_AND_POWERS
    + CONVERSION,
)
def test_exact_results(name, args, expected):
    check(name, args, expected)


@pytest.mark.parametrize(("name", "args", "expected"), INEXACT)
def test_inexact_results(name, args, expected):
    result = apply(name, args)
    assert type(result) is float
    if math.isnan(expected):
        assert math.isnan(result)
    else:
        assert result == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_exactness_of_division():
    assert prim("exact?")(prim("/")(6, 3)) is True
    assert type(prim("/")(6, 3)) is int
    assert prim("/")(1, 3) == Q(1, 3)


def test_fraction_results_are_normalized():
    for value in (
        prim("+")(Q(1, 2), Q(1, 2)),
        prim("*")(Q(2, 3), 3),
        prim("-")(Q(3, 2), Q(1, 2)),
        prim("exact")(4.0),
        prim("round")(Q(7, 2)),
        prim("sqrt")(Q(4, 1)),
    ):
        assert type(value) is int


def test_fast_paths_keep_booleans_out():
    for name in ("+", "-", "*", "<", "=", ">", "<=", ">="):
        check_error(name, (True, 1), "expected a number")
        check_error(name, (1, False), "expected a number")


@pytest.mark.parametrize(
    ("name", "args", "fragment"),
    [
        ("+", (1, Sy("a")), "+: expected a number (argument 2), got a"),
        ("+", (True, 1), "+: expected a number (argument 1), got #t"),
        ("-", ("x",), '-: expected a number, got "x"'),
        ("<", (2, 1, Sy("a")), "<: expected a number (argument 3)"),
        ("max", (1, "2"), "max: expected a number"),
        ("/", (1, 0), "/: division by zero"),
        ("/", (0,), "/: division by zero"),
        ("quotient", (1, 0), "quotient: division by zero"),
        ("modulo", (1.0, 0), "modulo: division by zero"),
        ("floor/", (1, 0), "floor/: division by zero"),
        ("quotient", (1.5, 1), "quotient: expected an integer (argument 1), got 1.5"),
        ("odd?", (Q(1, 2),), "odd?: expected an integer"),
        ("gcd", (2, 0.5), "gcd: expected an integer (argument 2)"),
        ("exact", (INF,), "exact: +inf.0 has no exact representation"),
        ("exact", (NAN,), "no exact representation"),
        ("<", (1, complex(1, 2)), "<: expected a real number (argument 2), got 1.0+2.0i"),
        ("abs", (complex(1, 2),), "abs: expected a real number, got 1.0+2.0i"),
        ("floor", (complex(1, 2),), "floor: expected a real number"),
        ("atan", (complex(0, 1), 1), "atan: expected a real number (argument 1)"),
        ("expt", (0, -1), "expt: division by zero"),
        ("expt", (2, 10**12), "too large"),
        ("numerator", (INF,), "a rational number"),
        ("exact-integer-sqrt", (-1,), "exact-integer-sqrt: expected an exact non-negative integer"),
        ("exact-integer-sqrt", (4.0,), "exact non-negative integer"),
        ("number->string", (10, 7), "a radix of 2, 8, 10 or 16"),
        ("number->string", (1.5, 2), "radix 10"),
        ("string->number", (5,), "expected a string"),
        ("exact?", (Sy("a"),), "exact?: expected a number"),
        ("nan?", ("x",), "expected a number"),
        ("clamp", (1, Sy("lo"), 2), "clamp: expected a number (argument 2)"),
    ],
)
def test_errors(name, args, fragment):
    check_error(name, args, fragment)


def test_two_values():
    from grl.scheme.values import as_tuple

    assert as_tuple(apply("floor/", (-7, 2))) == (-4, 1)
    assert as_tuple(apply("truncate/", (-7, 2))) == (-3, -1)
    assert as_tuple(apply("floor/", (7.0, -2))) == (-4.0, -1.0)
    assert as_tuple(apply("exact-integer-sqrt", (17,))) == (4, 1)
    assert as_tuple(apply("exact-integer-sqrt", (10**40,))) == (10**20, 0)


def test_lifted_primitives_are_marked():
    lifted = [
        "+",
        "-",
        "*",
        "/",
        "quotient",
        "remainder",
        "modulo",
        "abs",
        "min",
        "max",
        "floor",
        "ceiling",
        "round",
        "truncate",
        "sqrt",
        "exp",
        "log",
        "sin",
        "cos",
        "tan",
        "asin",
        "acos",
        "atan",
        "expt",
        "square",
        "exact",
        "inexact",
        "=",
        "<",
        ">",
        "<=",
        ">=",
        "zero?",
        "positive?",
        "negative?",
        "even?",
        "odd?",
        "clamp",
        "not",
        "eq?",
        "eqv?",
        "equal?",
    ]
    for name in lifted:
        assert getattr(prim(name), "lifts", False), name
    assert not getattr(prim("number?"), "lifts", False)


@pytest.mark.parametrize(
    ("name", "arity"),
    [
        ("+", (0, None)),
        ("-", (1, None)),
        ("/", (1, None)),
        ("<", (1, None)),
        ("max", (1, None)),
        ("quotient", (2, 2)),
        ("log", (1, 2)),
        ("atan", (1, 2)),
        ("clamp", (3, 3)),
        ("number->string", (1, 2)),
        ("exact", (1, 1)),
        ("gcd", (0, None)),
        ("rationalize", (2, 2)),
    ],
)
def test_arity(name, arity):
    assert prim(name).arity == arity


def test_fast_path_results():
    add, lt = prim("+"), prim("<")
    assert add(2, 3) == 5 and lt(2, 3) is True and prim("-")(2, 3) == -1
    assert prim("*")(10**10, 10**10) == 10**20 and prim(">=")(3, 3) is True

"""R7RS-small §6.2: numbers (exact integers and rationals, inexact reals, numerical operations, conversions)."""

from __future__ import annotations

from fractions import Fraction

import pytest

PREDICATES = [
    ("(complex? 3)", "#t"),
    ("(real? 3)", "#t"),
    ("(real? 1.5)", "#t"),
    ("(real? +nan.0)", "#t"),
    ("(real? -inf.0)", "#t"),
    ("(rational? 6/10)", "#t"),
    ("(rational? 6/3)", "#t"),
    ("(rational? 1.5)", "#t"),
    ("(rational? +inf.0)", "#f"),
    ("(rational? +nan.0)", "#f"),
    ("(integer? 3.0)", "#t"),
    ("(integer? 8/4)", "#t"),
    ("(integer? 3/2)", "#f"),
    ("(integer? 2.5)", "#f"),
    ('(integer? "3")', "#f"),
    ("(number? 'a)", "#f"),
    ("(number? 1/2)", "#t"),
    # booleans are not numbers
    ("(number? #t)", "#f"),
    ("(integer? #f)", "#f"),
    ("(exact? 3.0)", "#f"),
    ("(exact? #e3.0)", "#t"),
    ("(exact? 1/2)", "#t"),
    ("(inexact? 3.)", "#t"),
    ("(inexact? 3)", "#f"),
    ("(exact-integer? 32)", "#t"),
    ("(exact-integer? 32.0)", "#f"),
    ("(exact-integer? 32/5)", "#f"),
    ("(exact-integer? (/ 4 2))", "#t"),
    ("(finite? 3)", "#t"),
    ("(finite? +inf.0)", "#f"),
    ("(finite? +nan.0)", "#f"),
    ("(infinite? -inf.0)", "#t"),
    ("(infinite? 3.0)", "#f"),
    ("(infinite? +nan.0)", "#f"),
    ("(nan? +nan.0)", "#t"),
    ("(nan? 32)", "#f"),
    ("(nan? (/ 0.0 0.0))", "#t"),
]

COMPARISON = [
    ("(= 1 1.0)", "#t"),
    ("(= 1 1 1)", "#t"),
    ("(= 1 1 2)", "#f"),
    ("(= 1/2 0.5)", "#t"),
    ("(< 1 2 3)", "#t"),
    ("(< 1 3 2)", "#f"),
    ("(< 1 1)", "#f"),
    ("(> 3 2 1)", "#t"),
    ("(> 3 3)", "#f"),
    ("(<= 1 1 2)", "#t"),
    ("(<= 2 1)", "#f"),
    ("(>= 2 2 3)", "#f"),
    ("(>= 3 2 2)", "#t"),
    ("(< 1/3 0.34)", "#t"),
    ("(< -inf.0 0 +inf.0)", "#t"),
    ("(= +nan.0 +nan.0)", "#f"),
    ("(< (expt 2 100) (+ (expt 2 100) 1))", "#t"),
    ("(zero? 0)", "#t"),
    ("(zero? 0.0)", "#t"),
    ("(zero? -0.0)", "#t"),
    ("(zero? 1/2)", "#f"),
    ("(positive? 1/2)", "#t"),
    ("(positive? 0)", "#f"),
    ("(negative? -0.5)", "#t"),
    ("(negative? 0)", "#f"),
    ("(odd? 3)", "#t"),
    ("(odd? -3)", "#t"),
    ("(even? 0)", "#t"),
    ("(even? -2)", "#t"),
    ("(even? 4.0)", "#t"),
    ("(odd? (+ (expt 2 100) 1))", "#t"),
    ("(max 3 4)", "4"),
    # an inexact argument makes the result inexact
    ("(max 3.9 4)", "4.0"),
    ("(min 1 2.0)", "1.0"),
    ("(max 1/2 1/3)", "1/2"),
    ("(min -1 -2 0)", "-2"),
    ("(max 7)", "7"),
]

ARITHMETIC = [
    ("(+ 3 4)", "7"),
    ("(+ 3)", "3"),
    ("(+)", "0"),
    ("(* 4)", "4"),
    ("(*)", "1"),
    ("(* 2 3 4)", "24"),
    ("(- 3 4)", "-1"),
    ("(- 3 4 5)", "-6"),
    ("(- 3)", "-3"),
    ("(/ 3 4 5)", "3/20"),
    ("(/ 3)", "1/3"),
    ("(/ 1 3)", "1/3"),
    ("(/ 6 3)", "2"),
    ("(/ 6 4)", "3/2"),
    ("(/ -6 4)", "-3/2"),
    ("(/ 6 -4)", "-3/2"),
    ("(+ 1/2 1/2)", "1"),
    ("(+ 1/3 1/6)", "1/2"),
    ("(* 2/3 3/2)", "1"),
    ("(- 1/2)", "-1/2"),
    ("(+ 1 2.0)", "3.0"),
    ("(* 1.5 2)", "3.0"),
    ("(/ 1.0 2)", "0.5"),
    ("(/ 1 2.0)", "0.5"),
    ("(+ 0.1 0.2)", "0.30000000000000004"),
    ("(+ 1/2 0.5)", "1.0"),
    ("(- 0.5 1/2)", "0.0"),
    # inexact division by inexact zero is IEEE, not an error
    ("(/ 1.0 0.0)", "+inf.0"),
    ("(/ -1 0.0)", "-inf.0"),
    ("(- +inf.0)", "-inf.0"),
    ("(+ +inf.0 1)", "+inf.0"),
    ("(* 99999999999 99999999999)", "9999999999800000000001"),
    ("(- (expt 2 62) (expt 2 63))", "-4611686018427387904"),
    ("(abs -7)", "7"),
    ("(abs 7)", "7"),
    ("(abs -7/2)", "7/2"),
    ("(abs -2.5)", "2.5"),
    ("(abs (- (expt 2 100)))", "1267650600228229401496703205376"),
]

DIVISION = [
    ("(call-with-values (lambda () (floor/ 5 2)) list)", "(2 1)"),
    ("(call-with-values (lambda () (floor/ -5 2)) list)", "(-3 1)"),
    ("(call-with-values (lambda () (floor/ 5 -2)) list)", "(-3 -1)"),
    ("(call-with-values (lambda () (floor/ -5 -2)) list)", "(2 -1)"),
    ("(call-with-values (lambda () (floor/ -7 2)) list)", "(-4 1)"),
    ("(call-with-values (lambda () (truncate/ 5 2)) list)", "(2 1)"),
    ("(call-with-values (lambda () (truncate/ -5 2)) list)", "(-2 -1)"),
    ("(call-with-values (lambda () (truncate/ 5 -2)) list)", "(-2 1)"),
    ("(call-with-values (lambda () (truncate/ -5 -2)) list)", "(2 -1)"),
    ("(call-with-values (lambda () (truncate/ -7 2)) list)", "(-3 -1)"),
    ("(call-with-values (lambda () (truncate/ -5.0 2)) list)", "(-2.0 -1.0)"),
    ("(floor-quotient -7 2)", "-4"),
    ("(floor-remainder -7 2)", "1"),
    ("(truncate-quotient -7 2)", "-3"),
    ("(truncate-remainder -7 2)", "-1"),
    ("(modulo 13 4)", "1"),
    ("(remainder 13 4)", "1"),
    ("(modulo -13 4)", "3"),
    ("(remainder -13 4)", "-1"),
    ("(modulo 13 -4)", "-3"),
    ("(remainder 13 -4)", "1"),
    ("(modulo -13 -4)", "-1"),
    ("(remainder -13 -4)", "-1"),
    ("(remainder -13 -4.0)", "-1.0"),
    ("(quotient 17 5)", "3"),
    ("(quotient -17 5)", "-3"),
    ("(quotient (expt 10 30) (expt 10 28))", "100"),
    ("(gcd 32 -36)", "4"),
    ("(gcd)", "0"),
    ("(gcd 0 5)", "5"),
    ("(lcm 32 -36)", "288"),
    ("(lcm 32.0 -36)", "288.0"),
    ("(lcm)", "1"),
    ("(numerator (/ 6 4))", "3"),
    ("(denominator (/ 6 4))", "2"),
    ("(denominator (inexact (/ 6 4)))", "2.0"),
    ("(numerator 5)", "5"),
    ("(denominator 5)", "1"),
    ("(numerator -1/2)", "-1"),
]

ROUNDING = [
    ("(floor -4.3)", "-5.0"),
    ("(ceiling -4.3)", "-4.0"),
    ("(truncate -4.3)", "-4.0"),
    ("(round -4.3)", "-4.0"),
    ("(floor 3.5)", "3.0"),
    ("(ceiling 3.5)", "4.0"),
    ("(truncate 3.5)", "3.0"),
    ("(round 3.5)", "4.0"),
    ("(round 7/2)", "4"),
    ("(round 7)", "7"),
    # round to even
    ("(round 2.5)", "2.0"),
    ("(round -2.5)", "-2.0"),
    ("(round 0.5)", "0.0"),
    ("(round 5/2)", "2"),
    ("(round -7/2)", "-4"),
    ("(floor 7/2)", "3"),
    ("(floor -7/2)", "-4"),
    ("(ceiling 7/2)", "4"),
    ("(truncate -7/2)", "-3"),
    ("(floor 5)", "5"),
    ("(exact (floor 2.5))", "2"),
    ("(rationalize (exact .3) 1/10)", "1/3"),
    ("(rationalize .3 1/10)", "0.3333333333333333"),
    ("(rationalize 1/3 0)", "1/3"),
]

TRANSCENDENTAL = [
    ("(exp 1)", "2.718281828459045"),
    ("(exp 0.0)", "1.0"),
    ("(log 1.0)", "0.0"),
    ("(log 100 10)", "2.0"),
    ("(log 8 2)", "3.0"),
    ("(sin 0.0)", "0.0"),
    ("(cos 0.0)", "1.0"),
    ("(tan 0.0)", "0.0"),
    ("(asin 1.0)", "1.5707963267948966"),
    ("(acos 1.0)", "0.0"),
    ("(atan 1.0)", "0.7853981633974483"),
    ("(atan 1 1)", "0.7853981633974483"),
    ("(atan 1 -1)", "2.356194490192345"),
    ("(square 42)", "1764"),
    ("(square 2.0)", "4.0"),
    ("(square 1/2)", "1/4"),
    ("(square -3)", "9"),
    ("(sqrt 9)", "3"),
    ("(sqrt 16)", "4"),
    ("(sqrt 0)", "0"),
    ("(sqrt 2)", "1.4142135623730951"),
    ("(sqrt 16.0)", "4.0"),
    ("(sqrt 2.25)", "1.5"),
    # an exact square root of a big exact integer stays exact
    ("(sqrt (expt 10 40))", "100000000000000000000"),
    ("(call-with-values (lambda () (exact-integer-sqrt 4)) list)", "(2 0)"),
    ("(call-with-values (lambda () (exact-integer-sqrt 5)) list)", "(2 1)"),
    ("(call-with-values (lambda () (exact-integer-sqrt 17)) list)", "(4 1)"),
    ("(call-with-values (lambda () (exact-integer-sqrt 0)) list)", "(0 0)"),
    (
        "(call-with-values (lambda () (exact-integer-sqrt (+ (expt 10 40) 1))) list)",
        "(100000000000000000000 1)",
    ),
    ("(expt 2 10)", "1024"),
    ("(expt 2 100)", "1267650600228229401496703205376"),
    ("(expt 2 -1)", "1/2"),
    ("(expt 2/3 2)", "4/9"),
    ("(expt 2.0 3)", "8.0"),
    ("(expt 0 0)", "1"),
    ("(expt 0 5)", "0"),
    ("(expt 2 0.5)", "1.4142135623730951"),
    ("(expt -2 3)", "-8"),
]

EXACTNESS = [
    ("(exact 2.5)", "5/2"),
    ("(exact 2.0)", "2"),
    ("(exact -0.25)", "-1/4"),
    ("(exact 0.1)", "3602879701896397/36028797018963968"),
    ("(inexact 1/3)", "0.3333333333333333"),
    # exact->inexact and inexact->exact are the R5RS names, kept by (scheme r5rs)
    ("(exact->inexact 1/3)", "0.3333333333333333"),
    ("(inexact->exact 0.5)", "1/2"),
    ("(inexact 2)", "2.0"),
    ("(exact 7)", "7"),
    ("(inexact 2.5)", "2.5"),
    ("(exact 1e18)", "1000000000000000000"),
]

NUMBER_SYNTAX = [
    ("1e3", "1000.0"),
    ("#e1e3", "1000"),
    ("#e1.5", "3/2"),
    ("#i3/4", "0.75"),
    ("#x-1A", "-26"),
    ("#b1010", "10"),
    ("#o777", "511"),
    ("#d99", "99"),
    ("#xFF", "255"),
    ("-0.5", "-0.5"),
    ("+5", "5"),
    ("6/4", "3/2"),
    ("-.5e1", "-5.0"),
    (".5", "0.5"),
    ("1.", "1.0"),
    ("+inf.0", "+inf.0"),
    ("-inf.0", "-inf.0"),
    ("(nan? +nan.0)", "#t"),
    ("-0.0", "-0.0"),
    ("#e#x10", "16"),
    ("#x#e10", "16"),
]

NUMBER_TO_STRING = [
    ("(number->string 255 16)", '"ff"'),
    ("(number->string 255)", '"255"'),
    ("(number->string 10 2)", '"1010"'),
    ("(number->string -255 16)", '"-ff"'),
    ("(number->string 8 8)", '"10"'),
    ("(number->string 1/3 2)", '"1/11"'),
    ("(number->string 2.5)", '"2.5"'),
    ("(number->string 3.0)", '"3.0"'),
    ("(number->string -7/3)", '"-7/3"'),
    ("(number->string (expt 2 64))", '"18446744073709551616"'),
    ('(string->number "100")', "100"),
    ('(string->number "100" 16)', "256"),
    ('(string->number "ff" 16)', "255"),
    ('(string->number "1e2")', "100.0"),
    ('(string->number "#xff")', "255"),
    ('(string->number "#b101")', "5"),
    ('(string->number "#o17")', "15"),
    ('(string->number "1/2")', "1/2"),
    ('(string->number "abc")', "#f"),
    ('(string->number "")', "#f"),
    ('(string->number "1 2")', "#f"),
    ('(string->number "#e1.5")', "3/2"),
    ('(string->number "#i3/4")', "0.75"),
    ('(string->number "-17")', "-17"),
    ('(string->number "+inf.0")', "+inf.0"),
    ('(string->number ".5")', "0.5"),
    ('(string->number "1.")', "1.0"),
    ('(string->number "12345678901234567890")', "12345678901234567890"),
    ("(string->number (number->string 1/7))", "1/7"),
    ("(string->number (number->string 0.1))", "0.1"),
]

# (source, Python value, Python type): exact integers are Python ints, never bools
PYTHON_VALUES = [
    ("(+ 1 2)", 3, int),
    ("(/ 6 3)", 2, int),
    ("(sqrt 16)", 4, int),
    ("(exact 2.0)", 2, int),
    ("(* 1/2 4)", 2, int),
    ("(expt 2 100)", 2**100, int),
    ("(exact->inexact 1/3)", 1 / 3, float),
    ("(sqrt 2)", 2**0.5, float),
    ("(+ 0.5 0.25)", 0.75, float),
    ("(round 2.5)", 2.0, float),
    ("(vector-length (vector 1 2 3))", 3, int),
    ('(string-length "abcd")', 4, int),
    ("(char->integer #\\A)", 65, int),
]


@pytest.mark.parametrize("src, expected", PREDICATES)
def test_numerical_types(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", COMPARISON)
def test_comparison(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", ARITHMETIC)
def test_arithmetic(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", DIVISION)
def test_integer_division(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", ROUNDING)
def test_rounding(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", TRANSCENDENTAL)
def test_transcendental_and_roots(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", EXACTNESS)
def test_exactness(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", NUMBER_SYNTAX)
def test_number_syntax(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", NUMBER_TO_STRING)
def test_number_string_conversion(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, value, kind", PYTHON_VALUES)
def test_python_representation(ev, src, value, kind):
    got = ev(src)
    assert type(got) is kind
    assert got == value


def test_an_exact_rational_is_an_exact_python_fraction(ev):
    got = ev("(/ 1 3)")
    assert got == Fraction(1, 3)
    assert not isinstance(got, float)


@pytest.mark.parametrize(
    "src",
    [
        "(/ 1 0)",
        "(quotient 1 0)",
        "(modulo 5 0)",
        "(+ 1 #t)",
        '(+ 1 "2")',
        "(< 1 'a)",
        "(exact +inf.0)",
        "(exact-integer-sqrt -1)",
    ],
)
def test_numeric_errors(err, src):
    err(src)

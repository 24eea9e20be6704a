"""R7RS-small §6.2: the numeric tower's complex numbers (6.2.6 make-rectangular ...
angle; exact complex numbers; the transcendental functions on complex arguments and
where real arguments have complex results), the tower's predicates across every kind
of number, and the way numbers are written (6.2.7)."""

from __future__ import annotations

import pytest

# One number of each kind, and what each predicate says of it.
KINDS = {
    "exact integer": "3",
    "exact rational": "1/2",
    "inexact real": "2.5",
    "inexact integer": "3.0",
    "infinity": "+inf.0",
    "nan": "+nan.0",
    "exact complex": "1+2i",
    "exact imaginary": "+i",
    "inexact complex": "1.5-2.0i",
    "inexact complex, zero imaginary part": "2.0+0.0i",
}
#                      complex? real? rational? integer? exact? inexact?
PREDICATE_TABLE = {
    "exact integer": (1, 1, 1, 1, 1, 0),
    "exact rational": (1, 1, 1, 0, 1, 0),
    "inexact real": (1, 1, 1, 0, 0, 1),
    "inexact integer": (1, 1, 1, 1, 0, 1),
    "infinity": (1, 1, 0, 0, 0, 1),
    "nan": (1, 1, 0, 0, 0, 1),
    "exact complex": (1, 0, 0, 0, 1, 0),
    "exact imaginary": (1, 0, 0, 0, 1, 0),
    "inexact complex": (1, 0, 0, 0, 0, 1),
    "inexact complex, zero imaginary part": (1, 0, 0, 0, 0, 1),
}
PREDICATES = ("complex?", "real?", "rational?", "integer?", "exact?", "inexact?")


@pytest.mark.parametrize("kind", list(KINDS))
def test_the_towers_predicates_across_every_kind(run, kind):
    got = run(f"(map (lambda (p) (p {KINDS[kind]})) (list {' '.join(PREDICATES)}))")
    want = "(" + " ".join("#t" if b else "#f" for b in PREDICATE_TABLE[kind]) + ")"
    assert got == want, kind


R7RS_EXAMPLES = [
    # the examples of R7RS 6.2.6 that involve complex numbers
    ("(complex? 3+4i)", "#t"),
    ("(complex? 3)", "#t"),
    ("(real? -2.5+0i)", "#t"),
    ("(real? -2.5+0.0i)", "#f"),
    ("(integer? 3+0i)", "#t"),
    ("(exact? 3.0)", "#f"),
    ("(exact? #e3.0)", "#t"),
    ("(number? 1+2i)", "#t"),
    ("(exact? 1+2i)", "#t"),
    ("(inexact? 1.0+2i)", "#t"),
    ("(exact-integer? 1+0i)", "#t"),
    ("(exact-integer? 1+2i)", "#f"),
    ("(finite? 3.0+inf.0i)", "#f"),
    ("(infinite? 3.0+inf.0i)", "#t"),
    ("(infinite? 3.0+2.0i)", "#f"),
    ("(nan? +nan.0+5.0i)", "#t"),
    ("(nan? 1+2i)", "#f"),
    ("(zero? 0.0+0.0i)", "#t"),
    ("(zero? +i)", "#f"),
    ("(sqrt -1)", "+i"),
]

CONSTRUCTION = [
    ("(make-rectangular 1 2)", "1+2i"),
    ("(make-rectangular 1/2 -3/4)", "1/2-3/4i"),
    ("(make-rectangular 1.5 2)", "1.5+2.0i"),
    ("(make-rectangular 1 0.0)", "1.0+0.0i"),  # an inexact zero keeps it complex
    ("(make-rectangular 1.5 0)", "1.5"),  # an exact zero makes it real
    ("(make-polar 2 0)", "2"),
    ("(make-polar 1 3.141592653589793)", "-1.0+1.2246467991473532e-16i"),
    ("(make-polar 2.0 1.5707963267948966)", "1.2246467991473532e-16+2.0i"),
    ("(real-part 1+2i)", "1"),
    ("(imag-part 1-2i)", "-2"),
    ("(real-part 1.5-2.5i)", "1.5"),
    ("(imag-part 1.5-2.5i)", "-2.5"),
    ("(real-part 7/2)", "7/2"),
    ("(imag-part 2.5)", "0"),
    ("(magnitude 3+4i)", "5"),  # exact when the root is
    ("(magnitude 1+i)", "1.4142135623730951"),
    ("(magnitude -5)", "5"),
    ("(magnitude 3.0-4.0i)", "5.0"),
    ("(angle 1)", "0"),
    ("(angle -1)", "3.141592653589793"),
    ("(angle +i)", "1.5707963267948966"),
    ("(angle -1.0-0.0i)", "-3.141592653589793"),
    ("(let ((z 3-4i)) (= z (make-rectangular (real-part z) (imag-part z))))", "#t"),
    ("(let ((z 1.5+2.5i)) (< (magnitude (- z (make-polar (magnitude z) (angle z)))) 1e-15))", "#t"),
]

ARITHMETIC = [
    ("(+ 1+2i 3)", "4+2i"),
    ("(+ 1+2i 1-2i)", "2"),  # an exact zero imaginary part: a real
    ("(+ 1/2+i 1/2)", "1+i"),
    ("(+ 1+2i 0.5)", "1.5+2.0i"),
    ("(+ 1.0+2.0i 1.0-2.0i)", "2.0+0.0i"),
    ("(- 1+2i)", "-1-2i"),
    ("(- 5 1+2i)", "4-2i"),
    ("(- 1+2i 1+2i)", "0"),
    ("(* 1+2i 1-2i)", "5"),
    ("(* +i +i)", "-1"),
    ("(* 2 1/2+1/2i)", "1+i"),
    ("(* 1.0+2.0i 1-2i)", "5.0+0.0i"),
    ("(/ 1+2i 3+4i)", "11/25+2/25i"),
    ("(/ 1+i)", "1/2-1/2i"),
    ("(/ 4+2i 2)", "2+i"),
    ("(/ 1.0+1.0i 2)", "0.5+0.5i"),
    ("(/ 1.0+1.0i 0)", "+inf.0+inf.0i"),
    ("(= 1+2i 1+2i)", "#t"),
    ("(= 1+2i 1.0+2.0i)", "#t"),
    ("(= 1+2i 1-2i)", "#f"),
    ("(= 1 1+0.0i)", "#t"),
    ("(square 1+i)", "+2i"),
    ("(square 1.0+1.0i)", "0.0+2.0i"),
    ("(expt 1+i 2)", "+2i"),
    ("(expt 1+i -2)", "-1/2i"),
    ("(expt 1/2+i 2)", "-3/4+i"),
    ("(expt +i 4)", "1"),
    ("(exact 1.5+2.5i)", "3/2+5/2i"),
    ("(exact 2.0+0.0i)", "2"),
    ("(inexact 1/2+1/4i)", "0.5+0.25i"),
    ("(exact->inexact 1+i)", "1.0+1.0i"),
    ("(inexact->exact 0.5-0.25i)", "1/2-1/4i"),
]

# Real arguments whose results are complex, and complex arguments. R7RS defines the
# branch cuts: (log z) has its imaginary part in (-pi, pi], (sqrt z) a positive real
# part or a zero real part and a non-negative imaginary part.
TRANSCENDENTAL = [
    ("(sqrt -4)", "+2i"),  # exact
    ("(sqrt -1/4)", "+1/2i"),
    ("(sqrt -2)", "0.0+1.4142135623730951i"),
    # a negative exact real beyond the floats' range has the root (sqrt 2e400) has
    # (+inf.0i and 0.0i before)
    ("(sqrt (* -2 (expt 10 400)))", "0.0+1.414213562373095e200i"),
    ("(sqrt (/ -2 (expt 10 400)))", "0.0+1.414213562373095e-200i"),
    ("(sqrt -4.0)", "0.0+2.0i"),
    ("(sqrt -3-4i)", "1-2i"),  # an exact root of an exact complex number
    ("(sqrt 3+4i)", "2+i"),
    # exact roots of exact complex numbers with parts beyond the floats' precision or range
    # (an inexact root, or an OverflowError from a float division, before)
    (
        "(equal? (sqrt (make-rectangular (* 3 (expt 10 200)) (* 4 (expt 10 200))))"
        " (make-rectangular (* 2 (expt 10 100)) (expt 10 100)))",
        "#t",
    ),
    (
        "(equal? (sqrt (make-rectangular (* -3 (expt 10 400)) (* -4 (expt 10 400))))"
        " (make-rectangular (expt 10 200) (* -2 (expt 10 200))))",
        "#t",
    ),
    ("(sqrt +2i)", "1+i"),
    ("(sqrt +i)", "0.7071067811865476+0.7071067811865475i"),
    ("(sqrt -1.0-0.0i)", "0.0+1.0i"),  # R7RS: never a negative imaginary part on the cut
    ("(exact-integer? (sqrt -4))", "#f"),
    ("(exact? (sqrt -4))", "#t"),
    ("(log -1)", "0.0+3.141592653589793i"),
    ("(log -1.0-0.0i)", "0.0+3.141592653589793i"),  # pi, not -pi
    ("(log +i)", "0.0+1.5707963267948966i"),
    ("(log -8 2)", "3.0+4.532360141827194i"),
    ("(exp +3.141592653589793i)", "-1.0+1.2246467991473532e-16i"),
    ("(exp 1+i)", "1.4686939399158851+2.2873552871788423i"),
    ("(exp 1000+i)", "+inf.0+inf.0i"),
    ("(sin 1+i)", "1.2984575814159773+0.6349639147847361i"),
    ("(cos 1+i)", "0.8337300251311491-0.9888977057628651i"),
    ("(tan +i)", "0.0+0.7615941559557649i"),
    # asin and acos beyond [-1, 1]: continuous with quadrant II below -1, IV above 1
    ("(asin 2)", "1.5707963267948966-1.3169578969248166i"),
    ("(asin -2)", "-1.5707963267948966+1.3169578969248166i"),
    ("(acos 2)", "0.0+1.3169578969248166i"),
    ("(acos -2)", "3.141592653589793-1.3169578969248166i"),
    ("(asin 1+i)", "0.6662394324925153+1.0612750619050357i"),
    ("(acos 1+i)", "0.9045568943023814-1.0612750619050357i"),
    ("(atan 1+i)", "1.0172219678978514+0.40235947810852507i"),
    ("(atan +2i)", "1.5707963267948966+0.5493061443340549i"),
    ("(atan -2i)", "-1.5707963267948966-0.5493061443340549i"),
    ("(expt -4 1/2)", "+2i"),  # exact: the root is
    ("(expt -4 3/2)", "-8i"),
    ("(expt -8 1/3)", "1.0+1.732050807568877i"),  # the principal value
    ("(expt -8.0 0.5)", "1.7319121124709863e-16+2.82842712474619i"),
    ("(expt 2 1+i)", "1.5384778027279442+1.2779225526272695i"),
    ("(expt +i +i)", "0.20787957635076193+0.0i"),
    ("(expt 0 1+i)", "0"),
    ("(expt 0.0 1+i)", "0.0"),
]

NUMBER_STRINGS = [
    ("(number->string 1+2i)", '"1+2i"'),
    ("(number->string -i)", '"-i"'),
    ("(number->string 1.5-0.0i)", '"1.5-0.0i"'),
    ("(number->string 1+2i 2)", '"1+10i"'),
    ("(number->string 255/2+16i 16)", '"ff/2+10i"'),
    ('(string->number "1+2i")', "1+2i"),
    ('(string->number "1@0")', "1"),
    ('(string->number "-2.5+0.0i")', "-2.5+0.0i"),
    ('(string->number "1+10i" 2)', "1+2i"),
    ('(string->number "#x10+11i")', "16+17i"),
    ('(string->number "#e1.5+2.5i")', "3/2+5/2i"),
    ('(string->number "#i1/2+i")', "0.5+1.0i"),
    ('(string->number "+i")', "+i"),
    ('(string->number "i")', "#f"),
    ('(string->number "1+2")', "#f"),
    ('(string->number "1+2j")', "#f"),
    # exponent markers s f d l (R5RS) read like e
    ('(string->number "1s2")', "100.0"),
    ('(string->number "1F2")', "100.0"),
    ('(string->number "1.5d-1")', "0.15"),
    ('(string->number "1L2")', "100.0"),
    ('(string->number "#e1l2")', "100"),
    ('(string->number "1s2+1f1i")', "100.0+10.0i"),
]

# R7RS 6.2.7: floats are written in the shortest text that reads back to the same
# float; the exponent has no + and no leading zeros
FLOAT_TEXT = [
    ("(number->string 1.5e-7)", '"1.5e-7"'),
    ("(number->string 1e21)", '"1.0e21"'),
    ("(number->string 5e-324)", '"5.0e-324"'),
    ("(number->string 1.7976931348623157e308)", '"1.7976931348623157e308"'),
    ("(number->string 1e100)", '"1.0e100"'),
    ("(number->string 123456789012345680000.0)", '"1.2345678901234568e20"'),
    ("(number->string 0.0001)", '"0.0001"'),
    ("(number->string 1e15)", '"1000000000000000.0"'),
    ("(number->string 1e16)", '"1.0e16"'),
    ("(number->string -2.5e-10)", '"-2.5e-10"'),
    ("(eqv? 5e-324 (string->number (number->string 5e-324)))", "#t"),
]


@pytest.mark.parametrize("src, expected", R7RS_EXAMPLES)
def test_r7rs_examples(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", CONSTRUCTION)
def test_construction_and_parts(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", ARITHMETIC)
def test_complex_arithmetic(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", TRANSCENDENTAL)
def test_transcendental_functions_on_complex_numbers(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", NUMBER_STRINGS)
def test_complex_number_strings(run, src, expected):
    assert run(src) == expected


@pytest.mark.parametrize("src, expected", FLOAT_TEXT)
def test_floats_are_written_the_scheme_way(run, src, expected):
    assert run(src) == expected


def test_exact_complex_values_are_exact_python_parts(ev):
    from fractions import Fraction

    from grl.reader.exact_complex import ExactComplex

    z = ev("(/ 1+2i 3+4i)")
    assert type(z) is ExactComplex and (z.re, z.im) == (Fraction(11, 25), Fraction(2, 25))
    assert type(ev("(* 1+2i 1-2i)")) is int  # an exact zero imaginary part: an int
    assert ev("(sqrt -2.0)") == complex(0, 2**0.5)


@pytest.mark.parametrize(
    "src, message",
    [
        ("(< 1+2i 2)", "<: expected a real number (argument 1), got 1+2i"),
        ("(max 1 +i)", "max: expected a real number (argument 2), got +i"),
        ("(abs -i)", "abs: expected a real number, got -i"),
        ("(positive? 1+i)", "positive?: expected a real number, got 1+i"),
        ("(round 1.5+0.5i)", "round: expected a real number, got 1.5+0.5i"),
        ("(atan 1+i 1)", "atan: expected a real number (argument 1), got 1+i"),
        ("(make-rectangular 1+i 2)", "make-rectangular: expected a real number (argument 1)"),
        ("(exact-integer-sqrt -4)", "exact-integer-sqrt: expected an exact non-negative integer"),
        ("(/ 1+2i 0)", "/: division by zero"),
        ("(atan +i)", "atan: undefined for +i"),
        ("(expt 0 -1+i)", "expt: 0 to the power -1+i is undefined"),
        ("(exact +inf.0+1.0i)", "exact: +inf.0 has no exact representation"),
        (
            "(number->string 1.0+2.0i 2)",
            "number->string: an inexact number can only be written in radix 10",
        ),
        ("(real-part 'a)", "real-part: expected a number, got a"),
    ],
)
def test_complex_errors_are_clear(err, src, message):
    assert message in err(src).sentence()

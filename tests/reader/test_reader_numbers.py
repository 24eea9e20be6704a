"""Number syntax, the one home shared by the reader and string->number/number->string."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from grl.reader.numbers import format_number, parse_number

PARSE = [
    ("10", 10, 10),
    ("-10", 10, -10),
    ("ff", 16, 255),
    ("FF", 16, 255),
    ("-ff", 16, -255),
    ("101", 2, 5),
    ("17", 8, 15),
    ("#d10", 16, 10),  # a prefix overrides the default radix
    ("#xa", 10, 10),
    ("1/3", 10, Fraction(1, 3)),
    ("a/b", 16, Fraction(10, 11)),
    ("6/4", 10, Fraction(3, 2)),
    ("6/3", 10, 2),
    ("1.25", 10, 1.25),
    ("1e2", 10, 100.0),
    ("1e400", 10, math.inf),
    ("-1e400", 10, -math.inf),
    ("#e1.25", 10, Fraction(5, 4)),
    ("#e-1.25e1", 10, Fraction(-25, 2)),
    ("#e1e-3", 10, Fraction(1, 1000)),
    ("#i1/3", 10, 1 / 3),
    ("#i-5", 10, -5.0),
    ("#i1" + "0" * 400, 10, math.inf),  # too large for a float: infinity
    ("+inf.0", 10, math.inf),
    ("+INF.0", 10, math.inf),
    ("-inf.0", 16, -math.inf),
]


@pytest.mark.parametrize(("text", "radix", "expected"), PARSE)
def test_parse_number(text: str, radix: int, expected: object) -> None:
    value = parse_number(text, radix)
    assert type(value) is type(expected)
    assert value == expected


NOT_NUMBERS = [
    "",
    "+",
    "-",
    ".",
    "..",
    "...",
    "abc",
    "1a",
    "1+",
    "i",
    "2i",
    "1+2",
    "1@",
    "#x",
    "#e",
    "#x#x1",
    "#e#i1",
    "#q1",
    "1/0",
    "1/",
    "/2",
    "1/2/3",
    "1.5/2",
    "1e",
    "1e+",
    "e1",
    "#x1.5",
    "#b2",
    "#o8",
    "1_000",
    "\u0661",
    "١٢",
    "#e+inf.0",
    "#e+nan.0",
    "+inf.1",
    "inf.0",
    "1.2.3",
    " 1",
    "1 ",
    "#e1e999999",
]


@pytest.mark.parametrize("text", NOT_NUMBERS)
def test_not_numbers(text: str) -> None:
    assert parse_number(text) is None


def test_nan_parses_to_nan() -> None:
    assert math.isnan(parse_number("+nan.0"))
    assert math.isnan(parse_number("-nan.0"))


def test_bad_radix_is_a_caller_error() -> None:
    with pytest.raises(ValueError):
        parse_number("1", 3)


FORMAT = [
    (0, 10, "0"),
    (-42, 10, "-42"),
    (255, 16, "ff"),
    (-255, 16, "-ff"),
    (5, 2, "101"),
    (8, 8, "10"),
    (Fraction(1, 2), 10, "1/2"),
    (Fraction(-3, 4), 10, "-3/4"),
    (Fraction(255, 16), 16, "ff/10"),
    (1.0, 10, "1.0"),
    (-0.0, 10, "-0.0"),
    (0.1, 10, "0.1"),
    (1e100, 10, "1.0e100"),
    (1.5e-7, 10, "1.5e-7"),
    (math.inf, 10, "+inf.0"),
    (-math.inf, 10, "-inf.0"),
    (math.nan, 10, "+nan.0"),
]


@pytest.mark.parametrize(("value", "radix", "expected"), FORMAT)
def test_format_number(value: object, radix: int, expected: str) -> None:
    assert format_number(value, radix) == expected


def test_format_huge_integers() -> None:
    n = 10**5000 + 7
    text = format_number(n)
    assert len(text) == 5001 and text.endswith("0007")
    assert parse_number(text) == n
    assert format_number(-n).startswith("-1000")


def test_format_errors() -> None:
    with pytest.raises(ValueError):
        format_number(1.5, 16)
    with pytest.raises(ValueError):
        format_number(1, 7)
    with pytest.raises(TypeError):
        format_number(True)  # booleans are not numbers


@pytest.mark.parametrize("value", [0.1, 1 / 3, -2.5e-300, 5e-324, 1.7976931348623157e308, 123.0])
def test_floats_read_back_exactly(value: float) -> None:
    assert parse_number(format_number(value)) == value


@pytest.mark.parametrize("radix", [2, 8, 10, 16])
@pytest.mark.parametrize("value", [0, 1, -1, 12345678901234567890, Fraction(-7, 3)])
def test_exact_numbers_read_back_in_every_radix(radix: int, value: object) -> None:
    assert parse_number(format_number(value, radix), radix) == value


# --- complex numbers (R7RS 7.1.1 <complex R>) ------------------------------------------
# (text, exact parts (re, im), or inexact complex, and how format_number writes it back)


def _exact(re: object, im: object) -> object:
    from grl.reader.exact_complex import rectangular

    return rectangular(re, im)


COMPLEX = [
    # <real R> + <ureal R> i and <real R> - <ureal R> i
    ("1+2i", _exact(1, 2), "1+2i"),
    ("1-2i", _exact(1, -2), "1-2i"),
    ("-1+2i", _exact(-1, 2), "-1+2i"),
    ("1/2+3/4i", _exact(Fraction(1, 2), Fraction(3, 4)), "1/2+3/4i"),
    ("1+2I", _exact(1, 2), "1+2i"),
    ("1.0+2i", complex(1, 2), "1.0+2.0i"),
    ("1+2.0i", complex(1, 2), "1.0+2.0i"),
    ("0.5+3/4i", complex(0.5, 0.75), "0.5+0.75i"),
    ("-2.5+0.0i", complex(-2.5, 0.0), "-2.5+0.0i"),
    ("1e2+1.0i", complex(100, 1), "100.0+1.0i"),
    ("1e-2+3e-4i", complex(0.01, 0.0003), "0.01+0.0003i"),
    ("+inf.0+2i", complex(math.inf, 2), "+inf.0+2.0i"),
    ("1.5-0.0i", complex(1.5, -0.0), "1.5-0.0i"),
    # <real R> + i and <real R> - i
    ("1+i", _exact(1, 1), "1+i"),
    ("1-i", _exact(1, -1), "1-i"),
    ("1.5+i", complex(1.5, 1), "1.5+1.0i"),
    # <real R> <infnan> i
    ("3.0+inf.0i", complex(3, math.inf), "3.0+inf.0i"),
    ("1-inf.0i", complex(1, -math.inf), "1.0-inf.0i"),
    ("+inf.0+inf.0i", complex(math.inf, math.inf), "+inf.0+inf.0i"),
    ("-inf.0-inf.0i", complex(-math.inf, -math.inf), "-inf.0-inf.0i"),
    # + <ureal R> i and - <ureal R> i
    ("+2i", _exact(0, 2), "+2i"),
    ("-2i", _exact(0, -2), "-2i"),
    ("+1/2i", _exact(0, Fraction(1, 2)), "+1/2i"),
    ("+2.5i", complex(0, 2.5), "0.0+2.5i"),
    ("0+2i", _exact(0, 2), "+2i"),
    # <infnan> i
    ("+inf.0i", complex(0, math.inf), "0.0+inf.0i"),
    ("-inf.0i", complex(0, -math.inf), "0.0-inf.0i"),
    # + i and - i
    ("+i", _exact(0, 1), "+i"),
    ("-i", _exact(0, -1), "-i"),
    ("0-i", _exact(0, -1), "-i"),
    # an exact zero imaginary part is a real
    ("1+0i", 1, "1"),
    ("1.5+0i", 1.5, "1.5"),
    # <real R> @ <real R>
    ("1@0", 1, "1"),
    ("1@2", complex(math.cos(2), math.sin(2)), "-0.4161468365471424+0.9092974268256817i"),
    (
        "-2@0.5",
        complex(-2 * math.cos(0.5), -2 * math.sin(0.5)),
        "-1.7551651237807455-0.958851077208406i",
    ),
    ("1.5@0", 1.5, "1.5"),
    # prefixes apply to both parts
    ("#d10+11i", _exact(10, 11), "10+11i"),
    ("#x10+11i", _exact(16, 17), "16+17i"),
    ("#xa+bi", _exact(10, 11), "10+11i"),
    ("#o10+11i", _exact(8, 9), "8+9i"),
    ("#b10+11i", _exact(2, 3), "2+3i"),
    ("#e1.5+2.5i", _exact(Fraction(3, 2), Fraction(5, 2)), "3/2+5/2i"),
    ("#e1.0+1.0i", _exact(1, 1), "1+i"),
    ("#i1+2i", complex(1, 2), "1.0+2.0i"),
    ("#i+i", complex(0, 1), "0.0+1.0i"),
    ("#d1.0+1.0i", complex(1, 1), "1.0+1.0i"),
    ("#e1@0", 1, "1"),
]


@pytest.mark.parametrize(("text", "value", "written"), COMPLEX)
def test_complex_numbers_read(text: str, value: object, written: str) -> None:
    got = parse_number(text)
    assert type(got) is type(value)
    assert got == value
    if type(value) is complex:  # the sign of a zero part matters too
        assert math.copysign(1, got.imag) == math.copysign(1, value.imag)


@pytest.mark.parametrize(("text", "value", "written"), COMPLEX)
def test_complex_numbers_written_read_back(text: str, value: object, written: str) -> None:
    assert format_number(value) == written
    back = parse_number(written)
    assert type(back) is type(value) and back == value


NOT_COMPLEX = [
    "1+2",
    "2i",
    "i",
    "1+2ii",
    "1+2i3",
    "1++2i",
    "1+-2i",
    "++i",
    "1e+2i",
    "1.5e+2i",
    "1@",
    "@1",
    "1@2i",
    "1@2@3",
    "#e+inf.0i",
    "#e1+inf.0i",
    "1/0+i",
    "1+/2i",
    "+i+i",
    "1+2j",
    "1+nan.1i",
    "inf.0i",
    "#x1.5+2i",
]


@pytest.mark.parametrize("text", NOT_COMPLEX)
def test_not_complex_numbers(text: str) -> None:
    assert parse_number(text) is None


@pytest.mark.parametrize(
    ("text", "radix", "expected"),
    [
        ("1+10i", 2, (1, 2)),
        ("ff+i", 16, (255, 1)),
        ("-7/2-i", 8, (Fraction(-7, 2), -1)),
    ],
)
def test_complex_numbers_in_a_default_radix(text: str, radix: int, expected: tuple) -> None:
    got = parse_number(text, radix)
    assert (got.re, got.im) == expected
    assert parse_number(format_number(got, radix), radix) == got


def test_inexact_complex_numbers_only_in_radix_10() -> None:
    with pytest.raises(ValueError):
        format_number(complex(1, 2), 2)


# --- exponent markers: R5RS's s f d l read like e (R7RS 7.1.1 accepts only e) --------


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1s2", 100.0),
        ("1S2", 100.0),
        ("1f2", 100.0),
        ("1F2", 100.0),
        ("1d2", 100.0),
        ("1D2", 100.0),
        ("1l2", 100.0),
        ("1L2", 100.0),
        ("1.5d-1", 0.15),
        (".5f1", 5.0),
        ("-2s0", -2.0),
        ("#e1s2", 100),
        ("#e1.5l1", 15),
        ("#i1d1", 10.0),
    ],
)
def test_exponent_markers(text: str, expected: object) -> None:
    got = parse_number(text)
    assert type(got) is type(expected) and got == expected


def test_exponent_markers_are_hex_digits_in_radix_16() -> None:
    assert parse_number("#x1d2") == 0x1D2
    assert parse_number("1f2", 16) == 0x1F2


# --- floats are written the Scheme way -------------------------------------------------


@pytest.mark.parametrize(
    ("value", "written"),
    [
        (1.5e-7, "1.5e-7"),
        (1e21, "1.0e21"),
        (5e-324, "5.0e-324"),
        (1e-5, "1.0e-5"),
        (1.7976931348623157e308, "1.7976931348623157e308"),
        (-2.5e-10, "-2.5e-10"),
        (1e16, "1.0e16"),
        (1e15, "1000000000000000.0"),
        (0.0001, "0.0001"),
        (100.0, "100.0"),
    ],
)
def test_floats_shortest_text_without_plus_or_leading_zeros(value: float, written: str) -> None:
    assert format_number(value) == written
    assert parse_number(written) == value


@pytest.mark.parametrize(
    "text",
    [
        "1" * 100_000 + "x",
        "1" * 100_000 + "i",
        "1+" * 50_000 + "i",
        "1@" * 50_000,
        "+-" * 50_000 + "i",
    ],
)
def test_long_malformed_tokens_are_refused(text: str) -> None:
    # each part of a number is matched once: no pattern may backtrack quadratically
    assert parse_number(text) is None

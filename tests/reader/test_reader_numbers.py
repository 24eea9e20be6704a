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
    "", "+", "-", ".", "..", "...", "abc", "1a", "1+", "i", "2i", "1+2", "1@", "#x", "#e",
    "#x#x1", "#e#i1", "#q1", "1/0", "1/", "/2", "1/2/3", "1.5/2", "1e", "1e+", "e1",
    "#x1.5", "#b2", "#o8", "1_000", "\u0661", "١٢", "#e+inf.0", "#e+nan.0", "+inf.1",
    "inf.0", "1.2.3", " 1", "1 ", "#e1e999999",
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

"""R7RS lexical syntax (SPEC §2, the reader): every category, as (source, datum) tables."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from reader_helpers import C, L, S, read_one, same

from grl.reader import NIL, Symbol, read_all, sym
from grl.reader.exact_complex import ExactComplex

BOOLEANS = [
    ("#t", True),
    ("#f", False),
    ("#true", True),
    ("#false", False),
    ("#T", True),
]


@pytest.mark.parametrize(("source", "expected"), BOOLEANS)
def test_booleans(source: str, expected: bool) -> None:
    assert read_one(source) is expected


NUMBERS = [
    ("0", 0),
    ("42", 42),
    ("-17", -17),
    ("+5", 5),
    ("123456789012345678901234567890", 123456789012345678901234567890),
    ("1.5", 1.5),
    ("-0.25", -0.25),
    (".5", 0.5),
    ("5.", 5.0),
    ("1e3", 1000.0),
    ("1E3", 1000.0),
    ("2.5e-3", 0.0025),
    ("-1e+100", -1e100),
    ("-0.0", -0.0),
    ("1/2", Fraction(1, 2)),
    ("-3/4", Fraction(-3, 4)),
    ("4/2", 2),
    ("0/5", 0),
    ("#e1.5", Fraction(3, 2)),
    ("#e1.0", 1),
    ("#e1e3", 1000),
    ("#e.125", Fraction(1, 8)),
    ("#i1/2", 0.5),
    ("#i3", 3.0),
    ("#x-ff", -255),
    ("#xFF", 255),
    ("#XfF", 255),
    ("#b101", 5),
    ("#o777", 511),
    ("#d99", 99),
    ("#x1/2", Fraction(1, 2)),
    ("#e#x10", 16),
    ("#x#e10", 16),
    ("#i#x10", 16.0),
    ("#x#i10", 16.0),
    ("+inf.0", math.inf),
    ("-inf.0", -math.inf),
    ("#i+inf.0", math.inf),
    # R5RS's exponent markers, and complex numbers (every form: test_reader_numbers.py)
    ("1s2", 100.0),
    ("1L2", 100.0),
    ("1+2i", ExactComplex(1, 2)),
    ("+i", ExactComplex(0, 1)),
    ("-2.5+0.0i", complex(-2.5, 0.0)),
    ("1@0", 1),
    ("#d10+11i", ExactComplex(10, 11)),
]


def test_complex_numbers_in_a_list_keep_their_exactness() -> None:
    items = list(read_one("(1+2i +i -i 3.0+inf.0i +in -ix)"))
    assert [type(x) for x in items] == [
        ExactComplex,
        ExactComplex,
        ExactComplex,
        complex,
        Symbol,
        Symbol,
    ]


@pytest.mark.parametrize(("source", "expected"), NUMBERS)
def test_numbers(source: str, expected: object) -> None:
    value = read_one(source)
    assert type(value) is type(expected)
    assert same(value, expected)


def test_exact_integers_of_any_size() -> None:
    # Beyond Python's default limit of 4300 digits for int <-> str conversion.
    assert read_one("1" + "0" * 5000) == 10**5000
    assert read_one("-" + "7" * 9000) == -7 * (10**9000 - 1) // 9


def test_nan() -> None:
    for source in ("+nan.0", "-nan.0"):
        value = read_one(source)
        assert isinstance(value, float) and math.isnan(value)


def test_negative_zero_keeps_its_sign() -> None:
    assert math.copysign(1.0, read_one("-0.0")) == -1.0
    assert math.copysign(1.0, read_one("#i-0")) == -1.0


def test_numbers_are_never_booleans() -> None:
    assert read_one("1") is not True and type(read_one("1")) is int
    assert read_one("0") is not False and type(read_one("0")) is int


STRINGS = [
    ('""', ""),
    ('"abc"', "abc"),
    ('"a\\x41;b"', "aAb"),
    ('"\\x3bb;"', "\u03bb"),
    ('"\\a\\b\\t\\n\\r"', "\x07\x08\t\n\r"),
    ('"say \\"hi\\""', 'say "hi"'),
    ('"back\\\\slash"', "back\\slash"),
    ('"pipe \\| ok"', "pipe | ok"),
    ('"line \\\n   continued"', "line continued"),
    ('"line \\  \t\n\t  continued"', "line continued"),
    ('"crlf \\\r\n  continued"', "crlf continued"),
    ('"two\nlines"', "two\nlines"),
    ('"#| not a comment |#"', "#| not a comment |#"),
    ('"; not a comment"', "; not a comment"),
    ('"unicode \u00e9\u4e2d\U0001f600"', "unicode \u00e9\u4e2d\U0001f600"),
]


@pytest.mark.parametrize(("source", "expected"), STRINGS)
def test_strings(source: str, expected: str) -> None:
    assert same(read_one(source), S(expected))


def test_each_string_is_a_fresh_mutable_string() -> None:
    a, b = read_all('"x" "x"')
    assert a is not b and a.s == b.s == "x"


CHARACTERS = [
    ("#\\a", "a"),
    ("#\\A", "A"),
    ("#\\(", "("),
    ("#\\)", ")"),
    ("#\\;", ";"),
    ('#\\"', '"'),
    ("#\\|", "|"),
    ("#\\#", "#"),
    ("#\\\\", "\\"),
    ("#\\ ", " "),
    ("#\\x", "x"),
    ("#\\x41", "A"),
    ("#\\x3bb", "\u03bb"),
    ("#\\x3BB", "\u03bb"),
    ("#\\\u03bb", "\u03bb"),
    ("#\\alarm", "\x07"),
    ("#\\backspace", "\x08"),
    ("#\\delete", "\x7f"),
    ("#\\escape", "\x1b"),
    ("#\\newline", "\n"),
    ("#\\null", "\x00"),
    ("#\\return", "\r"),
    ("#\\space", " "),
    ("#\\tab", "\t"),
]


@pytest.mark.parametrize(("source", "expected"), CHARACTERS)
def test_characters(source: str, expected: str) -> None:
    assert same(read_one(source), C(expected))


def test_character_followed_by_a_delimiter() -> None:
    assert same(read_one("(#\\a)"), L(C("a")))
    assert same(read_one("(#\\))"), L(C(")")))
    assert same(read_one("(#\\( #\\space)"), L(C("("), C(" ")))


IDENTIFIERS = [
    ("x", "x"),
    ("lambda", "lambda"),
    ("list->vector", "list->vector"),
    ("set-car!", "set-car!"),
    ("<=?", "<=?"),
    ("a.b", "a.b"),
    ("x1+y@z", "x1+y@z"),
    ("!$%&*/:<=>?^_~", "!$%&*/:<=>?^_~"),
    ("+", "+"),
    ("-", "-"),
    ("...", "..."),
    ("->x", "->x"),
    ("+a", "+a"),
    ("-a", "-a"),
    ("+.a", "+.a"),
    (".foo", ".foo"),
    ("+in", "+in"),  # +i is a number (the imaginary unit); +in is not
    ("\u03bb", "\u03bb"),
    ("Hello", "Hello"),  # case-sensitive
    ("|two words|", "two words"),
    ("||", ""),
    ("|a\\x41;b|", "aAb"),
    ("|piped with spaces and \\x41; escapes|", "piped with spaces and A escapes"),
    ("|a\\|b|", "a|b"),
    ("|tab\\tnewline\\n|", "tab\tnewline\n"),
    ("|(not a list)|", "(not a list)"),
    ("a#b", "a#b"),
]


@pytest.mark.parametrize(("source", "expected"), IDENTIFIERS)
def test_identifiers(source: str, expected: str) -> None:
    value = read_one(source)
    assert type(value) is Symbol
    assert value is sym(expected)


def test_symbols_are_interned() -> None:
    a, b, c = read_all("foo foo |foo|")
    assert a is b is c


def test_case_folding_directives() -> None:
    assert read_all("Abc #!fold-case Abc #\\SPACE |Abc| #!no-fold-case Abc") == [
        sym("Abc"),
        sym("abc"),
        C(" "),
        sym("Abc"),
        sym("Abc"),
    ]


ABBREVIATIONS = [
    ("'x", ("quote", "x")),
    ("`x", ("quasiquote", "x")),
    (",x", ("unquote", "x")),
    (",@x", ("unquote-splicing", "x")),
    ("'(a b)", ("quote", ("a", "b"))),
    ("''a", ("quote", ("quote", "a"))),
    ("' x", ("quote", "x")),
    ("'#;skipped x", ("quote", "x")),
    ("`(a ,b ,@c)", ("quasiquote", ("a", ("unquote", "b"), ("unquote-splicing", "c")))),
]


@pytest.mark.parametrize(("source", "expected"), ABBREVIATIONS)
def test_abbreviations(source: str, expected: tuple) -> None:
    assert same(read_one(source), L(*expected))


LISTS = [
    ("()", NIL),
    ("( )", NIL),
    ("(a)", L("a")),
    ("(a b c)", L("a", "b", "c")),
    ("(a . b)", L("a", tail=sym("b"))),
    ("(a b . c)", L("a", "b", tail=sym("c"))),
    ("(a . (b c))", L("a", "b", "c")),
    ("(a . ())", L("a")),
    ("((a) (b (c)))", L(("a",), ("b", ("c",)))),
    ("(a .b)", L("a", ".b")),
    ("(1 .5)", L(1, 0.5)),
    ("(a .. b)", L("a", "..", "b")),
    ('("s" #\\c 1.5 #t)', L(S("s"), C("c"), 1.5, True)),
    ("(a;comment\nb)", L("a", "b")),
    ("(a . #;x b)", L("a", tail=sym("b"))),
    ("(a . b #;c)", L("a", tail=sym("b"))),
    ('(a"b")', L("a", S("b"))),
    ("(a'b)", L("a", ("quote", "b"))),
]


@pytest.mark.parametrize(("source", "expected"), LISTS)
def test_lists(source: str, expected: object) -> None:
    assert same(read_one(source), expected)


VECTORS = [
    ("#()", []),
    ("#(1 2)", [1, 2]),
    ("#(a #(b) (c))", [sym("a"), [sym("b")], L("c")]),
    ("#(1 #;2 3)", [1, 3]),
    ("#u8()", bytearray()),
    ("#u8(1 2 255)", bytearray([1, 2, 255])),
    ("#u8(0 #;300 #xff)", bytearray([0, 255])),
]


@pytest.mark.parametrize(("source", "expected"), VECTORS)
def test_vectors_and_bytevectors(source: str, expected: object) -> None:
    value = read_one(source)
    assert type(value) is type(expected)
    assert same(value, expected)


COMMENTS = [
    ("; a line comment\nx", [sym("x")]),
    ("x ; trailing", [sym("x")]),
    ("#| block |# x", [sym("x")]),
    ("#| a #| nested |# b |# x", [sym("x")]),
    ("#|#|#||#|#|# x", [sym("x")]),
    ("#| multi\nline\n|# x", [sym("x")]),
    ('#| "|# x', [sym("x")]),  # strings are not special inside block comments
    ("a#| glued |#b", [sym("a"), sym("b")]),
    ("#;(skipped) x", [sym("x")]),
    ("#; (skipped) x", [sym("x")]),
    ("#;#;a b c", [sym("c")]),
    ("#; #; a b c", [sym("c")]),
    ("(a #; #; b c d)", [L("a", "d")]),
    ("#;'a b", [sym("b")]),
    ("#;#(1 2) x", [sym("x")]),
    ("#;#| block |# a b", [sym("b")]),
    ("(#;a)", [NIL]),
    ("#; a", []),  # only complete when followed by the datum
    ("", []),
    ("   \n\t ", []),
    ("; only a comment", []),
    ("#| only |#", []),
]


@pytest.mark.parametrize(("source", "expected"), COMMENTS)
def test_comments(source: str, expected: list) -> None:
    data = read_all(source)
    assert len(data) == len(expected)
    assert all(same(a, b) for a, b in zip(data, expected))


def test_datum_labels_share_structure() -> None:
    a = read_one("(#0=(x y) #0#)")
    assert a.car is a.cdr.car


def test_datum_labels_make_circular_lists() -> None:
    a = read_one("#0=(a b . #0#)")
    assert a.car is sym("a") and a.cdr.car is sym("b") and a.cdr.cdr is a


def test_datum_labels_inside_vectors_and_quotes() -> None:
    v = read_one("#1=#(1 #1#)")
    assert v[1] is v
    q = read_one("#2='(x . #2#)")
    assert q.cdr.car.cdr is q


def test_nested_datum_labels() -> None:
    a = read_one("#0=(#1=(a . #1#) . #0#)")
    assert a.cdr is a and a.car.cdr is a.car


def test_top_level_forms() -> None:
    data = read_all("(define x 1)\n(display x)\n")
    assert same(data[0], L("define", "x", 1))
    assert same(data[1], L("display", "x"))

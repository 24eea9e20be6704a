"""The printer: write, write-shared, write-simple and display (R7RS 6.13.3)."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest
from reader_helpers import C, L, S

from grl.reader import EOF, NIL, UNSPECIFIED, Pair, read_all, sym
from grl.reader.printer import (
    display_string,
    write_shared_string,
    write_simple_string,
    write_string,
)

# (datum, write, display)
TABLE = [
    (True, "#t", "#t"),
    (False, "#f", "#f"),
    (0, "0", "0"),
    (-12, "-12", "-12"),
    (Fraction(1, 2), "1/2", "1/2"),
    (1.0, "1.0", "1.0"),
    (-0.0, "-0.0", "-0.0"),
    (1e100, "1.0e100", "1.0e100"),
    (1.5e-7, "1.5e-7", "1.5e-7"),
    (5e-324, "5.0e-324", "5.0e-324"),
    (complex(1, 2), "1.0+2.0i", "1.0+2.0i"),
    (complex(0.0, -math.inf), "0.0-inf.0i", "0.0-inf.0i"),
    (math.inf, "+inf.0", "+inf.0"),
    (-math.inf, "-inf.0", "-inf.0"),
    (math.nan, "+nan.0", "+nan.0"),
    (NIL, "()", "()"),
    (sym("abc"), "abc", "abc"),
    (sym("two words"), "|two words|", "two words"),
    (sym(""), "||", ""),
    (sym("1+"), "|1+|", "1+"),
    (sym("+inf.0"), "|+inf.0|", "+inf.0"),
    # symbols that would read as numbers, or start like +inf.0 / +nan.0, get bars
    (sym("+i"), "|+i|", "+i"),
    (sym("-i"), "|-i|", "-i"),
    (sym("1+2i"), "|1+2i|", "1+2i"),
    (sym("+2i"), "|+2i|", "+2i"),
    (sym("1@2"), "|1@2|", "1@2"),
    (sym("+NaN.0"), "|+NaN.0|", "+NaN.0"),
    (sym("+NaN.0abc"), "|+NaN.0abc|", "+NaN.0abc"),
    (sym("-inf.0x"), "|-inf.0x|", "-inf.0x"),
    (sym("+in"), "+in", "+in"),
    (sym("-ix"), "-ix", "-ix"),
    (sym("\\123"), "|\\\\123|", "\\123"),
    (sym("."), "|.|", "."),
    (sym("..."), "...", "..."),
    (sym("->x"), "->x", "->x"),
    (sym("+"), "+", "+"),
    (sym("a|b"), "|a\\|b|", "a|b"),
    (sym("a\\b"), "|a\\\\b|", "a\\b"),
    (sym("new\nline"), "|new\\nline|", "new\nline"),
    (sym("Hi"), "Hi", "Hi"),
    (sym("\u03bb"), "\u03bb", "\u03bb"),
    (sym("#foo"), "|#foo|", "#foo"),
    (S("abc"), '"abc"', "abc"),
    (S('say "hi"'), '"say \\"hi\\""', 'say "hi"'),
    (S("a\\b"), '"a\\\\b"', "a\\b"),
    (S("tab\there\nnl"), '"tab\\there\\nnl"', "tab\there\nnl"),
    (S("\x07\x08\r"), '"\\a\\b\\r"', "\x07\x08\r"),
    (S("nul\x00 del\x7f"), '"nul\\x0; del\\x7f;"', "nul\x00 del\x7f"),
    (S("\u00e9\u4e2d"), '"\u00e9\u4e2d"', "\u00e9\u4e2d"),
    (C("a"), "#\\a", "a"),
    (C(" "), "#\\space", " "),
    (C("\n"), "#\\newline", "\n"),
    (C("\t"), "#\\tab", "\t"),
    (C("\x00"), "#\\null", "\x00"),
    (C("\x7f"), "#\\x7f", "\x7f"),
    (C("\x01"), "#\\x1", "\x01"),
    (C("("), "#\\(", "("),
    (C("\u03bb"), "#\\\u03bb", "\u03bb"),
    (L("a", "b"), "(a b)", "(a b)"),
    (L("a", tail=sym("b")), "(a . b)", "(a . b)"),
    (L("a", "b", tail=5), "(a b . 5)", "(a b . 5)"),
    (L(S("s"), C("c")), '("s" #\\c)', "(s c)"),
    (L(("a",), ()), "((a) ())", "((a) ())"),
    (L("quote", "x"), "(quote x)", "(quote x)"),
    ([1, S("x"), [True]], '#(1 "x" #(#t))', "#(1 x #(#t))"),
    ([], "#()", "#()"),
    (bytearray([1, 2, 255]), "#u8(1 2 255)", "#u8(1 2 255)"),
    (bytearray(), "#u8()", "#u8()"),
    (UNSPECIFIED, "#<unspecified>", "#<unspecified>"),
    (EOF, "#<eof>", "#<eof>"),
]


@pytest.mark.parametrize(("datum", "written", "displayed"), TABLE)
def test_write_and_display(datum: object, written: str, displayed: str) -> None:
    assert write_string(datum) == written
    assert display_string(datum) == displayed


def test_circular_list_gets_a_label() -> None:
    (a,) = read_all("#0=(a b . #0#)")
    assert write_string(a) == "#0=(a b . #0#)"
    assert display_string(a) == "#0=(a b . #0#)"


def test_circular_car_and_vector() -> None:
    p = Pair(1, NIL)
    p.car = p
    assert write_string(p) == "#0=(#0#)"
    v: list = [1, 2]
    v.append(v)
    assert write_string(v) == "#0=#(1 2 #0#)"


def test_write_labels_only_cycles_write_shared_labels_sharing() -> None:
    shared = L("x")
    datum = L(shared, shared)
    assert write_string(datum) == "((x) (x))"
    assert write_shared_string(datum) == "(#0=(x) #0#)"
    assert write_simple_string(datum) == "((x) (x))"


def test_shared_tail_inside_a_list() -> None:
    tail = L("b", "c")
    datum = Pair(tail, Pair(sym("a"), tail))
    assert write_shared_string(datum) == "(#0=(b c) a . #0#)"


def test_labels_read_back() -> None:
    (a,) = read_all("#0=(1 #1=(2 . #1#) . #0#)")
    text = write_string(a)
    (b,) = read_all(text)
    assert write_string(b) == text


class Signal:
    def scheme_repr(self) -> str:
        return "#{signal 17 front}"


def _named() -> None:
    pass


_named.scheme_name = "car"  # type: ignore[attr-defined]


def test_non_data_objects() -> None:
    assert write_string(Signal()) == "#{signal 17 front}"
    assert write_string(_named) == "#<procedure car>"
    assert write_string(len) == "#<procedure>"
    assert write_string(lambda: 1) == "#<procedure>"
    assert write_string(L(Signal(), 1)) == "(#{signal 17 front} 1)"
    assert write_string(object()) == "#<python object>"
    assert write_string(None) == "#<python NoneType>"
    assert write_string(1 + 2j) == "1.0+2.0i"
    assert read_all(write_string(1 + 2j))[0] == 1 + 2j  # complex numbers read back


@pytest.mark.parametrize("text", ["|+i|", "|-i|", "|+NaN.0abc|", "|\\\\123|", "|1+2i|"])
def test_symbols_that_look_like_numbers_round_trip(text: str) -> None:
    from grl.reader import Symbol

    datum = read_all(text)[0]
    assert type(datum) is Symbol
    assert write_string(datum) == text
    assert read_all(write_string(datum))[0] is datum


def test_exact_complex_numbers_are_written_exactly() -> None:
    from grl.reader.exact_complex import ExactComplex

    assert write_string(L(ExactComplex(0, 2), ExactComplex(Fraction(1, 2), -1))) == "(+2i 1/2-i)"


def test_numpy_arrays_are_vectors_and_scalars_are_values() -> None:
    np = pytest.importorskip("numpy")
    assert write_string(np.array([1.0, 2.5])) == "#(1.0 2.5)"
    assert write_string(np.array([1, 2])) == "#(1 2)"
    assert write_string(np.array([True, False])) == "#(#t #f)"
    assert write_string(np.array([[1, 2], [3, 4]])) == "#(#(1 2) #(3 4))"
    assert write_string(np.float64(2.5)) == "2.5"
    assert write_string(np.int64(7)) == "7"
    assert write_string(np.bool_(True)) == "#t"
    assert write_string(L(np.float64(1.0))) == "(1.0)"


@pytest.mark.slow  # starts a Python process
def test_numpy_is_not_imported_by_the_printer() -> None:
    import subprocess
    import sys

    code = (
        "import sys; from grl.reader.printer import write_string; "
        "write_string([1, 2.5]); print('numpy' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "False", out.stderr


@pytest.mark.slow  # a long computation: in CI, not in the fast tier
def test_long_list_does_not_recurse() -> None:
    from grl.reader import make_list

    datum = make_list(range(100_000))
    text = write_string(datum)
    assert text.startswith("(0 1 2 ") and text.endswith(" 99999)")
    assert len(display_string(datum)) == len(text)


def test_deep_nesting_does_not_recurse() -> None:
    datum: object = NIL
    for _ in range(10_000):
        datum = Pair(datum, NIL)
    text = write_string(datum)
    assert text == "(" * 10_000 + "()" + ")" * 10_000
    vector: list = []
    for _ in range(10_000):
        vector = [vector]
    assert write_string(vector) == "#(" * 10_000 + "#()" + ")" * 10_000

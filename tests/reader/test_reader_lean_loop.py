"""The lean loop over Lark's table (grl/reader/lalr.py) reads what Lark's own loop reads.

Every datum and every span is compared, pairs' element spans included, on text that
uses each kind of datum; text with an error is left to Lark, whose message stays.
"""

from __future__ import annotations

import pytest

from grl.errors import GrlSyntaxError
from grl.reader import Pair, read_located
from grl.reader.printer import write_string
from grl.reader.reader import _parser

TEXT = """(define-signal x (+ a 1.5)) ; a comment
#| a block #| nested |# comment |# (a b . c) #(1 #t #f) #u8(1 2)
'q `(1 ,x ,@y) "a string\\n" #\\a #\\space |odd symbol| 1/2 -3 +inf.0 1+2i
#;(skipped datum) #0=(a . #0#) #!fold-case (MiXeD Case)
"""


def _spans(datum: object, out: list) -> list:
    while type(datum) is Pair:  # every pair's span and its element's, in order
        out.append((str(datum.span), datum.span.end_line, datum.span.end_col))
        out.append(str(datum.car_span))
        if type(datum.car) is Pair:
            _spans(datum.car, out)
        datum = datum.cdr
        if len(out) > 200:  # the circular list
            break
    return out


def _read(lean: bool, text: str) -> list:
    parser = _parser()
    parser.builder.reset("<lean>")
    data = parser.loop.parse(text) if lean else parser.lark.parse(text)
    parser.builder.finish()
    return [(write_string(d), str(s), _spans(d, [])) for d, s in data]


def test_the_lean_loop_reads_what_lark_reads() -> None:
    assert _parser().loop is not None
    lean = _read(True, TEXT)
    assert lean == _read(False, TEXT)
    assert [text for text, _, _ in lean][:2] == ["(define-signal x (+ a 1.5))", "(a b . c)"]
    assert _read(True, "") == _read(False, "") == []


@pytest.mark.parametrize(
    ("text", "message", "where"),
    [
        ("(a (b c)", "unclosed '(' opened at 1:1", "<t>:1:1"),
        ("(a))", "unexpected ')'", "<t>:1:4"),
        ("(1 . 2 3)", "'.' must be followed by exactly one datum", "<t>:1:8"),
        ("(x 1/0)", "division by zero in 1/0", "<t>:1:4"),
    ],
)
def test_an_error_is_lark_s_as_before(text: str, message: str, where: str) -> None:
    with pytest.raises(GrlSyntaxError) as e:
        read_located(text, "<t>")
    assert message in str(e.value)
    assert str(e.value.span) == where
    assert read_located("(ok)", "<t>")[0][1].col == 1  # the builder is left clean

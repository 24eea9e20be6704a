"""Source positions (SPEC §2: every datum read from a file carries its start and end).

Convention (grl.source): 1-based lines and columns, end exclusive. Every pair of a
list gets `span` (its element to the closing paren; the first pair: the whole list)
and `car_span` (its element). Sources start with a newline so that line 1 is never
right by accident.
"""

from __future__ import annotations

import pytest

from grl.reader import read_located
from grl.source import Span

SRC = "spans.grl"


def at(line: int, col: int, end_line: int, end_col: int) -> Span:
    return Span(SRC, line, col, end_line, end_col)


def first(text: str) -> tuple[object, Span]:
    return read_located(text, SRC)[0]


def test_a_definition_spans_every_pair_and_atom() -> None:
    text = "\n(define (f x)\n  (+ x 10))"
    datum, span = first(text)
    assert span == at(2, 1, 3, 12)
    assert datum.span == at(2, 1, 3, 12)
    assert datum.car_span == at(2, 2, 2, 8)  # define
    second = datum.cdr
    assert second.span == at(2, 9, 3, 12)
    assert second.car_span == at(2, 9, 2, 14)  # (f x)
    assert second.car.span == at(2, 9, 2, 14)
    assert second.car.cdr.car_span == at(2, 12, 2, 13)  # x
    third = second.cdr
    assert third.span == at(3, 3, 3, 12)
    body = third.car
    assert body.span == at(3, 3, 3, 11)
    assert [p.car_span for p in (body, body.cdr, body.cdr.cdr)] == [
        at(3, 4, 3, 5),
        at(3, 6, 3, 7),
        at(3, 8, 3, 10),
    ]


TOP_LEVEL = [
    ("\nfoo", at(2, 1, 2, 4)),
    ("\n  42", at(2, 3, 2, 5)),
    ("\n\n   -1.5e3 ", at(3, 4, 3, 10)),
    ('\n"two\nlines"', at(2, 1, 3, 7)),
    ("\n|a b|", at(2, 1, 2, 6)),
    ("\n#\\space", at(2, 1, 2, 8)),
    ("\n#t", at(2, 1, 2, 3)),
    ("\n#(1 2)", at(2, 1, 2, 7)),
    ("\n#u8(1)", at(2, 1, 2, 7)),
    ("\n'x", at(2, 1, 2, 3)),
    ("\n,@ x", at(2, 1, 2, 5)),
    ("\n#0=(a)", at(2, 1, 2, 7)),
    ("\n#| c |# x", at(2, 9, 2, 10)),
    ("\n#| a\nb |# x", at(3, 6, 3, 7)),
    ("\n#;(a\nb) x", at(3, 4, 3, 5)),
    ("\n; note\n  x", at(3, 3, 3, 4)),
    ("\n\u03bb\u03bb x", at(2, 4, 2, 5)),  # columns count characters
    ("\n\tx", at(2, 2, 2, 3)),  # a tab is one column
    ("\r\n(a)", at(2, 1, 2, 4)),
]


@pytest.mark.parametrize(("text", "expected"), TOP_LEVEL)
def test_top_level_datum_spans(text: str, expected: Span) -> None:
    located = read_located(text, SRC)
    assert located[-1][1] == expected


def test_each_top_level_datum_has_its_own_span() -> None:
    spans = [span for _, span in read_located("\n(a)\n  (b c)\nd", SRC)]
    assert spans == [at(2, 1, 2, 4), at(3, 3, 3, 8), at(4, 1, 4, 2)]


def test_dotted_list_spans() -> None:
    datum, span = first("\n(a b . c)")
    assert span == datum.span == at(2, 1, 2, 10)
    assert datum.car_span == at(2, 2, 2, 3)
    assert datum.cdr.span == at(2, 4, 2, 10)
    assert datum.cdr.car_span == at(2, 4, 2, 5)
    assert datum.cdr.cdr.name == "c"


def test_quote_abbreviation_spans() -> None:
    datum, span = first("\n  'foo")
    assert span == datum.span == at(2, 3, 2, 7)
    assert datum.car.name == "quote"
    assert datum.car_span == at(2, 3, 2, 4)  # the ' itself
    assert datum.cdr.span == datum.cdr.car_span == at(2, 4, 2, 7)


def test_quoted_list_inside_a_list() -> None:
    datum, _ = first("\n(f '(1 2))")
    quoted = datum.cdr.car
    assert datum.cdr.car_span == at(2, 4, 2, 10)
    assert quoted.span == at(2, 4, 2, 10)
    assert quoted.cdr.car.span == at(2, 5, 2, 10)
    assert quoted.cdr.car.cdr.car_span == at(2, 8, 2, 9)


def test_vector_element_of_a_list() -> None:
    datum, _ = first("\n(v #(1 2) x)")
    assert datum.cdr.car_span == at(2, 4, 2, 10)
    assert datum.cdr.cdr.car_span == at(2, 11, 2, 12)


def test_spans_after_multiline_string_and_comments() -> None:
    text = '\n(display "a\nb") ; note\n#| block\n |# (x)'
    (first_datum, s1), (second, s2) = read_located(text, SRC)
    assert s1 == at(2, 1, 3, 4)
    assert first_datum.cdr.car_span == at(2, 10, 3, 3)
    assert s2 == at(5, 5, 5, 8)
    assert second.car_span == at(5, 6, 5, 7)


def test_pairs_made_at_run_time_have_no_spans() -> None:
    from grl.reader import Pair

    p = Pair(1, 2)
    assert p.span is None and p.car_span is None


def test_the_fast_span_maker_makes_ordinary_spans() -> None:
    from grl.reader.builder import make_span

    made = make_span(SRC, 1, 2, 3, 4)
    assert type(made) is Span
    assert made == at(1, 2, 3, 4) and hash(made) == hash(at(1, 2, 3, 4))
    with pytest.raises(AttributeError):
        made.line = 5  # type: ignore[misc]  # still frozen

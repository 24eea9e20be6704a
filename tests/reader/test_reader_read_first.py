"""read_first (for Scheme's `read` on ports) and reading pathological input."""

from __future__ import annotations

import pytest
from reader_helpers import L, same

from grl.errors import GrlSyntaxError, IncompleteInput
from grl.reader import EOF, NIL, Pair, read_all, sym
from grl.reader.reader import read_first

FIRST = [
    ("x", sym("x"), 1),
    ("  x y", sym("x"), 3),
    ("(a b) c", L("a", "b"), 5),
    ("(a b)", L("a", "b"), 5),
    ("'x y", L("quote", "x"), 2),
    ("' x", L("quote", "x"), 3),
    ("''(x) y", L("quote", ("quote", ("x",))), 5),
    ("#;a b c", sym("b"), 5),
    ("#; #; a b c", sym("c"), 11),
    ("#;'a b", sym("b"), 6),
    ("'#;a b c", L("quote", "b"), 6),
    ("; comment\n#| block |# 42 rest", 42, 24),
    ("#(1 (2)) x", [1, L(2)], 8),
    ("#u8(1 2)", bytearray([1, 2]), 8),
    ('"str" x', None, 5),
    ("#0=(a . #0#) b", None, 12),
    ("x )))", sym("x"), 1),  # what follows the first datum is not examined
    ("x (((", sym("x"), 1),
    ('x "unclosed', sym("x"), 1),
    ("x #| unclosed", sym("x"), 1),
    ("(a) #(1 . 2)", L("a"), 3),
    ("x [", sym("x"), 1),
    ("x #!bogus", sym("x"), 1),
]


@pytest.mark.parametrize(("text", "expected", "end"), FIRST)
def test_read_first(text: str, expected: object, end: int) -> None:
    datum, offset = read_first(text, "<port>")
    assert offset == end
    if expected is not None:
        assert same(datum, expected)


def test_read_first_string_and_labels() -> None:
    datum, _ = read_first('"str" x')
    assert datum.s == "str"
    datum, _ = read_first("#0=(a . #0#) b")
    assert datum.cdr is datum


@pytest.mark.parametrize("text", ["", "   ", "; only a comment", "#| c |#  ", "#;x", "#; (a b)"])
def test_read_first_at_end(text: str) -> None:
    assert read_first(text) == (EOF, len(text))


def test_read_first_successive_reads() -> None:
    text = '(define x 1) \'y #;z "s" '
    out = []
    pos = 0
    while True:
        datum, end = read_first(text[pos:])
        if datum is EOF:
            break
        out.append(datum)
        pos += end
    assert len(out) == 3 and same(out[0], L("define", "x", 1))


@pytest.mark.parametrize(
    ("text", "incomplete"),
    [
        ("(a b", True),
        ('"abc', True),
        ("'", True),
        ("#;", True),
        ("#| x", True),
        ("#\\", True),
        (")", False),
        ("(a . )", False),
        ("#(1 . 2)", False),
        ("[x]", False),
        ("#\\foo x", False),
        ("#!bogus x", False),
    ],
)
def test_read_first_errors(text: str, incomplete: bool) -> None:
    with pytest.raises(GrlSyntaxError) as info:
        read_first(text, "<port>")
    assert isinstance(info.value, IncompleteInput) is incomplete
    assert info.value.span is not None and info.value.span.source == "<port>"


def test_many_open_parens_are_incomplete() -> None:
    with pytest.raises(IncompleteInput):
        read_all("(" * 100_000)


def test_many_close_parens_are_an_error() -> None:
    with pytest.raises(GrlSyntaxError):
        read_all(")" * 100_000)


def test_deep_closed_nesting_reads() -> None:
    depth = 5000
    (datum,) = read_all("(" * depth + "x" + ")" * depth)
    for _ in range(depth - 1):
        assert type(datum) is Pair and datum.cdr is NIL
        datum = datum.car
    assert same(datum, L("x"))


def test_deep_vectors_and_quotes_read() -> None:
    (v,) = read_all("#(" * 5000 + ")" * 5000)
    for _ in range(4999):
        v = v[0]
    assert v == []
    (q,) = read_all("'" * 5000 + "x")
    for _ in range(5000):
        q = q.cdr.car
    assert q is sym("x")


def test_long_flat_list_reads() -> None:
    (datum,) = read_all("(" + " ".join(["x"] * 20_000) + ")")
    assert sum(1 for _ in datum) == 20_000


def test_reading_in_threads() -> None:
    from concurrent.futures import ThreadPoolExecutor

    texts = [f'(a {i} #0=(b . #0#) "{i}")' * 50 for i in range(8)]
    with ThreadPoolExecutor(4) as pool:
        results = list(pool.map(lambda t: len(read_all(t, f"<t{t[3]}>")), texts * 4))
    assert results == [50] * 32


def test_reading_leaves_the_garbage_collector_as_it_was() -> None:
    import gc

    assert gc.isenabled()
    read_all("(a b)")
    with pytest.raises(GrlSyntaxError):
        read_all("(a . )")
    assert gc.isenabled()
    gc.disable()
    try:
        read_all("(a)")
        assert not gc.isenabled()
    finally:
        gc.enable()

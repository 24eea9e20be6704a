"""Properties (DESIGN.md, reliability): printing and re-reading any datum gives an equal
datum, and no text makes the reader raise anything but its own errors."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from grl.errors import GrlSyntaxError, IncompleteInput
from grl.reader import EOF, NIL, Char, MString, Pair, equal, make_list, read_all, sym
from grl.reader.exact_complex import rectangular
from grl.reader.printer import write_shared_string, write_string
from grl.reader.reader import read_first

# Property tests over thousands of generated data: in CI, not in the fast tier.
pytestmark = pytest.mark.slow

# Budget: all hypothesis tests here together stay under about 20 s.
ROUND_TRIP = settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
PROPERTY = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

ODD_NAMES = [
    "",
    ".",
    "..",
    "...",
    "+",
    "-",
    "->x",
    "1+",
    "+1",
    "-inf.0",
    "+nan.0",
    "a b",
    "|",
    "\\",
    "#t",
    "#foo",
    "a;b",
    "(",
    ")",
    "'",
    '"',
    "\n",
    "\x00",
    "\u03bb",
    "+i",
    ".5",
    "a.b",
    "@",
    ",@",
    "#|",
    "|#",
    "[x]",
    "\u3000",
    "\x85",
    "-i",
    "+NaN.0abc",
    "\\123",
    "1+2i",
    "+inf.0i",
    "1@2",
    "+2i",
    "-nan.0x",
]

exact_rationals = st.fractions(max_denominator=10**6).map(
    lambda q: q.numerator if q.denominator == 1 else q
)
atoms = st.one_of(
    st.integers(),
    st.integers(min_value=-(10**40), max_value=10**40),
    exact_rationals,
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -0.0, 1e100, 5e-324, float("inf"), float("-inf")]),
    st.builds(complex, st.floats(), st.floats()),  # inexact complex numbers
    st.builds(rectangular, exact_rationals, exact_rationals),  # exact ones (or reals)
    st.text().map(MString),
    st.characters(exclude_categories=("Cs",)).map(Char),  # chars are scalar values: no surrogates
    st.text().map(sym),
    st.sampled_from(ODD_NAMES).map(sym),
    st.booleans(),
    st.just(NIL),
    st.binary(max_size=8).map(bytearray),
)


def _compound(children: st.SearchStrategy) -> st.SearchStrategy:
    return st.one_of(
        st.lists(children, max_size=5).map(make_list),
        st.tuples(st.lists(children, min_size=1, max_size=4), children).map(
            lambda parts: make_list(parts[0], parts[1])
        ),
        st.lists(children, max_size=5),  # vectors
    )


data = st.recursive(atoms, _compound, max_leaves=25)


@ROUND_TRIP
@given(data)
def test_write_then_read_gives_an_equal_datum(datum: object) -> None:
    text = write_string(datum)
    back = read_all(text)
    assert len(back) == 1, text
    assert equal(back[0], datum), text  # equal? treats +nan.0 as eqv? to itself


@PROPERTY
@given(data)
def test_write_shared_then_read_gives_an_equal_datum(datum: object) -> None:
    shared = make_list([datum, datum])  # something to label
    back = read_all(write_shared_string(shared))
    assert equal(back[0], shared)
    if isinstance(datum, (list, Pair)):
        assert back[0].car is back[0].cdr.car  # the sharing itself came back


@PROPERTY
@given(st.lists(data, max_size=4))
def test_read_first_walks_through_written_data(items: list) -> None:
    text = " ".join(write_string(x) for x in items)
    pos, out = 0, []
    while True:
        datum, end = read_first(text[pos:])
        if datum is EOF:
            break
        out.append(datum)
        pos += end
    assert len(out) == len(items)
    assert all(equal(a, b) for a, b in zip(out, items))


def _reads_or_raises_only_reader_errors(text: str) -> None:
    try:
        read_all(text, "<fuzz>")
    except GrlSyntaxError as e:
        assert e.message and "\n" not in e.message
        e.format()  # formatting an error must not fail either
    try:
        read_first(text, "<fuzz>")
    except GrlSyntaxError:
        pass


LEXICAL_ALPHABET = "()[]{}#|;\\\"'`,@.xe1/0 \n\tu8abtfr!-+=<>:λ"
FUZZ = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@FUZZ
@given(st.text())
def test_fuzz_any_text(text: str) -> None:
    _reads_or_raises_only_reader_errors(text)


@FUZZ
@given(st.text(alphabet=LEXICAL_ALPHABET, max_size=60))
def test_fuzz_dense_lexical_text(text: str) -> None:
    _reads_or_raises_only_reader_errors(text)


PROGRAM = r"""
;; a small GRL program
(define-signal front (vector-min (vector-region-circular sonar 15 3)))
(define-signal blocked? (< front 500)) ; mm
#| block #| nested |# comment |#
(define-action (drive (target 0) (speed 300.5))
  (terminate-when (>= odometer target))
  (rt-vector 0.0 speed))
(define-plan (patrol (laps 2))
  (let ((i 0) (name "patrol \"one\"\n") (c #\space) (h #x-ff) (q 1/3) (e #e1.5))
    (while (< i laps) (drive (+ odometer 1000)) (sleep 500) (set! i (+ i 1)))
    `(done ,i ,@(list 'a |odd sym|) #(1 2) #u8(0 255) #;skipped #0=(x . #0#))))
"""
MUTATION_CHARS = "()\"#|;\\'`,@.[ \n"


@st.composite
def mutated_programs(draw: st.DrawFn) -> str:
    text = PROGRAM
    for _ in range(draw(st.integers(min_value=1, max_value=4))):
        pos = draw(st.integers(min_value=0, max_value=len(text)))
        if draw(st.booleans()) and pos < len(text):
            length = draw(st.integers(min_value=1, max_value=3))
            text = text[:pos] + text[pos + length :]
        else:
            text = text[:pos] + draw(st.sampled_from(MUTATION_CHARS)) + text[pos:]
    return text


def test_the_fuzzed_program_itself_reads() -> None:
    assert len(read_all(PROGRAM)) == 4


@FUZZ
@given(mutated_programs())
def test_fuzz_mutated_program(text: str) -> None:
    _reads_or_raises_only_reader_errors(text)


@pytest.mark.parametrize("cut", [i for i, ch in enumerate(PROGRAM) if ch in " \n"])
def test_cutting_the_program_inside_a_list_is_incomplete(cut: int) -> None:
    # A REPL relies on this: text cut at a space is either complete or incomplete,
    # never wrong. No string, character or comment of PROGRAM holds a paren, so
    # counting parens tells whether a list is open.
    prefix = PROGRAM[:cut]
    open_lists = prefix.count("(") - prefix.count(")")
    in_block_comment = prefix.count("#|") > prefix.count("|#")
    in_string = (prefix.count('"') - prefix.count('\\"')) % 2 == 1
    if open_lists > 0 or in_string or in_block_comment:
        with pytest.raises(IncompleteInput):
            read_all(prefix)
    else:
        read_all(prefix)

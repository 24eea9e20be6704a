"""Reader errors (SPEC §2): file, line, column, what was found and what was expected.

Text that merely ends too early raises IncompleteInput (a REPL asks for more);
everything else raises GrlSyntaxError. Nothing else may escape the reader.
"""

from __future__ import annotations

import pytest

from grl.errors import GrlSyntaxError, IncompleteInput
from grl.reader import read_all

SRC = "errors.grl"

# (source, part of the message, line, column) -- the location is where the error
# points: the offending token, or for incomplete input the thing left open.
SYNTAX_ERRORS = [
    ("\n(a . )", "'.' must be followed by exactly one datum and ')'", 2, 6),
    ("\n(a . b c)", "'.' must be followed by exactly one datum and ')'", 2, 8),
    ("\n(a . b . c)", "'.' must be followed by exactly one datum and ')'", 2, 8),
    ("\n(a . #;b)", "'.' must be followed by exactly one datum and ')'", 2, 9),
    ("\n( . a)", "'.' must come after at least one datum", 2, 3),
    ("\n(#;x . a)", "'.' must come after at least one datum", 2, 6),
    ("\n  )", "unexpected ')'", 2, 3),
    ("\n(a))", "unexpected ')'", 2, 4),
    ("\n.", "unexpected '.' outside a list", 2, 1),
    ("\n#(1 . 2)", "vectors cannot be dotted", 2, 5),
    ("\n#u8(1 . 2)", "bytevectors cannot be dotted", 2, 7),
    ("\n[a b]", "'[' is not a delimiter", 2, 1),
    ("\n(a ]", "']' is not a delimiter", 2, 4),
    ("\n{a}", "'{' is not a delimiter", 2, 1),
    ("\n#\\foo", "bad character name #\\foo", 2, 1),
    ("\n#\\\nfoo", "bad character name #\\\\xa;foo", 2, 1),  # messages stay on one line
    ("\n#\\xd800", "not a Unicode scalar value", 2, 1),
    ("\n#\\x110000", "not a Unicode scalar value", 2, 1),
    ('\n"ab\\qc"', "unknown escape '\\q' in string", 2, 4),
    ('\n"a\nb\\qc"', "unknown escape '\\q' in string", 3, 2),
    ('\n"a\\x41"', "a hex escape needs hex digits and a ';'", 2, 3),
    ('\n"\\xd800;"', "not a Unicode scalar value", 2, 2),
    ('\n"a\\ b"', "unknown escape", 2, 3),
    ("\n|a\\qb|", "unknown escape '\\q' in |symbol|", 2, 3),
    ("\n#u8(256)", "bytevector elements must be exact integers from 0 to 255, not 256", 2, 5),
    ("\n#u8(1.0)", "not 1.0", 2, 5),
    ("\n#u8(#t)", "not #t", 2, 5),
    ("\n#u8(a)", "not a", 2, 5),
    ("\n#q", "bad syntax #q", 2, 1),
    ("\n#tru", "bad syntax #tru", 2, 1),
    ("\n#x1.5", "bad syntax #x1.5", 2, 1),
    ("\n#e+inf.0", "bad syntax #e+inf.0", 2, 1),
    ("\n#x#x1", "bad syntax #x#x1", 2, 1),
    ("\n12abc", "bad number 12abc", 2, 1),
    ("\n1+", "bad number 1+", 2, 1),
    ("\n1+2j", "bad number 1+2j", 2, 1),
    ("\n(a 1@2@3)", "bad number 1@2@3", 2, 4),
    ("\n1/0", "division by zero in 1/0", 2, 1),
    ("\n#0", "bad datum label #0", 2, 1),
    ("\n#", "unknown syntax '#'", 2, 1),
    ("\n#0#", "datum label #0# is never defined", 2, 1),
    ("\n(#0# #0=a)", "datum label #0# is used before #0= defines it", 2, 2),
    ("\n#0=#0#", "#0= cannot label itself", 2, 4),
    ("\n#!foo", "unknown directive #!foo", 2, 1),
    ("\n(a #;)", "expected a datum after '#;', found ')'", 2, 6),
    ("\n'.", "expected a datum after \"'\", found '.'", 2, 2),
    ("\n(')", "expected a datum after \"'\", found ')'", 2, 3),
    ("\n|# stray", "'|#' closes a block comment that was never opened", 2, 1),
]


@pytest.mark.parametrize(("source", "message", "line", "col"), SYNTAX_ERRORS)
def test_syntax_errors(source: str, message: str, line: int, col: int) -> None:
    with pytest.raises(GrlSyntaxError) as info:
        read_all(source, SRC)
    error = info.value
    assert not isinstance(error, IncompleteInput), error.format()
    assert message in error.message
    assert error.span is not None
    assert (error.span.source, error.span.line, error.span.col) == (SRC, line, col)


INCOMPLETE = [
    ("\n(a b", "unclosed '(' opened at 2:1", 2, 1),
    ("\n(a\n  (b c", "unclosed '(' opened at 3:3", 3, 3),
    ("\n(a .", "unclosed '(' opened at 2:1", 2, 1),
    ("\n(a . b", "unclosed '(' opened at 2:1", 2, 1),
    ("\n#(1 2", "unclosed '#(' opened at 2:1", 2, 1),
    ("\n#u8(1 2", "unclosed '#u8(' opened at 2:1", 2, 1),
    ('\n"abc', "unclosed string", 2, 1),
    ('\n(display "abc)', "unclosed string", 2, 10),
    ("\n|abc", "unclosed |symbol|", 2, 1),
    ("\n#| abc", "unclosed block comment '#|' opened at 2:1", 2, 1),
    ("\n#| a #| b |# c", "unclosed block comment '#|' opened at 2:1", 2, 1),
    ("\n(a #| ) |#", "unclosed '(' opened at 2:1", 2, 1),
    ("\n(a #| )", "unclosed block comment", 2, 4),
    ("\n'", "must be followed by a datum, but the text ends", 2, 1),
    ("\n`(a ,", "',' at 2:5 must be followed by a datum", 2, 5),
    ("\n#;", "'#;' at 2:1 must be followed by a datum", 2, 1),
    ("\n#; #;", "'#;' at 2:4 must be followed by a datum", 2, 4),
    ("\n#0=", "'#0=' at 2:1 must be followed by a datum", 2, 1),
    ("\n#\\", "'#\\' needs a character after it", 2, 1),
    ("\n(" * 3, "unclosed '(' opened at 4:1", 4, 1),
]


@pytest.mark.parametrize(("source", "message", "line", "col"), INCOMPLETE)
def test_incomplete_input(source: str, message: str, line: int, col: int) -> None:
    with pytest.raises(IncompleteInput) as info:
        read_all(source, SRC)
    error = info.value
    assert message in error.message
    assert error.span is not None
    assert (error.span.line, error.span.col) == (line, col)


def test_incomplete_input_is_a_syntax_error() -> None:
    assert issubclass(IncompleteInput, GrlSyntaxError)


def test_error_format_shows_file_line_column_and_caret() -> None:
    with pytest.raises(GrlSyntaxError) as info:
        read_all("(define x 1)\n(f #(1 . 2))\n", "robot.grl")
    assert info.value.format() == (
        "robot.grl:2:8: syntax error: vectors cannot be dotted\n  (f #(1 . 2))\n         ^"
    )


def test_incomplete_format_points_at_the_opener() -> None:
    with pytest.raises(IncompleteInput) as info:
        read_all("(define (f x)\n  (+ x 1)\n", "robot.grl")
    assert info.value.format() == (
        "robot.grl:1:1: syntax error: unclosed '(' opened at 1:1: "
        "the text ends before its ')'\n"
        "  (define (f x)\n"
        "  ^"
    )


def test_errors_are_located_in_the_named_source() -> None:
    with pytest.raises(GrlSyntaxError) as info:
        read_all("\n\n   )", "<repl-7>")
    assert str(info.value.span) == "<repl-7>:3:4"
    assert "   )" in info.value.format()


def test_text_is_registered_even_when_it_reads() -> None:
    import linecache

    read_all("(a)\n(b)\n", "registered.grl")
    assert linecache.getline("registered.grl", 2) == "(b)\n"

"""Lark's parse failures, explained as one located sentence each.

Lark reports *where* the parse failed (a character no terminal matches, or a token
the LALR table does not accept) but not *why* in a reader's words. The why is read
off what is still open: the parser's value stack holds the unreduced tokens, so
the innermost `(`, `#(`, `'`, `#;` or `.` on it says what the text was in the middle
of. Text that merely ends too early gives `IncompleteInput`, so a REPL can ask for
another line.
"""

from __future__ import annotations

import re
from typing import Any

from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from grl.errors import GrlSyntaxError, IncompleteInput
from grl.reader.lexemes import shown
from grl.reader.lexer import Lexeme
from grl.source import Span

_OPENERS = {"LPAR", "VECTOR", "BYTEVECTOR"}
_PREFIXES = {"ABBREV", "DATUM_COMMENT", "LABEL"}
_OPEN_THINGS = _OPENERS | _PREFIXES | {"DOT"}
_OPENER_TEXT = {"LPAR": "(", "VECTOR": "#(", "BYTEVECTOR": "#u8("}
_DOT_RULE = "'.' must be followed by exactly one datum and ')'"
_HASH_WORD = re.compile(r"#[^\s()\";|'`,\[\]{}]*")


def explain(e: UnexpectedInput, text: str, source: str) -> GrlSyntaxError:
    """The reader's error for a Lark failure while parsing `text`."""
    if isinstance(e, UnexpectedCharacters):
        return _bad_character(e, text, source)
    if isinstance(e, UnexpectedToken):
        return _bad_token(e, source)
    return GrlSyntaxError("the text cannot be read", _at(source, e.line, e.column))


def _at(source: str, line: object, col: object, width: int = 1) -> Span | None:
    if not isinstance(line, int) or not isinstance(col, int):
        return None
    return Span(source, line, col, line, col + width)


def _token_span(source: str, tok: Lexeme) -> Span:
    return Span(source, tok.line, tok.column, tok.end_line, tok.end_column)


def _bad_character(e: UnexpectedCharacters, text: str, source: str) -> GrlSyntaxError:
    pos = e.pos_in_stream
    ch = text[pos]  # type: ignore[index]  # Lark sets it for a character error
    here = _at(source, e.line, e.column)
    if ch == '"':
        return IncompleteInput("unclosed string: the text ends before its closing '\"'", here)
    if ch == "|":
        if text.startswith("|#", pos):
            return GrlSyntaxError("'|#' closes a block comment that was never opened", here)
        return IncompleteInput("unclosed |symbol|: the text ends before its closing '|'", here)
    if ch in "[]{}":
        return GrlSyntaxError(
            f"'{ch}' is not a delimiter: R7RS reserves brackets and braces; "
            "use '(' and ')' for lists",
            here,
        )
    if ch == "#":
        rest = text[pos:]
        if rest.startswith("#|"):
            return IncompleteInput(
                f"unclosed block comment '#|' opened at {e.line}:{e.column}: "
                "the text ends before its '|#'",
                _at(source, e.line, e.column, 2),
            )
        if rest == "#\\":
            return IncompleteInput("'#\\' needs a character after it, but the text ends", here)
        word = _HASH_WORD.match(rest).group()  # type: ignore[union-attr]
        span = _at(source, e.line, e.column, len(word))
        if word[1:].isdigit():
            return GrlSyntaxError(f"bad datum label {word}: expected {word}= or {word}#", span)
        return GrlSyntaxError(f"unknown syntax '{shown(word)}'", span)
    return GrlSyntaxError(f"unexpected character {ch!r}", here)


def _innermost(stack: list[Any], skip_dot: bool = False) -> Lexeme | None:
    """The innermost opener or prefix the parser is still inside of."""
    for value in reversed(stack):
        if isinstance(value, Lexeme) and value.type in _OPEN_THINGS:
            if skip_dot and value.type == "DOT":
                continue
            return value
    return None


def _shown(tok: Lexeme) -> str:
    """A token quoted for a message: `')'`, `"'"`, or its first characters."""
    text = shown(tok.value, 30)
    return repr(text) if text == tok.value else f"'{text}'"


def _bad_token(e: UnexpectedToken, source: str) -> GrlSyntaxError:
    tok = e.token
    state = getattr(e, "state", None)
    stack = getattr(state, "value_stack", None)
    if stack is None and e.interactive_parser is not None:
        stack = e.interactive_parser.parser_state.value_stack
    stack = stack or []
    if tok.type == "$END":
        return _ended_early(_innermost(stack, skip_dot=True), source)
    inside = _innermost(stack)
    kind = inside.type if inside is not None else None
    here = _token_span(source, tok)
    if kind in _PREFIXES:
        shown = _shown(inside)  # type: ignore[arg-type]  # kind is inside's
        return GrlSyntaxError(f"expected a datum after {shown}, found {_shown(tok)}", here)
    if kind == "DOT":
        return GrlSyntaxError(_DOT_RULE, here)
    if tok.type == "RPAR":
        return GrlSyntaxError("unexpected ')': there is no open list to close", here)
    if tok.type == "DOT":
        if kind == "VECTOR":
            return GrlSyntaxError("vectors cannot be dotted", here)
        if kind == "BYTEVECTOR":
            return GrlSyntaxError("bytevectors cannot be dotted", here)
        if kind == "LPAR":
            return GrlSyntaxError("'.' must come after at least one datum, as in (a . b)", here)
        return GrlSyntaxError("unexpected '.' outside a list", here)
    return GrlSyntaxError(f"unexpected {_shown(tok)}", here)


def _ended_early(inside: Lexeme | None, source: str) -> IncompleteInput:
    if inside is None:
        return IncompleteInput("the text ends too early")
    where = f"{inside.line}:{inside.column}"
    span = _token_span(source, inside)
    if inside.type in _OPENERS:
        return IncompleteInput(
            f"unclosed '{_OPENER_TEXT[inside.type]}' opened at {where}: "
            "the text ends before its ')'",
            span,
        )
    return IncompleteInput(
        f"{_shown(inside)} at {where} must be followed by a datum, but the text ends", span
    )

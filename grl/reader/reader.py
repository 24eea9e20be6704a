"""Reading text into Scheme data: the reader's public functions.

    read_all(text, source)      every datum of the text
    read_located(text, source)  every top-level datum with its Span
    read_first(text, source)    the first datum and the offset just after it

Every call registers `text` under the name `source` (see grl.source), so an error
can show the offending line. Errors are `GrlSyntaxError` with a span and one
sentence, or its subclass `IncompleteInput` when the text merely ends too early
(an open list, string, block comment or |symbol|, a quote with nothing after it).
Nothing else escapes: Lark's own exceptions are translated by `diagnose`.
"""

from __future__ import annotations

import gc
import sys
import threading
from pathlib import Path

from lark import Lark
from lark.exceptions import UnexpectedCharacters, UnexpectedInput

from grl.errors import GrlSyntaxError
from grl.reader.builder import DatumBuilder, Located
from grl.reader.datum import EOF
from grl.reader.diagnose import explain
from grl.reader.lalr import LalrLoop
from grl.reader.lexer import SchemeLexer
from grl.source import Span, register_source

GRAMMAR = (Path(__file__).parent / "grammar.lark").read_text(encoding="utf-8")


class _Parser:
    """A Lark parser and the builder it calls; builders carry per-read state."""

    def __init__(self) -> None:
        self.builder = DatumBuilder()
        self.lark = Lark(
            GRAMMAR,
            parser="lalr",
            lexer=SchemeLexer,
            transformer=self.builder,
            lexer_callbacks={"DIRECTIVE": self.builder.directive},
            maybe_placeholders=False,
        )
        _plain_rule_names(self.lark)
        # A second lexer on the same terminals, for read_first's look-ahead.
        self.lexer = SchemeLexer(self.lark.lexer_conf)
        try:  # Lark's table run by a lean loop (lalr.py); None: Lark's own loop only
            self.loop: LalrLoop | None = LalrLoop(self.lark, self.lexer.lex)
        except (AttributeError, KeyError, TypeError):
            self.loop = None


def _plain_rule_names(lark: Lark) -> None:
    """Key Lark's LALR table by interned plain strings instead of grammar Tokens.

    After every reduction Lark looks up the rule's name in the table. Names are
    `Token`s (str subclasses) whose `__eq__` is Python code, and the table's keys
    are other Token objects, so each lookup ran that `__eq__`: 11% of the reading
    time. Equal plain strings keep every lookup's meaning. This reaches into Lark's
    parser objects; if their layout ever differs, it does nothing.
    """
    try:
        states = lark.parser.parser.parser.parse_table.states
        rules = lark.rules
    except AttributeError:
        return
    for state, actions in list(states.items()):
        states[state] = {sys.intern(str(name)): action for name, action in actions.items()}
    for rule in rules:
        rule.origin.name = sys.intern(str(rule.origin.name))


# The transformer is fixed when a Lark parser is built and holds the state of one
# read (source name, labels, fold-case), so each thread gets its own parser.
_local = threading.local()


def _parser() -> _Parser:
    parser = getattr(_local, "parser", None)
    if parser is None:
        parser = _local.parser = _Parser()
    return parser


def _parse(text: str, source: str) -> list[Located]:
    """Every top-level datum of `text` with its span (the caller registers the text)."""
    parser = _parser()
    parser.builder.reset(source)
    # Reading allocates two objects or more per token (pairs, spans), and every 700
    # allocations start a collection that walks the young ones, although none of
    # them is garbage yet: pausing the cyclic collector makes reading 13% faster.
    collecting = gc.isenabled()
    gc.disable()
    try:
        lean = _lean_parse(parser, text, source)
        data: list[Located] = parser.lark.parse(text) if lean is None else lean  # type: ignore[assignment]
    except UnexpectedInput as e:
        raise explain(e, text, source) from None
    except RecursionError:  # not expected (parsing is iterative), but never escape
        raise GrlSyntaxError("datum nested too deeply to read", None) from None
    finally:
        if collecting:
            gc.enable()
    parser.builder.finish()
    return data


def _lean_parse(parser: _Parser, text: str, source: str) -> list[Located] | None:
    """The parse by the lean loop, or None when Lark must parse the text: any error
    (Lark then raises the one it always raised) or no lean loop. Worth it from a few
    dozen tokens on; the loop reads 10,000 signal definitions about 25% faster."""
    if parser.loop is None:
        return None
    try:
        data: list[Located] = parser.loop.parse(text)
    except Exception:
        parser.builder.reset(source)  # Lark starts again from the beginning
        return None
    return data


def read_all(text: str, source: str = "<string>") -> list[object]:
    """Every datum of `text`, in order.

    Raises:
        IncompleteInput: if the text ends inside a datum or comment.
        GrlSyntaxError: for any other malformed text.
    """
    register_source(source, text)
    return [value for value, _ in _parse(text, source)]


def read_located(text: str, source: str = "<string>") -> list[tuple[object, Span]]:
    """Every top-level datum of `text` with the span it was read from."""
    register_source(source, text)
    return _parse(text, source)


_OPENERS = frozenset({"LPAR", "VECTOR", "BYTEVECTOR"})
_QUOTING = frozenset({"ABBREV", "LABEL"})


def _first_datum_end(parser: _Parser, text: str) -> int | None:
    """The offset after the first datum, found by lexing only as far as it.

    Returns None if the text ends first. Only token kinds matter here; parsing the
    text up to the offset then builds the datum and reports any error in it.
    """
    depth = 0
    prefixes: list[bool] = []  # for each pending prefix at depth 0: is it `#;`?
    for tok in parser.lexer.lex(text):
        kind = tok.type
        if kind in _OPENERS:
            depth += 1
            continue
        if depth:
            if kind != "RPAR":
                continue
            depth -= 1
            if depth:
                continue
        elif kind in _QUOTING:
            prefixes.append(False)
            continue
        elif kind == "DATUM_COMMENT":
            prefixes.append(True)
            continue
        elif kind in ("RPAR", "DOT"):
            return tok.end_pos  # an error: the parse of the text up to here reports it
        # A datum ended at depth 0: it completes the quotes before it, or a `#;`.
        while prefixes and not prefixes[-1]:
            prefixes.pop()
        if prefixes:
            prefixes.pop()
            continue
        return tok.end_pos
    return None


def read_first(text: str, source: str = "<string>") -> tuple[object, int]:
    """The first datum of `text` and the offset just after it.

    Returns `(EOF, len(text))` if only whitespace and comments remain. Text after
    the first datum is not examined, so it may be malformed or incomplete (this is
    what `read` on a port needs).

    Raises:
        IncompleteInput, GrlSyntaxError: for a malformed or unfinished first datum.
    """
    register_source(source, text)
    parser = _parser()
    parser.builder.reset(source)
    try:
        end = _first_datum_end(parser, text)
    except UnexpectedCharacters:
        end = None  # the bad character is in (or before) the first datum
    if end is None:
        data = _parse(text, source)  # raises the error, if there is one
        return (data[0][0], len(text)) if data else (EOF, len(text))
    data = _parse(text[:end], source)
    return data[0][0], end


def read_source(path: str) -> str:
    """The text of the source file at `path`, which must be UTF-8.

    OSError (a missing or unreadable file) propagates for the caller to word; bytes
    that are not UTF-8 are a GrlSyntaxError at the line and column of the first bad
    byte, naming its offset, so a binary file is one clear sentence."""
    with open(path, "rb") as f:
        data = f.read()
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        good = data[: e.start].decode("utf-8")
        line = good.count("\n") + 1
        col = e.start - (data.rfind(b"\n", 0, e.start) + 1) + 1
        raise GrlSyntaxError(
            f"{path} is not UTF-8 text: byte 0x{data[e.start]:02x} at offset {e.start} "
            f"cannot be decoded",
            Span(path, line, col, line, col + 1),
        ) from None

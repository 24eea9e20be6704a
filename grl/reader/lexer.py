"""The reader's lexer: grammar.lark's terminals, scanned without Lark's overhead.

Lark's basic lexer makes a full `Token` (a str subclass) and updates a line counter
for every terminal; on Scheme source, where tokens are a few characters long, that
was a third of the reading time, and this lexer is about three times faster. It
compiles the same terminals, in the same order of preference (see SchemeLexer),
into one regular expression, and produces `Lexeme`s: slotted objects with the
attributes Lark's parser and our callbacks use (`type`, `value`, positions).
Whitespace is skipped without making any object.

It also does what no regular terminal can: a `#|` (the BLOCK_COMMENT terminal)
is followed to its matching `|#`, counting nesting. A comment that never closes is
reported as Lark's `UnexpectedCharacters` at its `#|`, which the reader explains.
"""

from __future__ import annotations

import re
from collections.abc import Iterator

from lark.common import LexerConf
from lark.exceptions import UnexpectedCharacters
from lark.lexer import Lexer

_NESTING = re.compile(r"#\||\|#")
_FREQUENT = ("LPAR", "RPAR", "DOT", "ATOM")
_SPACE = "WHITESPACE"
# The terminals whose text may hold a newline (besides the ignored ones).
_MULTILINE = frozenset({"STRING", "CHAR", "PIPE_SYMBOL"})


class Lexeme:
    """One token: its terminal name, its text, and where it is (end exclusive)."""

    __slots__ = (
        "type",
        "value",
        "start_pos",
        "line",
        "column",
        "end_line",
        "end_column",
        "end_pos",
    )

    def __init__(
        self,
        type_: str,
        value: str,
        start_pos: int,
        line: int,
        column: int,
        end_line: int,
        end_column: int,
        end_pos: int,
    ) -> None:
        self.type = type_
        self.value = value
        self.start_pos = start_pos
        self.line = line
        self.column = column
        self.end_line = end_line
        self.end_column = end_column
        self.end_pos = end_pos

    def __repr__(self) -> str:
        return f"Lexeme({self.type}, {self.value!r}, {self.line}:{self.column})"


class SchemeLexer(Lexer):
    """A Lark custom lexer (the text-only interface) for grammar.lark.

    One regular expression match per token: the ignored WHITESPACE terminal
    (spaces and `;` comments) is matched as an atomic prefix of every token rather
    than as a token of its own, which halves the number of matches. The other
    terminals follow in the order of Lark's basic lexer (priority, then longest
    pattern), so the same text gives the same tokens.
    """

    def __init__(self, conf: LexerConf) -> None:
        terminals = sorted(
            conf.terminals,
            key=lambda t: (-t.priority, -t.pattern.max_width, -len(t.pattern.value), t.name),
        )
        # Python's re tries alternatives in order, so the most frequent terminals go
        # first. This changes no match: only DOT and ATOM can start with the same
        # character ('.'), and DOT stays before ATOM, as its priority demands.
        rank = {name: i for i, name in enumerate(_FREQUENT)}
        terminals.sort(key=lambda t: rank.get(t.name, len(rank)))
        space = next(t for t in terminals if t.name == _SPACE).pattern.to_regexp()
        tokens = "|".join(
            f"(?P<{t.name}>{t.pattern.to_regexp()})" for t in terminals if t.name != _SPACE
        )
        # Atomic: a failed token match must not backtrack into a `;` comment.
        self.regex = re.compile(f"(?>{space})?(?:{tokens})")
        self.space = re.compile(space)
        self.ignore = frozenset(conf.ignore)
        self.callbacks = dict(conf.callbacks)
        self.terminal_names = frozenset(t.name for t in terminals if t.name not in self.ignore)
        self.plain = self.terminal_names - _MULTILINE

    def lex(self, text: str) -> Iterator[Lexeme]:  # type: ignore[override]
        match = self.regex.match
        plain = self.plain  # terminals that are neither ignored nor multi-line
        line, line_start, pos, size = 1, 0, 0, len(text)
        while pos < size:
            m = match(text, pos)
            if m is None:
                self._fail(text, pos, line, line_start)
                return  # only whitespace was left
            kind = m.lastgroup
            start, end = m.span(m.lastindex)  # type: ignore[arg-type]  # a token matched
            if start != pos:  # the whitespace before the token
                newlines = text.count("\n", pos, start)
                if newlines:
                    line += newlines
                    line_start = text.rindex("\n", pos, start) + 1
            pos = end
            column = start - line_start + 1
            if kind in plain:  # the common case: a one-line token to pass on
                yield Lexeme(
                    kind,
                    text[start:end],
                    start,
                    line,
                    column,
                    line,
                    column + end - start,
                    end,
                )
                continue
            if kind == "BLOCK_COMMENT":
                pos = end = _comment_end(text, end)  # type: ignore[assignment]
                if end is None:
                    raise UnexpectedCharacters(text, start, line, column)
            start_line = line
            newlines = text.count("\n", start, end)
            if newlines:
                line += newlines
                line_start = text.rindex("\n", start, end) + 1
            if kind in self.ignore:
                callback = self.callbacks.get(kind)
                if callback is not None:
                    callback(
                        Lexeme(
                            kind,
                            text[start:end],
                            start,
                            start_line,  # type: ignore[arg-type]
                            column,
                            line,
                            end - line_start + 1,
                            end,
                        )
                    )
                continue
            yield Lexeme(
                kind,  # type: ignore[arg-type]  # the group that matched
                text[start:end],
                start,
                start_line,
                column,
                line,
                end - line_start + 1,
                end,
            )

    def _fail(self, text: str, pos: int, line: int, line_start: int) -> None:
        """No token at `pos`: return if only whitespace is left, else raise."""
        space = self.space.match(text, pos)
        start = space.end() if space is not None else pos
        if start == len(text):
            return
        newlines = text.count("\n", pos, start)
        if newlines:
            line += newlines
            line_start = text.rindex("\n", pos, start) + 1
        raise UnexpectedCharacters(  # type: ignore[no-untyped-call]
            text, start, line, start - line_start + 1, allowed=self.terminal_names
        )


def _comment_end(text: str, pos: int) -> int | None:
    """The offset after the `|#` closing a comment whose `#|` ends at `pos`."""
    depth = 1
    for m in _NESTING.finditer(text, pos):
        depth += 1 if m.group() == "#|" else -1
        if depth == 0:
            return m.end()
    return None

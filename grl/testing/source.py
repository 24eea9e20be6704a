"""A test file's text, and evaluation of one of its forms where it stands.

A test file mixes forms grl evaluates (the program's `load`, a test's redefinitions, the
conditions of its expectations) with forms only the runner reads (`define-test` and its
clauses). Each evaluated form is handed to the Runtime padded with blank lines and
spaces to its own line and column, so every error, signal and span it makes points at
the test file itself; the file's real text is registered again afterwards, so an error's
excerpt shows the line as the user wrote it.
"""

from __future__ import annotations

import math
import os

from grl import Runtime
from grl.errors import GrlError
from grl.reader import NIL, Pair, Span, Symbol, read_located, register_source, write_string


class TestSource:
    """The text of one test file, read once."""

    def __init__(self, path: str, text: str) -> None:
        self.path = path
        self.text = text
        self.lines = text.splitlines(keepends=True)
        self.folder = os.path.dirname(os.path.abspath(path))

    @classmethod
    def read(cls, path: str) -> TestSource:
        from grl.reader import read_source

        try:
            return cls(path, read_source(path))
        except OSError as e:
            raise GrlError(f"cannot read {path}: {e.strerror}") from None

    def forms(self) -> list[tuple[object, Span]]:
        return read_located(self.text, self.path)

    def excerpt(self, span: Span) -> str:
        """The text of the datum at `span` (end exclusive), as written."""
        if span.line == span.end_line:
            return self.lines[span.line - 1][span.col - 1 : span.end_col - 1]
        first = self.lines[span.line - 1][span.col - 1 :]
        middle = self.lines[span.line : span.end_line - 1]
        last = self.lines[span.end_line - 1][: span.end_col - 1]
        return "".join([first, *middle, last])

    def padded(self, span: Span) -> str:
        """The datum at `span` alone, at its own line and column."""
        return "\n" * (span.line - 1) + " " * (span.col - 1) + self.excerpt(span)

    def eval(self, rt: Runtime, span: Span) -> object:
        """Evaluate the form at `span` in `rt` (one transaction); its value."""
        try:
            return rt.eval(self.padded(span), self.path)
        finally:
            register_source(self.path, self.text)

    def resolve(self, name: str) -> str:
        """A file named in the test file, found beside it (an absolute path as it is)."""
        return name if os.path.isabs(name) else os.path.join(self.folder, name)


def elements(form: object, span: Span) -> list[tuple[object, Span]]:
    """A proper list's elements with the span of each (an atom has its pair's
    `car_span`); a dotted list, or anything but a list, is a located error."""
    out = []
    p: object = form
    while isinstance(p, Pair):
        out.append((p.car, p.car_span or span))
        p = p.cdr
    if p is not NIL:
        raise GrlError(f"{write_string(form)} is not a proper list", span)
    return out


def number(value: object, at: Span, what: str) -> float:
    """A literal number of seconds (finite, at least 0), or a located error."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise GrlError(f"{what} must be a number, not {write_string(value)}", at)
    if not math.isfinite(value) or value < 0:
        raise GrlError(f"{what} must be a finite number of at least 0, not {value}", at)
    return float(value)


def whole(value: object, at: Span, what: str, least: int = 0) -> int:
    """A literal whole number of at least `least`, or a located error."""
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        above = "" if least == 0 else f" of at least {least}"
        raise GrlError(f"{what} must be a whole number{above}, not {write_string(value)}", at)
    return value


def named_pairs(args: list, message: str) -> list[tuple[str, object, Span]]:
    """The (NAME VALUE) lists among `args`: (name, value datum, its span) each; anything
    else is a located error saying `message`."""
    out = []
    for item, where in args:
        pair = elements(item, where) if isinstance(item, Pair) else []
        if len(pair) != 2 or not isinstance(pair[0][0], Symbol):
            raise GrlError(message, where)
        out.append((pair[0][0].name, pair[1][0], pair[1][1]))
    return out

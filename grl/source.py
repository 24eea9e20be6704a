"""Source spans and the registry of source texts.

Convention, said once: lines and columns are 1-based; a span runs from its start
position to its end position, and the end is *exclusive* (the column just after the
last character). Every text that is read is registered with `linecache` under its
source name, so error messages and tracebacks can show the offending line.
"""

from __future__ import annotations

import linecache
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Span:
    """Where a datum or form came from: file, start and (exclusive) end position."""

    source: str
    line: int
    col: int
    end_line: int
    end_col: int

    def __str__(self) -> str:
        return f"{self.source}:{self.line}:{self.col}"

    def to(self, other: Span) -> Span:
        """The span from the start of `self` to the end of `other`."""
        return Span(self.source, self.line, self.col, other.end_line, other.end_col)


def register_source(name: str, text: str, lines: list[str] | None = None) -> None:
    """Make `text` the contents `linecache` reports for `name`: the one way a text is
    registered, for read sources and for generated step functions alike. `lines`: the
    text's lines as `text_lines` gives them, when the caller has them (a step function
    assembled from chunks whose lines it kept)."""
    linecache.cache[name] = (len(text), None, lines or text_lines(text), name)


def text_lines(text: str) -> list[str]:
    """`text`'s lines, each with its newline, as linecache holds them."""
    # Only "\n" ends a line, as the reader and Python's compiler count them (splitlines
    # would also break at form feeds and other separators, shifting the excerpts); a
    # final newline ends the last line, it does not start another (as linecache reads
    # a file).
    parts = text.split("\n")
    return [line + "\n" for line in parts[:-1]] + ([parts[-1] + "\n"] if parts[-1] else [])


def source_line(name: str, line: int) -> str:
    """The text of one line of a registered source or file, without its newline."""
    return linecache.getline(name, line).rstrip("\r\n")


def caret_excerpt(span: Span | None) -> str:
    """The source line of `span` with a caret under its start, or '' if unknown."""
    if span is None:
        return ""
    text = source_line(span.source, span.line)
    if not text:
        return ""
    expanded = text.expandtabs(1)
    width = 1
    if span.end_line == span.line and span.end_col > span.col:
        width = span.end_col - span.col
    return f"  {expanded}\n  {' ' * (span.col - 1)}{'^' * min(width, 60)}"

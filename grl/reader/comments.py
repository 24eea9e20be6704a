"""Nested block comments `#| ... |#`, removed before lexing.

Nesting is not regular, so no lexer terminal can match a block comment. Instead a
pre-pass overwrites each comment with spaces (keeping its newlines), which leaves
every other character at the same offset, line and column: the lexer never sees the
comment, and positions need no correction. The pass steps over strings, `|symbols|`,
characters (`#\\|`) and `;` comments, where `#|` does not start a comment.
"""

from __future__ import annotations

import re

# What can hide a `#|` from being a comment opener, or be one. A string or |symbol|
# that never closes runs to the end of the text, as the lexer will see it; `#;` is
# listed only so that its `;` is not taken for a line comment.
_SCAN = re.compile(
    r'"[^"\\]*(?:\\.[^"\\]*)*"?'
    r"|\|[^|\\]*(?:\\.[^|\\]*)*\|?"
    r"|#\\."
    r"|#;"
    r"|;[^\n]*"
    r"|#\|",
    re.S,
)
_NESTING = re.compile(r"#\||\|#")
_NOT_NEWLINE = re.compile(r"[^\n]")


def blank_block_comments(text: str) -> tuple[str, int | None]:
    """`text` with its block comments replaced by spaces, and the unclosed one.

    Returns:
        The blanked text (same length, same newlines) and the offset of the `#|` of a
        block comment that is never closed (then the rest of the text is blanked), or
        None when every block comment is closed.
    """
    if "#|" not in text:
        return text, None
    pieces: list[str] = []
    done = 0  # text[:done] is already in pieces
    pos = 0
    while True:
        m = _SCAN.search(text, pos)
        if m is None:
            break
        if m.group() != "#|":
            pos = m.end()
            continue
        start = m.start()
        end = _comment_end(text, m.end())
        pieces.append(text[done:start])
        pieces.append(_NOT_NEWLINE.sub(" ", text[start:end if end is not None else len(text)]))
        if end is None:
            return "".join(pieces), start
        done = pos = end
    pieces.append(text[done:])
    return "".join(pieces), None


def _comment_end(text: str, pos: int) -> int | None:
    """The offset just after the `|#` closing a comment whose `#|` ends at `pos`."""
    depth = 1
    for m in _NESTING.finditer(text, pos):
        depth += 1 if m.group() == "#|" else -1
        if depth == 0:
            return m.end()
    return None

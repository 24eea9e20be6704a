"""Which program made a recording: its files in load order, their digest and their text.

A recording keeps the digest (and the text) of the program that made it, so a replay
through other code is caught (docs/observe.md, Which program). The files are the
program file and every file an `(include "FILE" ...)` in them names, where it names it,
found by reading the text (the program is not run for this).
"""

from __future__ import annotations

import hashlib
import os

from grl.errors import GrlError


def program_files(path: str) -> list[tuple[str, str]]:
    """(path, text) of the program file and the files it includes, in load order.

    Raises OSError or GrlError as reading the program would (its load says it better)."""
    from grl.reader import read_all, read_source

    files: list[tuple[str, str]] = []

    def add(p: str) -> None:
        text = read_source(p)
        files.append((p, text))
        if len(files) > 1000:  # an include circle: its load reports it
            raise GrlError(f"{path} includes more than 1000 files")
        base = os.path.dirname(p)
        for datum in read_all(text, p):
            for name in _included(datum):
                add(os.path.join(base, name))

    add(path)
    return files


def _included(datum: object) -> list[str]:
    """The file names of the (include ...) and (include-ci ...) forms inside `datum`."""
    from grl.reader import MString, Pair, Symbol

    found: list[str] = []
    stack = [datum]
    while stack:
        d = stack.pop()
        if not isinstance(d, Pair):
            continue
        head, items = d.car, []
        while isinstance(d, Pair):
            items.append(d.car)
            d = d.cdr
        if isinstance(head, Symbol) and head.name in ("include", "include-ci"):
            found.extend(str(f.s) for f in items[1:] if isinstance(f, MString))
        else:
            stack.extend(reversed(items))
    return found


def digest(files: list[tuple[str, str]]) -> str:
    """`sha256:HEX`: the SHA-256 of the files' texts in order (UTF-8), each preceded by its
    length in bytes and a newline. The names are not in it: a program moved elsewhere is
    the same program."""
    h = hashlib.sha256()
    for _, text in files:
        data = text.encode("utf-8")
        h.update(b"%d\n" % len(data))
        h.update(data)
    return "sha256:" + h.hexdigest()

"""What an editor asks a kernel most: completions of a word, and what a name is."""

from __future__ import annotations

import re

from grl import GrlError
from grl.interactive import COMMANDS, Session
from grl.reader import write_string

# the characters of a Scheme identifier
_WORD_BEFORE = re.compile(r"[^\s()\[\]'`,\";#]+$")
_WORD_AFTER = re.compile(r"^[^\s()\[\]'`,\";#]*")


def complete(session: Session, code: str, cursor: int) -> dict:
    """A complete_reply: meta-commands after a leading comma, else every global name,
    signal, action and plan starting with the word before the cursor."""
    before = code[:cursor]
    line = before.rsplit("\n", 1)[-1]
    if line.lstrip().startswith(",") and " " not in line.strip():
        word = line.strip()[1:]
        matches = sorted(c for c in COMMANDS if c.startswith(word))
    else:
        m = _WORD_BEFORE.search(before)
        word = m.group(0) if m else ""
        names = set(session.completions()) | {n for n, _ in session.callees()}
        matches = sorted(n for n in names if n.startswith(word) and not n.startswith("*"))
    return {
        "status": "ok",
        "matches": matches,
        "cursor_start": cursor - len(word),
        "cursor_end": cursor,
        "metadata": {},
    }


def word_at(code: str, cursor: int) -> str:
    """The identifier the cursor is in or just after."""
    m = _WORD_BEFORE.search(code[:cursor])
    head = m.group(0) if m else ""
    tail = _WORD_AFTER.match(code[cursor:])  # matches always: it may match nothing
    return head + (tail.group(0) if tail else "")


def describe(session: Session, name: str) -> str | None:
    """What `name` is: a definition's kind, type, location and value, or a procedure's
    arity and documentation; None when nothing has that name."""
    rt = session.rt
    d = rt.definition(name)
    if d is not None:
        lines = [f"{name}: {d.role}" + _type(d)]
        if d.span is not None:
            from grl.reader import source_line

            lines.append(f"defined at {d.span}")
            text = source_line(d.span.source, d.span.line)
            if text:
                lines.append(f"  {text.rstrip()}")
        if name in rt.names():
            with rt.lock:
                try:
                    lines.append(f"value in the last cycle: {write_string(rt.value(name))}")
                except GrlError as e:
                    lines.append(f"({e.sentence()})")
        return "\n".join(lines)
    if not rt.is_bound(name):
        return None
    value = rt.lookup(name)
    kind = type(value).__name__
    if kind == "SpecialForm" or kind.endswith("Macro") or kind == "SyntaxRules":
        return f"{name}: syntax (a special form or macro)"
    arity = getattr(value, "arity_text", None)
    if callable(arity):
        arity = arity()
    arities = getattr(value, "arity", None)
    if arity is None and isinstance(arities, tuple):
        lo, hi = arities
        arity = f"at least {lo}" if hi is None else f"exactly {lo}" if lo == hi else f"{lo} to {hi}"
    if arity is not None or callable(value):
        what = "primitive" if hasattr(value, "scheme_name") else "procedure"
        lines = [
            f"{name}: {what}"
            + (f", takes {arity} argument{'' if arity == 'exactly 1' else 's'}" if arity else "")
        ]
        if getattr(value, "lifts", False):
            lines.append("lifts: applied to a signal it builds a signal")
        doc = (getattr(value, "__doc__", None) or "").strip() if what == "primitive" else ""
        if doc:
            lines.append(doc)
        return "\n".join(lines)
    return f"{name}: {write_string(value)}"


def _type(d) -> str:
    shape = d.shape
    return f" of type {d.type}" + (
        f", a vector of {shape[0]}"
        if len(shape) == 1
        else f", a {'x'.join(map(str, shape))} array"
        if shape
        else ""
    )


def inspect(session: Session, code: str, cursor: int) -> dict:
    """An inspect_reply for the name at the cursor."""
    name = word_at(code, cursor)
    text = describe(session, name) if name else None
    if text is None:
        return {"status": "ok", "found": False, "data": {}, "metadata": {}}
    return {"status": "ok", "found": True, "data": {"text/plain": text}, "metadata": {}}

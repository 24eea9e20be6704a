"""Why a signal had its value at a past cycle: what it is computed from, as a tree.

Each named signal in the tree shows its value at that cycle (computed again from the
history); a signal without a name shows what it does (`(< front 200)`), its operands
below it. An arbitration (`behavior-or`, `behavior-max`, the blends) says which of its
behaviors won and by what rule, with each one's activation and motor vector; a plan or an
action says where it was and since which cycle. The tree follows the definitions of the
running program: for a cycle that an older program ran, it says so.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, NamedTuple

from grl.errors import GrlError
from grl.reader import write_string
from grl.signals.signal import (
    Cell,
    Clock,
    Computed,
    Constant,
    Deferred,
    Field,
    Group,
    GroupValue,
    Input,
    Signal,
    StateElement,
)

from .elements import callee_registers

if TYPE_CHECKING:
    from .history import History

DEPTH = 2  # levels of named signals below the one asked about
RULES = {
    "behavior-or": "the first active of",
    "behavior-max": "the most active of",
    "behavior-+": "the sum of",
    "weighted-sum": "the sum weighted by activation of",
    "behavior-average": "the average weighted by activation of",
}


def why(history: History, name: str, cycle: int | None = None) -> list[str]:
    """The explanation of `name`'s value at `cycle` (default the last; -K: K cycles
    before the last), as lines."""
    span = history.span()
    c = history.cycle_of(span[1] if cycle is None and span is not None else cycle or 0)
    rt = history.rt
    cell = rt.table.cells.get(name)
    definition = rt.definition(name)
    if cell is None or cell.definition is None or definition is None:
        if name in ("time", "dt", "cycle"):
            raise GrlError(f"{name} is a clock, not a definition: ,at C {name} gives its value")
        raise GrlError(f"no definition named {name}")
    lines: list[str] = []
    if history.frame(c).step.source != rt.step_function.source:  # another program then
        lines.append(f"(cycle {c} ran an older program: the definitions shown are today's)")
    if definition.role in ("plan", "action"):
        return lines + _callee(history, cell, definition.role, c)
    lines.append(f"{name} = {_value(history, c, name)} at cycle {c}")
    lines += _tree(history, c, cell.definition, 1, DEPTH)
    return lines


def _tree(history: History, c: int, sig: object, indent: int, depth: int) -> list[str]:
    pad = "  " * indent
    if isinstance(sig, Cell):
        head = f"{pad}{sig.name} = {_value(history, c, sig.name)}"
        if isinstance(sig.definition, Input):
            return [head + " (an input)"]
        if depth <= 0 or sig.definition is None:
            return [head]
        return [head, *_tree(history, c, sig.definition, indent + 1, depth - 1)]
    if isinstance(sig, Deferred) and sig.origin is not None:
        return _arbitration(history, c, sig.origin, pad, indent, depth)
    if isinstance(sig, Constant):
        return [f"{pad}{write_string(sig.value)}"]
    if isinstance(sig, (Input, Clock)):
        return [f"{pad}{sig.label()}"]
    if isinstance(sig, Field):
        return [f"{pad}the {sig.field} of", *_tree(history, c, sig.inputs[0], indent + 1, depth)]
    if isinstance(sig, (Group, Computed, StateElement)):
        below = [x for x in sig.inputs if isinstance(x, (Cell, Signal)) and not _leaf(x)]
        return [
            f"{pad}{_short(sig, 2)}",
            *(line for x in below for line in _tree(history, c, x, indent + 1, depth)),
        ]
    if isinstance(sig, Signal):
        return [f"{pad}{sig.label()}"]
    return [f"{pad}{write_string(sig)}"]


def _leaf(x: object) -> bool:
    """Shown in its reader's line and not below it: a constant, a clock, an input."""
    return isinstance(x, (Constant, Clock, Input)) or not isinstance(x, Signal)


def _short(sig: object, depth: int) -> str:
    """A signal as an expression on one line: names, constants, nested operators."""
    if isinstance(sig, Cell):
        return sig.name
    if isinstance(sig, Constant):
        return write_string(sig.value)
    if isinstance(sig, (Input, Clock)):
        return sig.label()
    if isinstance(sig, Field):
        return f"({sig.field} {_short(sig.inputs[0], depth)})"
    if isinstance(sig, Deferred):
        return f"({sig.origin[0]} ...)" if sig.origin is not None else "(...)"
    head = (
        sig.gtype.name
        if isinstance(sig, Group)
        else ("a Scheme procedure" if sig.op == "call" else sig.op)
        if isinstance(sig, Computed)
        else sig.state_kind
        if isinstance(sig, StateElement)
        else None
    )
    if head is None:
        return write_string(sig)
    if depth <= 0:
        return f"({head} ...)"
    assert isinstance(sig, Signal)
    return "(" + " ".join([head, *(_short(x, depth - 1) for x in sig.inputs)]) + ")"


def _arbitration(
    history: History,
    c: int,
    origin: tuple[str, tuple[object, ...]],
    pad: str,
    indent: int,
    depth: int,
) -> list[str]:
    op, args = origin
    behaviors = [b for b in args if isinstance(b, Cell)]
    names = " ".join(b.name if isinstance(b, Cell) else _short(b, 1) for b in args)
    if len(behaviors) != len(args):  # an argument's activation is in no named signal
        return [
            f"{pad}({op} {names}): cannot tell who won: a behavior without a name is not "
            "kept (define it with a name to see its activation)"
        ]
    parts: list[tuple[Cell, bool, object, object]] = []
    for b in behaviors:
        v = history.value(c, b.name)
        if isinstance(v, GroupValue):
            a = v["activation-level"]
            parts.append((b, _level(a) > 0, a, v["motor-vector"]))
    rule = RULES.get(op, f"{op} of")
    won = winner(op, [a for _, _, a, _ in parts])
    if not any(on for _, on, _, _ in parts):
        verdict = f"none active of ({names}): inactive itself"
    elif won >= 0:
        verdict = f"{parts[won][0].name} won: {rule} ({names})"
    else:
        verdict = f"a blend: {rule} ({names})"
    lines = [f"{pad}({op} {names}): {verdict}"]
    for b, on, a, motor in parts:
        state = "active" if on else "inactive"
        lines.append(
            f"{pad}  {b.name}: {state} (activation {write_string(a)}), "
            f"motor vector {write_string(motor)}"
        )
        if depth > 0 and b.definition is not None and not on:  # why it did not take part
            lines += _tree(history, c, b.definition, indent + 2, depth - 1)
    return lines


def _callee(history: History, cell: Cell, kind: str, c: int) -> list[str]:
    name = cell.name
    trigger, _ = callee_registers(history.rt.table, name, None)
    now = _where(history, c, trigger, name, kind)
    if now is None:
        raise GrlError(
            f"{name} was not in the program that ran cycle {c} (it was defined or redefined since)"
        )
    running, where = now
    since = c
    first = history.frames[0].cycle
    while since > first:  # back to where it came to be as it is (or was defined)
        if _where(history, since - 1, trigger, name, kind) != now:
            break
        since -= 1
    if not running:
        return [f"{name}: {kind}, not running after cycle {c} (since cycle {since})"]
    lines = [f"{name}: {kind}, running after cycle {c} (since cycle {since})"]
    if where is not None:
        lines.append(f"  {where}")
    if since == first:
        lines.append(f"  (the history begins at cycle {first})")
    return lines


def _where(
    history: History, c: int, trigger: object, name: str, kind: str
) -> tuple[bool, str | None] | None:
    """(running, where) of an action or plan after cycle c; None if the program that ran
    it had no such element (defined or redefined since)."""
    try:
        running = history.state(c, trigger) is not False
        return running, history.plan_state(c, name) if kind == "plan" else None
    except (GrlError, KeyError):  # its registers are not that program's
        return None


WIDTH = 72  # characters of a value in the tree (a long vector is cut)


def _value(history: History, c: int, name: str) -> str:
    try:
        text = write_string(history.value(c, name))
    except GrlError as e:
        return f"? ({e.sentence()})"
    return text if len(text) <= WIDTH else text[: WIDTH - 1] + "…"


class Arbitration(NamedTuple):
    """An arbitration of the program: the definition it is in, its operator and its
    behaviors' names (`Runtime.arbitrations()`)."""

    name: str
    op: str
    behaviors: list[str]

    def winner(self, activations: list[object]) -> int:
        """The position of the behavior whose motor vector it takes, from the behaviors'
        activations, or -1: none active, or a blend (several behaviors' at once)."""
        return winner(self.op, activations)


def arbitrations(table: object) -> list[Arbitration]:
    """Every arbitration of the program whose behaviors have names, in definition order.
    A definition holding several (nested) names them `base`, `base.2`, ..."""
    out: list[Arbitration] = []
    cells = getattr(table, "cells", {})
    for name, cell in cells.items():
        if not isinstance(cell, Cell) or cell.definition is None:
            continue
        found = list(_origins(cell.definition, set()))
        for k, (op, args) in enumerate(found):
            names = [b.name for b in args if isinstance(b, Cell)]
            if names and len(names) == len(args):  # who won, only if each has a name
                out.append(Arbitration(name if k == 0 else f"{name}.{k + 1}", op, names))
    return out


def _origins(sig: object, seen: set[int]) -> Iterator[tuple[str, tuple[object, ...]]]:
    """The arbitrations in a definition, not looking into other named definitions."""
    if id(sig) in seen or isinstance(sig, Cell):
        return
    seen.add(id(sig))
    if isinstance(sig, Deferred) and sig.origin is not None:
        yield sig.origin
        return
    if isinstance(sig, Signal):
        for x in sig.inputs:
            yield from _origins(x, seen)


def _level(a: object) -> float:
    """How active an activation is: true counts as 1, false and a non-number as 0."""
    if a is True:
        return 1.0
    return float(a) if isinstance(a, (int, float)) and a is not False else 0.0


def winner(op: str, activations: list[object]) -> int:
    """The position of the behavior an arbitration takes its motor vector from, or -1:
    none active, or a blend (its motor vector is several behaviors')."""
    levels = [_level(a) for a in activations]
    active = [i for i, level in enumerate(levels) if level > 0]
    if not active:
        return -1
    if op == "behavior-or":
        return active[0]
    if op == "behavior-max":
        return max(active, key=lambda i: levels[i])
    return -1

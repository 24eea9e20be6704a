"""The host's side of the state-machine elements (actions, plans): their registers and
state slots in the running step function, and the state writes of a start or stop
that the host or a top-level form asks for (SPEC §8.2-§8.3)."""

from __future__ import annotations

from typing import Any

import numpy as np

from grl.compiler.network import Node, value_type
from grl.compiler.step import StepFunction
from grl.errors import GrlError
from grl.signals.machine import machines
from grl.signals.signal import StateElement
from grl.signals.table import SignalTable
from grl.source import Span


def callee_registers(
    table: SignalTable, name: str, span: Span | None
) -> tuple[StateElement, list[StateElement]]:
    m = machines(table).get(name)
    if m is None:
        raise GrlError(f"{name} is not an action or plan", span)
    return m.trigger, list(m.args.values())


def by_role(elements: dict[str, Any]) -> dict[str, Any]:
    """The elements grouped by role, in definition order within one (so actions come
    before plans, the order the debug log has always had)."""
    return dict(sorted(elements.items(), key=lambda item: item[1].role))


def slot_of(step: StepFunction, register: object) -> int:
    node = step.network.node_of(register)  # (a step function's network is linked)
    for i, s in enumerate(step.slots):
        if isinstance(node, Node) and s.key[0] == node.key:
            return i
    raise GrlError(f"{getattr(register, 'name', register)} is not in the running program")


def request_writes(
    step: StepFunction, table: SignalTable, kind: str, name: str, args: list[Any], span: Span | None
) -> list[tuple[int, object]]:
    """The state writes of a host or top-level start/stop of `name`."""
    from grl.signals.lifting import runtime_value

    trigger, regs = callee_registers(table, name, span)
    if kind == "stop":
        return [(slot_of(step, trigger), False)]
    if len(args) != len(regs):
        raise GrlError(
            f"start: {name} takes {len(regs)} argument"
            f"{'' if len(regs) == 1 else 's'}, given {len(args)}",
            span,
        )
    writes: list[tuple[int, object]] = [(slot_of(step, trigger), True)]
    for r, v in zip(regs, args):
        j = slot_of(step, r)
        try:  # a Scheme vector (a list) or a host's list or tuple: a vector value
            v = runtime_value(list(v) if isinstance(v, tuple) else v)
        except GrlError as e:
            raise e.located(span) from None
        if isinstance(v, np.ndarray) and v.dtype.kind in "iu":
            v = v.astype(float)  # vector arguments are inexact, as a host's list always was
        want, got = value_type(step.slots[j].init), value_type(v)
        if "any" not in (want[0], got[0]) and want != got:  # a register's type is fixed
            raise GrlError(
                f"start: {r.name} holds {_type_words(want)}, given {_type_words(got)}", span
            )
        writes.append((j, v))
    return writes


def _type_words(t: tuple[Any, ...]) -> str:
    """A value type (a kind, a shape) as start's message says it: `a number vector of 16`."""
    return f"a {t[0]}" + (f" vector of {t[1][0]}" if t[1] else "")

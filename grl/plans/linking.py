"""Linking actions and plans (one family of state-machine elements, see
grl/signals/machine.py): compile each plan to its FSM, check calls, arities, `set!`
targets and recursion, name every signal the generated code will read (so the linker
computes it each cycle), and check the plans' writes once every signal is typed.
What the linker keeps is a `LinkedPlans`: it emits the code (emit.py) and says where
a plan is."""

from __future__ import annotations

import difflib
from collections.abc import Callable

from grl.errors import LinkError
from grl.reader.printer import write_string
from grl.signals.machine import Emission, Linked, Linking, Typing
from grl.signals.signal import Cell, Signal, StateElement
from grl.signals.table import SignalTable
from grl.source import Span

from . import emit
from .fsm import FSM, IDLE, Callee, check_recursion, compile_plan
from .model import Action, ActionGroup, Plan
from .vocabulary import KINDS, RESERVED


class LinkedPlans(Linked):
    """The actions and the compiled plans of a network, in definition order."""

    def __init__(self, actions: list[Action], fsms: list[FSM], reads: list) -> None:
        self.actions = actions
        self.fsms = fsms
        self.reads = reads

    def type_registers(self, typing: Typing) -> None:
        for f in self.fsms:  # outer let variables before inner ones
            for reg, init in f.lets:
                typing.type_like(reg, init)

    def check(self, typing: Typing) -> None:
        """What a plan writes into a register (a set!, the arguments of a call or a
        start) has the register's type and shape, fixed by its initial value."""
        for f in self.fsms:
            for st in f.states:
                for reg, value in st.own + st.writes:
                    if not isinstance(value, Signal):
                        continue
                    r, v = typing.type_of(reg), typing.type_of(value)
                    own_check = KINDS[st.kind].check  # e.g. a sleep's: a number of ms
                    if own_check is not None:
                        own_check(st, r, v)
                        continue
                    if "any" in (r.vtype, v.vtype) or (r.vtype, r.shape) == (v.vtype, v.shape):
                        continue
                    raise LinkError(
                        f"{f.plan.name}: type clash: {v.label} is {v.text} "
                        f"but {r.label} holds {r.text} (its initial value "
                        f"is {write_string(r.value)})",
                        st.span,
                    )

    def placed_reads(self) -> list[tuple[object, object]]:
        """What the code reads: each action's trigger and trigger-when and each plan's
        trigger every cycle (a plan reads its state register from `__st` itself); an
        action's terminate-when in the part of its code that runs while the action
        runs (the part: the Action); the rest inside the state (the part) reading it:
        its test, the callee it waits on, the values it writes, and the registers of
        its own it reads (`(register, None)` in `own`: a sleep's deadline in the
        state that waits on it)."""
        out: list[tuple[object, object]] = []
        for a in self.actions:
            out += [(a.trigger, None), (a.trigger_when, None), (a.terminate_when, a)]
        for f in self.fsms:
            out.append((f.plan.trigger, None))  # its state: read as __st[slot]
            for st in f.states:
                out += [(x, st) for x in (st.test, st.callee) if x is not None]
                for reg, value in st.own:
                    out.append((value, st) if isinstance(value, Signal) else (reg, st))
                out += [(v, st) for _, v in st.writes if isinstance(v, Signal)]
        return out

    def emit(self, emission: Emission) -> list[str]:
        return emit.emit(self.actions, self.fsms, emission)

    def describe(self, name: str, read: Callable[[Signal], object]) -> str | None:
        for f in self.fsms:
            if f.plan.name == name:
                sid = read(f.plan.state)
                if read(f.plan.trigger) is False:
                    return f"{name}: idle"
                if sid == IDLE:
                    return f"{name}: starting at its entry"
                if 0 <= sid < len(f.states):
                    return f.states[sid].description
                return f"{name}: starting"
        return None


def _split(elements: dict) -> tuple[dict[str, Action], dict[str, Plan]]:
    """By the names of their cells (`(define-signal b a)` makes b a name of a too)."""
    actions = {n: m for n, m in elements.items() if isinstance(m, Action)}
    plans = {n: m for n, m in elements.items() if isinstance(m, Plan)}
    return actions, plans


def _check_names(table: SignalTable, names) -> None:
    """`(define-signal wait (action ...))` passes the syntax check of define-action;
    a plan could never call it (`(wait)` is the wait form), so it is refused here."""
    for name in names:
        if name in RESERVED:
            cell = table.cells[name]
            what = "an action" if isinstance(cell.definition, ActionGroup) else "a plan"
            raise LinkError(
                f"{name} is a plan form and cannot name {what}",
                cell.defined_at or getattr(cell.definition, "span", None),
            )


def link_plans(elements: dict, linking: Linking) -> LinkedPlans:
    """The actions, the compiled plans (in definition order), and every signal
    their code reads, with the (name, span) of the action or plan that reads it."""
    table = linking.table
    actions, plans = _split(elements)
    _check_names(table, [*actions, *plans])

    def callee(name: str, span: Span | None) -> Callee:
        if name in actions:
            a = actions[name]
            return Callee(name, a.trigger, list(a.args.values()), list(a.args), False)
        if name in plans:
            p = plans[name]
            return Callee(name, p.trigger, list(p.args.values()), list(p.args), True)
        cell = table.cells.get(name)
        what = (
            f"is a {cell.role}, not an action or plan"
            if isinstance(cell, Cell) and cell.definition is not None
            else "is not defined"
        )
        close = difflib.get_close_matches(name, [*actions, *plans], n=1)
        hint = f" (did you mean {close[0]}?)" if close and what == "is not defined" else ""
        raise LinkError(
            f"{name} {what}: a plan can only call, start, stop and wait for "
            f"actions and plans{hint}",
            span,
        )

    def register(name: str, span: Span | None) -> StateElement:
        cell = table.cells.get(name)
        d = cell.definition if cell is not None else None
        if isinstance(d, StateElement) and d.state_kind == "register":
            return d
        raise LinkError(
            f"set!: {name} is not a register (define it with define-register, "
            "or bind it with let in the plan)",
            span,
        )

    fsms = {name: compile_plan(p, callee, register) for name, p in plans.items()}
    check_recursion(fsms, linking.changed)
    used: list[tuple[Signal, tuple[str, Span | None]]] = []  # with the owner, for messages
    for a in actions.values():
        used += [
            (x, (a.name, a.span))
            for x in (a.trigger, *a.args.values(), a.trigger_when, a.terminate_when)
        ]
    for f in fsms.values():
        p = f.plan
        owner = (p.name, p.span)
        used += [(x, owner) for x in (p.trigger, p.state, *p.args.values())]
        for st in f.states:
            here = (p.name, st.span or p.span)  # a state's signals: located at its form
            for reg, value in st.own + st.writes:
                used.append((reg, owner))
                if isinstance(value, Signal):
                    used.append((value, here))
            used += [(x, here) for x in (st.test, st.callee) if x is not None]
    return LinkedPlans(list(actions.values()), list(fsms.values()), used)

"""Linking actions and plans: find them in the signal table, compile each plan to
its FSM, check calls, arities, `set!` targets and recursion, and name every signal
the generated code will read (so the linker computes it each cycle)."""

from __future__ import annotations

import difflib

from grl.errors import LinkError
from grl.signals.signal import Cell, Signal, StateElement
from grl.signals.table import SignalTable
from grl.source import Span

from .forms import RESERVED
from .fsm import FSM, Callee, check_recursion, compile_plan
from .model import Action, ActionGroup, Plan


def actions_and_plans(table: SignalTable) -> tuple[dict[str, Action], dict[str, Plan]]:
    actions: dict[str, Action] = {}
    plans: dict[str, Plan] = {}
    for name, cell in table.cells.items():
        d = cell.definition
        if isinstance(d, ActionGroup):
            actions[name] = d.action
        elif isinstance(d, Plan):
            plans[name] = d
    return actions, plans


def _check_names(table: SignalTable, names) -> None:
    """`(define-signal wait (action ...))` passes the syntax check of define-action;
    a plan could never call it (`(wait)` is the wait form), so it is refused here."""
    for name in names:
        if name in RESERVED:
            cell = table.cells[name]
            what = "an action" if isinstance(cell.definition, ActionGroup) else "a plan"
            raise LinkError(f"{name} is a plan form and cannot name {what}",
                            cell.defined_at or getattr(cell.definition, "span", None))


def link_plans(table: SignalTable) -> tuple[list[Action], list[FSM], list[tuple]]:
    """The actions, the compiled plans (in definition order), and every signal
    their code reads, with the (name, span) of the action or plan that reads it."""
    actions, plans = actions_and_plans(table)
    _check_names(table, [*actions, *plans])

    def callee(name: str, span: Span | None) -> Callee:
        if name in actions:
            a = actions[name]
            return Callee(name, a.trigger, list(a.args.values()), list(a.args), False)
        if name in plans:
            p = plans[name]
            return Callee(name, p.trigger, list(p.args.values()), list(p.args), True)
        cell = table.cells.get(name)
        what = f"is a {cell.role}, not an action or plan" \
            if isinstance(cell, Cell) and cell.definition is not None else "is not defined"
        close = difflib.get_close_matches(name, [*actions, *plans], n=1)
        hint = f" (did you mean {close[0]}?)" if close and what == "is not defined" else ""
        raise LinkError(f"{name} {what}: a plan can only call, start, stop and wait for "
                        f"actions and plans{hint}", span)

    def register(name: str, span: Span | None) -> StateElement:
        cell = table.cells.get(name)
        d = cell.definition if cell is not None else None
        if isinstance(d, StateElement) and d.state_kind == "register":
            return d
        raise LinkError(f"set!: {name} is not a register (define it with define-register, "
                        "or bind it with let in the plan)", span)

    fsms = {name: compile_plan(p, callee, register) for name, p in plans.items()}
    check_recursion(fsms, table.changed())
    used: list[tuple[Signal, tuple[str, Span | None]]] = []  # with the owner, for messages
    for a in actions.values():
        used += [(x, (a.name, a.span)) for x in
                 (a.trigger, *a.args.values(), a.trigger_when, a.terminate_when)]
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
    return list(actions.values()), list(fsms.values()), used

"""Linking actions and plans (one family of state-machine elements, see
grl/signals/machine.py): compile each plan to its FSM, check calls, arities, `set!`
targets and recursion, name every signal the generated code will read (so the linker
computes it each cycle), and check the plans' writes once every signal is typed.
What the linker keeps is a `LinkedPlans`: it emits the code (emit.py) and says where
a plan is."""

from __future__ import annotations

import difflib
from collections.abc import Callable
from numbers import Integral

from grl.errors import LinkError
from grl.reader.printer import write_string
from grl.signals.machine import Code, Emission, Linked, Linking, Owner, StateMachine, Typing
from grl.signals.signal import Cell, Signal, StateElement
from grl.signals.table import SignalTable
from grl.source import Span

from . import emit
from .fsm import FSM, IDLE, Callee, check_recursion, compile_plan
from .model import Action, ActionGroup, Plan
from .vocabulary import KINDS, RESERVED


class LinkedPlans(Linked):
    """The actions and the compiled plans of a network, by the names of their cells,
    in definition order, and what each one's code reads."""

    def __init__(
        self, actions: dict[str, Action], fsms: dict[str, FSM], reads: dict[str, list]
    ) -> None:
        self.by_action = actions
        self.by_plan = fsms
        self.reads_by = reads
        self._writes: emit._Writes | None = None
        self._index: dict[str, int] = {}
        self._own_names: bool | None = None

    @property
    def actions(self) -> list[Action]:
        return list(self.by_action.values())

    @property
    def fsms(self) -> list[FSM]:
        return list(self.by_plan.values())

    def names(self) -> list[str]:
        return [*self.by_action, *self.by_plan]

    def _plain(self) -> bool:
        """Whether every element is under its own name only (found once)."""
        if self._own_names is None:
            every = [*self.by_action.items(), *((n, f.plan) for n, f in self.by_plan.items())]
            self._own_names = all(n == m.name for n, m in every)
        return self._own_names

    def type_registers_of(self, name: str, typing: Typing) -> None:
        f = self.by_plan.get(name)
        for reg, init in f.lets if f is not None else ():  # outer let variables first
            typing.type_like(reg, init)

    def check_of(self, name: str, typing: Typing) -> None:
        """What a plan writes into a register (a set!, the arguments of a call or a
        start) has the register's type and shape, fixed by its initial value."""
        f = self.by_plan.get(name)
        if f is None:
            return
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

    def placed_reads_of(self, name: str) -> list[tuple[object, object]]:
        """What the code reads: each action's trigger and trigger-when and each plan's
        trigger every cycle (a plan reads its state register from `__st` itself); an
        action's terminate-when in the part of its code that runs while the action
        runs (the part: the Action); the rest inside the state (the part) reading it:
        its test, the callee it waits on, the values it writes, and the registers of
        its own it reads (`(register, None)` in `own`: a sleep's deadline in the
        state that waits on it; the plan's code reads its wake time from `__st`)."""
        a = self.by_action.get(name)
        if a is not None:
            return [(a.trigger, None), (a.trigger_when, None), (a.terminate_when, a)]
        f = self.by_plan[name]
        out: list[tuple[object, object]] = [(f.plan.trigger, None)]  # its state: __st[slot]
        for st in f.states:
            out += [(x, st) for x in (st.test, st.callee) if x is not None]
            for reg, value in st.own:
                out.append((value, st) if isinstance(value, Signal) else (reg, st))
            out += [(v, st) for _, v in st.writes if isinstance(v, Signal)]
        return out

    def emit_element(self, name: str, emission: Emission) -> list[Code]:
        a = self.by_action.get(name)
        if a is not None:
            return emit.action_code(a, emission)
        if self._writes is None:
            self._writes = emit._Writes(self.fsms)
            self._index = {n: i for i, n in enumerate(self.by_plan)}
        self._writes.plan = self._index[name]
        return emit.plan_code(self.by_plan[name], self._writes, emission)

    def registers_of(self, name: str) -> list[StateElement]:
        """The trigger, the arguments, then (a plan's) its state and its own registers
        (let variables, sleep deadlines) in the order of their keys."""
        a = self.by_action.get(name)
        if a is not None:
            return a.registers()
        f = self.by_plan[name]
        own: dict[int, StateElement] = {}
        known = {id(r) for r in f.plan.registers()}
        for reg, _ in f.lets:
            if id(reg) not in known:
                own.setdefault(id(reg), reg)
        for st in f.states:
            for reg, _ in st.own:
                if isinstance(reg, StateElement) and id(reg) not in known:
                    own.setdefault(id(reg), reg)
        if isinstance(f.wake, StateElement):  # the plan's own wake time (several sleeps)
            own.setdefault(id(f.wake), f.wake)
        ordered = sorted(own.values(), key=lambda r: repr(r.key))
        return [*f.plan.registers(), f.plan.state, *ordered]

    def reads_of(self, name: str) -> list[tuple[object, Owner]]:
        return self.reads_by[name]

    def redefine(self, elements: dict, linking: Linking) -> LinkedPlans | None:
        """The family with `elements` replacing the actions and plans of their names:
        the same kind, the same argument names; each new plan compiled, the calls and
        recursion checked as `link_plans` checks them."""
        actions, fsms, reads = dict(self.by_action), dict(self.by_plan), dict(self.reads_by)
        for name, m in elements.items():
            old: StateMachine | None = actions.get(name)
            if old is None and name in fsms:
                old = fsms[name].plan
            if old is None or type(old) is not type(m) or list(old.args) != list(m.args):
                return None
            if old.name != name or m.name != name:
                return None  # an element under another cell's name too
        if not self._plain():
            return None  # an element under another cell's name
        _check_names(linking.table, list(elements))
        plans = {n: f.plan for n, f in fsms.items()}
        for name, m in elements.items():
            (actions if isinstance(m, Action) else plans)[name] = m
        callee, register = _lookups(linking.table, actions, plans)
        for name, m in elements.items():
            if isinstance(m, Action):
                reads[name] = _action_reads(m)
            else:
                fsms[name] = compile_plan(m, callee, register)
                reads[name] = _plan_reads(fsms[name])
        if any(_calls_back(fsms, name) for name in elements if name in fsms):
            return None  # recursion: the full link says where
        out = LinkedPlans(actions, fsms, reads)
        out._own_names = True  # (each new one is under its own name, checked above)
        if self._writes is not None:  # the same plans in the same places
            out._index = self._index
            owner = dict(self._writes.owner)
            for name in elements:
                if name in fsms:  # (the old plan's registers: no one's now)
                    for key in emit._Writes.of(self.by_plan[name], 0):
                        owner.pop(key, None)
                    owner.update(emit._Writes.of(fsms[name], self._index[name]))
            out._writes = emit._Writes(out.fsms, owner)
        return out

    def describe(self, name: str, read: Callable[[Signal], object]) -> str | None:
        for f in self.by_plan.values():
            if f.plan.name == name:
                sid = read(f.plan.state)
                if read(f.plan.trigger) is False:
                    return f"{name}: idle"
                if sid == IDLE:
                    return f"{name}: starting at its entry"
                if isinstance(sid, Integral) and 0 <= int(sid) < len(f.states):
                    return f.states[int(sid)].description
                return f"{name}: starting"
        return None


def _calls_back(fsms: dict[str, FSM], start: str) -> bool:
    """Whether plan `start` calls itself, directly or through others (the other plans
    were linked without recursion: any new cycle goes through a redefined plan)."""
    stack, seen = list(fsms[start].calls), set()
    while stack:
        name = stack.pop()
        if name == start:
            return True
        if name in seen or name not in fsms:
            continue
        seen.add(name)
        stack.extend(fsms[name].calls)
    return False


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
    callee, register = _lookups(table, actions, plans)
    fsms = {name: compile_plan(p, callee, register) for name, p in plans.items()}
    check_recursion(fsms, linking.changed)
    reads = {name: _action_reads(a) for name, a in actions.items()}
    reads.update((name, _plan_reads(f)) for name, f in fsms.items())
    return LinkedPlans(actions, fsms, reads)


def _lookups(table: SignalTable, actions: dict, plans: dict) -> tuple[Callable, Callable]:
    """What compile_plan looks names up with: a callee, a register (LinkError if none)."""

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

    return callee, register


def _action_reads(a: Action) -> list:
    """Every signal an action's code reads or writes, with its owner (for messages)."""
    owner = (a.name, a.span)
    return [(x, owner) for x in (a.trigger, *a.args.values(), a.trigger_when, a.terminate_when)]


def _plan_reads(f: FSM) -> list:
    p = f.plan
    owner = (p.name, p.span)
    used: list = [(x, owner) for x in (p.trigger, p.state, *p.args.values())]
    if f.wake is not None:
        used.append((f.wake, owner))
    for st in f.states:
        here = (p.name, st.span or p.span)  # a state's signals: located at its form
        for reg, value in st.own + st.writes:
            used.append((reg, owner))
            if isinstance(value, Signal):
                used.append((value, here))
        used += [(x, here) for x in (st.test, st.callee) if x is not None]
    return used

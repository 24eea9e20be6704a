"""The plan compiler: a plan's Step tree → the states of a finite-state transducer.

`C[form, next]` emits the states of `form` and wires its exit to `next`
(DESIGN.md, "How a plan compiles"). What each form compiles to, and its cycles, is
its entry's `states` in vocabulary.py (`vocabulary.table()` lists them); this module
sequences a body (`Builder.seq`) and hands each form a `Builder`.

DONE (reaching the end) clears the plan's own trigger and makes it idle.
"""

from __future__ import annotations

from collections.abc import Callable

from grl.errors import LinkError
from grl.signals.signal import Signal
from grl.source import Span

from . import vocabulary
from .model import Plan, Step

DONE = -2
IDLE = -1


class State:
    """One state: what it does when executed, and where it goes."""

    __slots__ = (
        "sid",
        "kind",
        "writes",
        "own",
        "test",
        "next",
        "alt",
        "thunk",
        "callee",
        "in_call",
        "description",
        "span",
    )

    def __init__(self, sid: int, kind: str, description: str, span: Span | None = None) -> None:
        self.sid = sid
        self.kind = kind  # a state kind of vocabulary.py: do, wait, branch, ...
        # (register signal, value: a signal, #t or #f): others' registers
        self.writes: list[tuple[Signal, object]] = []
        # (register, value signal | None: the state reads it): its own
        self.own: list[tuple[Signal, object]] = []
        self.test: object = None  # the signal tested by wait/branch states
        self.next = DONE
        self.alt = DONE
        self.thunk: object = None  # the Scheme procedure a scheme step runs
        self.callee: Signal | None = None  # the trigger waited on (wait-action / call)
        self.in_call = False  # the wait of a call: stopping the plan stops the callee
        self.description = description
        self.span = span  # the plan form this state belongs to


class Callee:
    """What the FSM needs of an action or plan it calls: its registers."""

    def __init__(self, name: str, trigger, args: list, arg_names: list[str], is_plan: bool) -> None:
        self.name = name
        self.trigger = trigger
        self.args = args
        self.arg_names = arg_names
        self.is_plan = is_plan


class FSM:
    """A compiled plan."""

    def __init__(self, plan: Plan) -> None:
        self.plan = plan
        self.states: list[State] = []
        self.entry = DONE
        # plans this plan calls, with the first call's location (the recursion check)
        self.calls: dict[str, Span | None] = {}
        # (register, initializer) of each let variable, outer before inner: the
        # linker gives a register the type and shape of its initializer
        self.lets: list[tuple] = []
        # the register its code compares with `__now` to skip while it sleeps (None: it
        # never does); `sleeps`: the registers of its states that sleep (`asleep`)
        self.wake: Signal | None = None
        self.sleeps: set[int] = set()


def _line(span: Span | None) -> str:
    return f"line {span.line}" if span is not None else "?"


class Builder:
    """What a plan form's `states` (vocabulary.py) is handed: `new` makes a state,
    `seq` compiles a body, `callee`/`target_of`/`register` look up what a form names
    (raising a located LinkError), `own` holds the ids of the plan's own registers
    (its arguments and let variables in scope), `fsm` is the FSM being built."""

    def __init__(
        self,
        plan: Plan,
        callee: Callable[[str, Span | None], Callee],
        register: Callable[[str, Span | None], Signal],
    ) -> None:
        self.plan = plan
        self.fsm = FSM(plan)
        self.callee = callee
        self.register = register
        self.own = {id(r) for r in plan.args.values()}

    def new(self, kind: str, what: str, span: Span | None, context: str) -> State:
        """A state of `kind`, described "plan: what (context, line n)"."""
        where = f"{context}, {_line(span)}" if context else _line(span)
        s = State(len(self.fsm.states), kind, f"{self.plan.name}: {what} ({where})", span)
        self.fsm.states.append(s)
        return s

    def target_of(self, step: Step, n_args: int) -> Callee:
        """The action or plan a call or start names, given `n_args` arguments."""
        c = self.callee(step.target_name(), step.span)
        if len(c.args) != n_args:
            raise LinkError(
                f"{self.plan.name}: {step.target} takes {len(c.args)} argument"
                f"{'s' if len(c.args) != 1 else ''}, given {n_args}",
                step.span,
            )
        if c.is_plan and step.kind == "call":
            self.fsm.calls.setdefault(c.name, step.span)
        return c

    def seq(self, steps: list[Step], nxt: int, context: str) -> int:
        """The states of `steps` in order, the last going to `nxt`: the first's id."""
        for step in reversed(steps):
            form = vocabulary.form_of(step.kind)
            if form is None:
                raise LinkError(f"{self.plan.name}: unknown plan form {step.kind}", step.span)
            nxt = form.states(self, step, nxt, context)
        return nxt


def compile_plan(
    plan: Plan,
    callee: Callable[[str, Span | None], Callee],
    register: Callable[[str, Span | None], Signal],
) -> FSM:
    """Compile `plan`; `callee(name, span)` gives a Callee, `register(name, span)` a
    global register signal (both raise LinkError when there is none)."""
    b = Builder(plan, callee, register)
    b.fsm.entry = b.seq(plan.steps, DONE, "")
    _wake_time(b.fsm)
    return b.fsm


def _wake_time(f: FSM) -> None:
    """The plan's wake time: the register of its one sleep (a state kind `asleep`); with
    several, the plan's own (`Plan.wake`), written with each of theirs (emit.py)."""
    regs: dict[int, Signal] = {}
    for st in f.states:
        if vocabulary.KINDS[st.kind].asleep:
            reg = st.own[0][0]
            regs.setdefault(id(reg), reg)
    if regs:
        f.sleeps = set(regs)
        f.wake = next(iter(regs.values())) if len(regs) == 1 else f.plan.wake


def check_recursion(fsms: dict[str, FSM], changed: tuple | list = ()) -> None:
    """Refuse a cycle in the plans' call graph, naming it.

    The cycle is reported from a plan in `changed` (those the transaction being
    linked defined) when it has one, so a recursion created by a redefinition is
    located at the new code: the call that closes the loop."""
    from grl.errors import CycleError

    state: dict[str, int] = {}
    path: list[str] = []

    def refuse(loop: list[str]) -> None:
        loop = loop[:-1]
        fresh = [i for i, n in enumerate(loop) if n in changed]
        k = fresh[-1] if fresh else 0
        loop = loop[k:] + loop[:k]
        loop.append(loop[0])
        what = f"{loop[0]} calls itself" if len(loop) == 2 else "mutual recursion"
        raise CycleError(
            f"recursive plans ({what}): {' -> '.join(loop)}; a plan may not "
            "call itself, directly or through other plans",
            fsms[loop[0]].calls[loop[1]],
        )

    def visit(name: str) -> None:
        state[name] = 1
        path.append(name)
        for callee in sorted(fsms[name].calls):
            if callee not in fsms:
                continue
            if state.get(callee) == 1:
                refuse(path[path.index(callee) :] + [callee])
            if callee not in state:
                visit(callee)
        path.pop()
        state[name] = 2

    for name in fsms:
        if name not in state:
            visit(name)

"""The plan compiler: a plan's Step tree → the states of a finite-state transducer.

`C[form, next]` emits the states of `form` and wires its exit to `next`
(DESIGN.md, "How a plan compiles"):

    form              states                                   cycles in the plan
    (scheme e)        S: run e                       -> next   1
    (set! r e)        S: r := e                      -> next   1
    (start (a e...))  S: a.trigger := #t, a.args := e -> next  1
    (stop a)          S: a.trigger := #f             -> next   1
    (wait-action a)   S: if a.trigger clear -> next, else stay  >= 1
    (a e ...)         start state, then wait-action state       >= 3
    (wait e)          S: if e -> next, else stay                >= 1
    (sleep ms)        S1: d := now_ms + ms -> S2; S2: if now_ms >= d -> next   >= 2
    (begin f ...)     the states of f ... in order (none for (begin))
    (if e c a)        T: if e -> C[c] else -> C[a]              1 + branch
    (while e b ...)   T: if e -> C[b ..., T] else -> next       1 per test + body
    (let ((v e)...) b)  S: v := e ... (all read the same cycle) -> C[b]   1 + body
    (let* ...)        one binding state per variable, then the body

DONE (reaching the end) clears the plan's own trigger and makes it idle.
"""

from __future__ import annotations

from grl.errors import LinkError
from grl.source import Span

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
        self.kind = kind  # do, wait, branch, sleep-arm, sleep-wait, scheme
        self.writes: list = []  # (register signal, value signal): others' registers
        self.own: list = []  # (register signal, value signal | "deadline"): this plan's
        self.test = None  # the signal tested by wait/branch states
        self.next = DONE
        self.alt = DONE
        self.thunk = None
        self.callee = None  # the trigger register waited on (wait-action / call)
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


def _line(span: Span | None) -> str:
    return f"line {span.line}" if span is not None else "?"


def compile_plan(plan: Plan, callee, register) -> FSM:
    """Compile `plan`; `callee(name, span)` gives a Callee, `register(name, span)` a
    global register signal (both raise LinkError when there is none)."""
    fsm = FSM(plan)
    own = {id(r) for r in plan.args.values()}

    def new(kind: str, what: str, span: Span | None, context: str) -> State:
        where = f"{context}, {_line(span)}" if context else _line(span)
        s = State(len(fsm.states), kind, f"{plan.name}: {what} ({where})", span)
        fsm.states.append(s)
        return s

    def target_of(step: Step, n_args: int) -> Callee:
        c = callee(step.target, step.span)
        if len(c.args) != n_args:
            raise LinkError(
                f"{plan.name}: {step.target} takes {len(c.args)} argument"
                f"{'s' if len(c.args) != 1 else ''}, given {n_args}",
                step.span,
            )
        if c.is_plan and step.kind == "call":
            fsm.calls.setdefault(c.name, step.span)
        return c

    def seq(steps: list[Step], nxt: int, context: str) -> int:
        for step in reversed(steps):
            nxt = one(step, nxt, context)
        return nxt

    def one(step: Step, nxt: int, context: str) -> int:
        k = step.kind
        if k == "begin":
            return seq(step.body, nxt, context)
        if k == "scheme":
            s = new("do", "running Scheme code", step.span, context)
            s.thunk = step.exprs[0]
            s.next = nxt
            return s.sid
        if k == "set!":
            target = step.target
            reg = target if not isinstance(target, str) else register(target, step.span)
            label = getattr(reg, "name", None) or str(target)
            label = label.removeprefix(f"{plan.name} arg ")  # an argument: its own name
            s = new("do", f"setting {label}", step.span, context)
            (s.own if id(reg) in own else s.writes).append((reg, step.exprs[0]))
            s.next = nxt
            return s.sid
        if k in ("start", "call"):
            c = target_of(step, len(step.exprs))
            wait = None
            if k == "call":
                wait = new("wait", f"waiting for {c.name}", step.span, context)
                wait.callee = c.trigger
                wait.in_call = True
                wait.next = nxt
            s = new(
                "do", f"{'calling' if k == 'call' else 'starting'} {c.name}", step.span, context
            )
            s.writes.append((c.trigger, True))
            s.writes.extend(zip(c.args, step.exprs))
            s.next = wait.sid if wait else nxt
            return s.sid
        if k == "stop":
            c = callee(step.target, step.span)
            s = new("do", f"stopping {c.name}", step.span, context)
            s.writes.append((c.trigger, False))
            s.next = nxt
            return s.sid
        if k == "wait-action":
            c = callee(step.target, step.span)
            s = new("wait", f"waiting for {c.name}", step.span, context)
            s.callee = c.trigger
            s.next = nxt
            return s.sid
        if k == "wait":
            s = new("wait", "waiting", step.span, context)
            s.test = step.exprs[0]
            s.next = nxt
            return s.sid
        if k == "sleep":
            deadline = step.regs[0]
            wait = new("sleep-wait", "sleeping", step.span, context)
            wait.own.append((deadline, None))
            wait.next = nxt
            arm = new("sleep-arm", "starting to sleep", step.span, context)
            arm.own.append((deadline, step.exprs[0]))
            arm.next = wait.sid
            return arm.sid
        if k == "if":
            t = new("branch", "testing", step.span, context or "if")
            t.test = step.exprs[0]
            t.next = seq(step.body, nxt, context or "if")
            t.alt = seq(step.alt, nxt, context or "if")
            return t.sid
        if k == "while":
            t = new("branch", "testing the loop", step.span, "while loop")
            t.test = step.exprs[0]
            t.next = seq(step.body, t.sid, "while loop")
            t.alt = nxt
            return t.sid
        if k in ("let", "let*"):
            s = new("do", "binding " + ", ".join(r.name for r in step.regs), step.span, context)
            s.own.extend(zip(step.regs, step.exprs))
            fsm.lets.extend(zip(step.regs, step.exprs))
            own.update(id(r) for r in step.regs)
            s.next = seq(step.body, nxt, context)
            return s.sid
        raise LinkError(f"{plan.name}: unknown plan form {k}", step.span)

    fsm.entry = seq(plan.steps, DONE, "")
    return fsm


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

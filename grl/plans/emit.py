"""Python code for actions and plans, generated into the step function (SPEC §7).

Runs after every signal of the cycle is computed and `__nx` holds the default next
state; every read is of a committed value (the locals the step function loaded). A
signal that only one state reads is computed first in that state's code, in the
cycles it runs (`Emission.local`, `LinkedPlans.placed_reads`).
Writes follow the commit order of SPEC §7: self-writes first (an action's trigger
update, a plan's completion and its own registers), then the writes of plans in
definition order, the later winning. The code is laid out in that order — actions
first, then plans in definition order — so a write can go straight into `__nx`,
except where a self-write comes later in the code than a write it must lose to: a
write to plan P's trigger or arguments by P itself or by a plan defined before P.
Those few are collected in `__w` and applied last.

Each action's and each plan's code is its own block (`action_code`, `plan_code`),
so that the generator can put each in a function of its own and a redefinition
regenerate only its block; the `__now` (the time in ms) and `__w` a block reads are
made by the generator (`Emission.use`).

Per plan, the shape of the code (S = state slot, T = trigger):

    __ps = __st[S]
    if <trigger> is False:             # stopped: go idle (stop the callee of a call)
        if __ps != IDLE: __nx[S] = IDLE; ...
    else:
        if __ps == IDLE: __ps = __nx[S] = ENTRY
        if __ps == <a waiting state>:  # the states plans spend their time in first
            ...
        elif __ps == <another state>: ...
"""

from __future__ import annotations

from grl.signals.machine import Code, Emission

from . import vocabulary
from .fsm import DONE, FSM, IDLE, State
from .model import WAKE_INIT, Action


class _Writes:
    """Where a plan's write to another register goes: `__nx` or `__w` (see above)."""

    def __init__(self, fsms: list[FSM], owner: dict[int, int] | None = None) -> None:
        if owner is None:
            owner = {}  # id(register) → index of the plan it belongs to
            for i, f in enumerate(fsms):
                owner.update(self.of(f, i))
        self.owner = owner
        self.deferred = False
        self.plan = 0  # the index of the plan whose code is being emitted

    @staticmethod
    def of(f: FSM, i: int) -> dict[int, int]:
        return {id(reg): i for reg in (f.plan.trigger, *f.plan.args.values())}

    def line(self, reg: object, j: int, value: str) -> str:
        if self.owner.get(id(reg), -1) >= self.plan:
            self.deferred = True
            return f"__w.append(({j}, {value}))"
        return f"__nx[{j}] = {value}"


def action_code(a: Action, emission: Emission) -> list[Code]:
    """The lines of action `a` (indented for the step function body)."""
    code, slot = emission.code, emission.slot
    t = slot(a.trigger)
    out = _own([f"    # action {a.name}", f"    if {code(a.trigger)} is not False:"])
    out += [x.indented("        ") for x in emission.local(a)]  # terminate-when: if running
    out += _own(_if(code(a.terminate_when), [f"__nx[{t}] = False"], "        "))
    stop = code(a.trigger_when)
    if stop != "False":
        out += _own([f"    elif {stop} is not False:", f"        __nx[{t}] = True"])
    return out


def _own(lines: list[str]) -> list[Code]:
    """The element's own lines (no signal's)."""
    return [Code(x) for x in lines]


def plan_code(f: FSM, writes: _Writes, emission: Emission) -> list[Code]:
    """The lines of plan `f` (its index in `writes`: `writes.plan`), each state's lines
    located at it (what a failing line belongs to, for the error of a failing cycle);
    the `__now` and `__w` it reads are asked for (`Emission.use`)."""
    at: dict[int, State] = {}  # index in the lines → state
    writes.deferred = False
    out = _plan(f, emission, writes, 0, at)
    if any(vocabulary.KINDS[st.kind].now for st in f.states):
        emission.use("__now")
    if writes.deferred:
        emission.use("__w")
    for i, line in enumerate(out):  # a state's lines run to the next test of __ps
        if i in at:
            emission.locate(i, at[i].description, at[i].span)
        elif line.text.lstrip().startswith(("if __ps", "elif __ps", "#")):
            emission.locate(i, None)
    return out


def _if(test: str, then: list[str], indent: str) -> list[str]:
    """`if test: then`, folded when the test is a constant."""
    if test == "True":
        return [indent + x for x in then]
    if test == "False":
        return [indent + "pass"]
    return [f"{indent}if {test} is not False:"] + [indent + "    " + x for x in then]


def _goto(f: FSM, target: int, slot) -> list[str]:
    s, t = slot(f.plan.state), slot(f.plan.trigger)
    if target == DONE:
        return [f"__nx[{s}] = {IDLE}", f"__nx[{t}] = False"]
    return [f"__nx[{s}] = {target}"]


def _plan(
    f: FSM, emission: Emission, writes: _Writes, base: int, states_at: dict[int, State]
) -> list[Code]:
    code, slot = emission.code, emission.slot
    p = f.plan
    s = slot(p.state)
    state_code = StateCode(f, code, slot, emission.name_of, writes)
    head = [
        f"    __ps = __st[{s}]",  # committed: read once, here
        f"    if {code(p.trigger)} is False:",
        f"        if __ps != {IDLE}:",
        f"            __nx[{s}] = {IDLE}",
    ]
    if f.wake is not None:  # stopped: awake, to start at once when started again
        head.append(f"            __nx[{slot(f.wake)}] = {WAKE_INIT!r}")
    # stopping a plan stops what it waits on in a call
    for st in (st for st in f.states if st.in_call):
        head += [
            f"            if __ps == {st.sid}:",
            "                " + writes.line(st.callee, slot(st.callee), "False"),
        ]
    # starting from idle: the entry state, recorded even if it stays (a wait)
    head += ["    else:", f"        if __ps == {IDLE}:"]
    head.append(
        f"            __ps = __nx[{s}] = {f.entry}"
        if f.entry != DONE
        else f"            __ps = {DONE}"
    )
    out = _own(head)
    at: dict[int, State] = {}  # index in `out` → the state whose lines start there
    # the waiting states first: they are where a running plan spends its cycles
    waiting = [vocabulary.KINDS[st.kind].waiting for st in f.states]
    order = [st for st, w in zip(f.states, waiting) if w]
    order += [st for st, w in zip(f.states, waiting) if not w]
    first = True
    for st in order:
        at[len(out)] = st
        out.append(
            Code(f"        {'if' if first else 'elif'} __ps == {st.sid}:  # {st.description}")
        )
        first = False
        out += [x.indented("            ") for x in emission.local(st)]
        out += _own(["            " + x for x in vocabulary.KINDS[st.kind].code(state_code, st)])
    if f.entry == DONE:
        out.append(Code(f"        {'if' if first else 'elif'} __ps == {DONE}:"))
        out += _own(["            " + line for line in _goto(f, DONE, slot)])
    title = [Code(f"    # plan {p.name}" + (f"  {p.span}" if p.span else ""))]
    if f.wake is not None:
        # a running plan that sleeps has nothing to do until its wake time: its code is
        # skipped, one comparison (the trigger is tested too: a stop must run it)
        title.append(
            Code(
                f"    if __now >= __st[{slot(f.wake)}] or {code(p.trigger)} is False:"
                f"  # {p.name}: awake, or stopped"
            )
        )
        out = [x.indented("    ") for x in out]
    states_at.update((base + len(title) + i, st) for i, st in at.items())
    return title + out


class StateCode:
    """What a state kind's code (vocabulary.py) is written with: `code(signal)` its
    committed value, `slot(register)`, `name_of(object)` a name bound to it, `value`
    the code of a written value (a signal or #t/#f), `own(register, text)` a write to
    the plan's own register, `write(register, text)` one to another's (ordered, see
    above), `goto(state id)` the transition, `when(test, lines)` a guarded block, `awake()`
    the end of a sleep."""

    def __init__(self, f: FSM, code, slot, name_of, writes: _Writes) -> None:
        self.f, self.code, self.slot, self.name_of, self.writes = f, code, slot, name_of, writes

    def value(self, v: object) -> str:
        return _value(v, self.code)

    def own(self, reg: object, value: str) -> str:
        wake = self.f.wake
        if id(reg) in self.f.sleeps and wake is not reg:  # the plan's wake time too
            return f"__nx[{self.slot(reg)}] = __nx[{self.slot(wake)}] = {value}"
        return f"__nx[{self.slot(reg)}] = {value}"

    def write(self, reg: object, value: str) -> str:
        return self.writes.line(reg, self.slot(reg), value)

    def goto(self, target: int) -> list[str]:
        return _goto(self.f, target, self.slot)

    def awake(self) -> list[str]:
        """The write that ends the plan's sleep (an `asleep` state moving on): its wake
        time reached at any time again, were `time` to start again from 0."""
        if self.f.wake is None:  # (its states are not `asleep`: no wake time)
            return []
        return [f"__nx[{self.slot(self.f.wake)}] = {WAKE_INIT!r}"]

    def when(self, test: str, then: list[str]) -> list[str]:
        return _if(test, then, "")


def _value(v: object, code) -> str:
    if v is True or v is False:
        return repr(v)
    return code(v)

"""Python code for actions and plans, generated into the step function (SPEC §7).

Runs after every signal of the cycle is computed and `__nx` holds the default next
state; every read is of a committed value (the locals the step function loaded).
Writes follow the commit order of SPEC §7: self-writes first (an action's trigger
update, a plan's completion and its own registers), then the writes of plans in
definition order, the later winning. The code is laid out in that order — actions
first, then plans in definition order — so a write can go straight into `__nx`,
except where a self-write comes later in the code than a write it must lose to: a
write to plan P's trigger or arguments by P itself or by a plan defined before P.
Those few are collected in `__w` and applied last.

Per plan, the shape of the code (S = state slot, T = trigger):

    __ps = <state>
    if <trigger> is False:             # stopped: go idle (stop the callee of a call)
        if __ps != IDLE: __nx[S] = IDLE; ...
    else:
        if __ps == IDLE: __ps = __nx[S] = ENTRY
        if __ps == <a waiting state>:  # the states plans spend their time in first
            ...
        elif __ps == <another state>: ...
"""

from __future__ import annotations

from grl.signals.machine import Emission

from .fsm import DONE, FSM, IDLE, State
from .model import Action

SLACK_MS = 1e-6
"""A sleep's deadline counts as reached up to rounding (1 ns): `time` is cycle * dt,
and (k + 5) * 0.01 * 1000 may fall just short of k * 0.01 * 1000 + 50."""


class _Writes:
    """Where a plan's write to another register goes: `__nx` or `__w` (see above)."""

    def __init__(self, fsms: list[FSM]) -> None:
        self.owner: dict[int, int] = {}  # id(register) → index of the plan it belongs to
        for i, f in enumerate(fsms):
            for reg in (f.plan.trigger, *f.plan.args.values()):
                self.owner[id(reg)] = i
        self.deferred = False
        self.plan = 0  # the index of the plan whose code is being emitted

    def line(self, reg: object, j: int, value: str) -> str:
        if self.owner.get(id(reg), -1) >= self.plan:
            self.deferred = True
            return f"__w.append(({j}, {value}))"
        return f"__nx[{j}] = {value}"


def emit(actions: list[Action], fsms: list[FSM], emission: Emission) -> list[str]:
    """Lines (indented for the step function body) for `actions` and `fsms`, each
    state's lines located at it (what a failing line belongs to, for the error of a
    failing cycle)."""
    code, slot, thunk_name = emission.code, emission.slot, emission.name_of
    out: list[str] = []
    for a in actions:
        t = slot(a.trigger)
        out += [f"    # action {a.name}", f"    if {code(a.trigger)} is not False:"]
        out += _if(code(a.terminate_when), [f"__nx[{t}] = False"], "        ")
        stop = code(a.trigger_when)
        if stop != "False":
            out += [f"    elif {stop} is not False:", f"        __nx[{t}] = True"]
    if not fsms:
        return out
    writes = _Writes(fsms)
    body: list[str] = []
    at: dict[int, State] = {}  # index in `body` → state
    if any(st.kind == "sleep-arm" for f in fsms for st in f.states):
        body.append("    __now = __t * 1000.0")
    for i, f in enumerate(fsms):
        writes.plan = i
        body += _plan(f, code, slot, thunk_name, writes, len(body), at)
    if writes.deferred:
        out.append("    __w = []")
    base = len(out)
    for i, text in enumerate(body):  # a state's lines run to the next test of __ps
        if i in at:
            emission.locate(base + i, at[i].description, at[i].span)
        elif text.lstrip().startswith(("if __ps", "elif __ps", "#")):
            emission.locate(base + i, None)
    out += body
    if writes.deferred:
        out += ["    for __j, __v in __w:", "        __nx[__j] = __v"]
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


def _plan(f: FSM, code, slot, thunk_name, writes: _Writes, base: int, states_at: dict) -> list[str]:
    p = f.plan
    s = slot(p.state)
    out = [
        f"    # plan {p.name}" + (f"  {p.span}" if p.span else ""),
        f"    __ps = {code(p.state)}",
        f"    if {code(p.trigger)} is False:",
        f"        if __ps != {IDLE}:",
        f"            __nx[{s}] = {IDLE}",
    ]
    # stopping a plan stops what it waits on in a call
    for st in (st for st in f.states if st.in_call):
        out += [
            f"            if __ps == {st.sid}:",
            "                " + writes.line(st.callee, slot(st.callee), "False"),
        ]
    # starting from idle: the entry state, recorded even if it stays (a wait)
    out += ["    else:", f"        if __ps == {IDLE}:"]
    out.append(
        f"            __ps = __nx[{s}] = {f.entry}"
        if f.entry != DONE
        else f"            __ps = {DONE}"
    )
    # the waiting states first: they are where a running plan spends its cycles
    order = [st for st in f.states if st.kind in ("wait", "sleep-wait")]
    order += [st for st in f.states if st.kind not in ("wait", "sleep-wait")]
    first = True
    for st in order:
        states_at[base + len(out)] = st
        out.append(f"        {'if' if first else 'elif'} __ps == {st.sid}:  # {st.description}")
        first = False
        out += ["            " + line for line in _state(f, st, code, slot, thunk_name, writes)]
    if f.entry == DONE:
        out.append(f"        {'if' if first else 'elif'} __ps == {DONE}:")
        out += ["            " + line for line in _goto(f, DONE, slot)]
    return out


def _state(f: FSM, st: State, code, slot, thunk_name, writes: _Writes) -> list[str]:
    lines: list[str] = []
    if st.kind == "do":
        if st.thunk is not None:
            lines.append(f"__call({thunk_name(st.thunk)}, ())")
        for reg, value in st.own:
            lines.append(f"__nx[{slot(reg)}] = {_value(value, code)}")
        for reg, value in st.writes:
            lines.append(writes.line(reg, slot(reg), _value(value, code)))
        return lines + _goto(f, st.next, slot)
    if st.kind == "wait":
        if st.callee is not None:
            return [f"if {code(st.callee)} is False:"] + [
                "    " + x for x in _goto(f, st.next, slot)
            ]
        return _if(code(st.test), _goto(f, st.next, slot), "")
    if st.kind == "branch":
        test = code(st.test)
        if test in ("True", "False"):
            return _goto(f, st.next if test == "True" else st.alt, slot)
        return (
            [f"if {test} is not False:"]
            + ["    " + x for x in _goto(f, st.next, slot)]
            + ["else:"]
            + ["    " + x for x in _goto(f, st.alt, slot)]
        )
    if st.kind == "sleep-arm":
        ((reg, ms),) = st.own
        # the deadline is kept less the slack, so the wait is one comparison
        return [f"__nx[{slot(reg)}] = __now + {code(ms)} - {SLACK_MS!r}"] + _goto(f, st.next, slot)
    if st.kind == "sleep-wait":
        ((reg, _),) = st.own
        return [f"if __now >= {code(reg)}:"] + ["    " + x for x in _goto(f, st.next, slot)]
    raise AssertionError(st.kind)


def _value(v: object, code) -> str:
    if v is True or v is False:
        return repr(v)
    return code(v)

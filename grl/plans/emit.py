"""Python code for actions and plans, generated into the step function (SPEC §7).

Runs after every signal of the cycle is computed and `__nx` holds the default next
state. Writes follow the commit order of SPEC §7: self-writes (an action's own
trigger update, a plan's completion and its own registers) go straight into `__nx`;
writes of plans to other registers are collected in `__w` in plan definition order
and applied last, so a caller's new trigger beats the callee's own "finished".
"""

from __future__ import annotations

from collections.abc import Callable

from .fsm import DONE, FSM, IDLE, State
from .model import Action


def emit(actions: list[Action], fsms: list[FSM], code: Callable[[object], str],
         slot: Callable[[object], int], thunk_name: Callable[[object], str],
         states_at: dict[int, State] | None = None) -> list[str]:
    """Lines (indented for the step function body) for `actions` and `fsms`.

    `states_at`, if given, receives the index in the result of each state's first
    line (what a failing line belongs to, for the error of a failing cycle)."""
    out: list[str] = []
    for a in actions:
        t = slot(a.trigger)
        out += [f"    # action {a.name}",
                f"    if {code(a.trigger)} is not False:",
                f"        if {code(a.terminate_when)} is not False:",
                f"            __nx[{t}] = False",
                f"    elif {code(a.trigger_when)} is not False:",
                f"        __nx[{t}] = True"]
    if fsms:
        out.append("    __w = []")
    for f in fsms:
        out += _plan(f, code, slot, thunk_name, len(out), states_at)
    if fsms:
        out += ["    for __j, __v in __w:", "        __nx[__j] = __v"]
    return out


def _goto(f: FSM, target: int, slot) -> list[str]:
    s, t = slot(f.plan.state), slot(f.plan.trigger)
    if target == DONE:
        return [f"__nx[{s}] = {IDLE}", f"__nx[{t}] = False"]
    return [f"__nx[{s}] = {target}"]


def _plan(f: FSM, code, slot, thunk_name, base: int, states_at: dict | None) -> list[str]:
    p = f.plan
    s, t = slot(p.state), slot(p.trigger)
    out = [f"    # plan {p.name}" + (f"  {p.span}" if p.span else ""),
           f"    __ps = __st[{s}]",
           f"    if __st[{t}] is False:",
           f"        if __ps != {IDLE}:",
           f"            __nx[{s}] = {IDLE}"]
    # stopping a plan stops what it waits on in a call
    for st in (st for st in f.states if st.in_call):
        out += [f"            if __ps == {st.sid}:",
                f"                __w.append(({slot(st.callee)}, False))"]
    # starting from idle: the entry state, recorded even if it stays (a wait)
    out += ["    else:",
            f"        if __ps == {IDLE}:",
            f"            __ps = {f.entry}"]
    if f.entry != DONE:
        out.append(f"            __nx[{s}] = {f.entry}")
    first = True
    for st in f.states:
        if states_at is not None:
            states_at[base + len(out)] = st
        out.append(f"        {'if' if first else 'elif'} __ps == {st.sid}:  # {st.description}")
        first = False
        out += ["            " + line for line in _state(f, st, code, slot, thunk_name)]
    out.append(f"        {'if' if first else 'elif'} __ps == {DONE}:")
    out += ["            " + line for line in _goto(f, DONE, slot)]
    return out


def _state(f: FSM, st: State, code, slot, thunk_name) -> list[str]:
    lines: list[str] = []
    if st.kind == "do":
        if st.thunk is not None:
            lines.append(f"__call({thunk_name(st.thunk)}, ())")
        for reg, value in st.own:
            lines.append(f"__nx[{slot(reg)}] = {_value(value, code)}")
        for reg, value in st.writes:
            lines.append(f"__w.append(({slot(reg)}, {_value(value, code)}))")
        return lines + _goto(f, st.next, slot)
    if st.kind == "wait":
        test = f"__st[{slot(st.callee)}] is False" if st.callee is not None \
            else f"{code(st.test)} is not False"
        return [f"if {test}:"] + ["    " + x for x in _goto(f, st.next, slot)]
    if st.kind == "branch":
        return ([f"if {code(st.test)} is not False:"]
                + ["    " + x for x in _goto(f, st.next, slot)]
                + ["else:"] + ["    " + x for x in _goto(f, st.alt, slot)])
    if st.kind == "sleep-arm":
        (reg, ms), = st.own
        return [f"__nx[{slot(reg)}] = __t * 1000.0 + {code(ms)}"] + _goto(f, st.next, slot)
    if st.kind == "sleep-wait":
        (reg, _), = st.own
        # a deadline reached up to rounding (1 ns) counts: `time` is cycle * dt, and
        # (k + 5) * 0.01 * 1000 may fall just short of k * 0.01 * 1000 + 50
        return [f"if __t * 1000.0 >= __st[{slot(reg)}] - 1e-6:"] + \
            ["    " + x for x in _goto(f, st.next, slot)]
    raise AssertionError(st.kind)


def _value(v: object, code) -> str:
    if v is True or v is False:
        return repr(v)
    return code(v)

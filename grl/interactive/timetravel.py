"""The debugger's meta-commands: break, look back, ask why, rewind, and what if.

They read the runtime's history (grl/runtime/history.py), which a session keeps for its
last `--history` seconds (default 60): every past cycle in it can be computed again
exactly, with the program that ran it.
"""

from __future__ import annotations

import base64
import io

from grl import GrlError, History, WhatIf
from grl.interactive.commands import command
from grl.interactive.session import BREAK_PREFIX, Break, Session
from grl.reader import write_string


def _history(s: Session) -> History:
    if s.rt.history is None:
        raise GrlError("this session keeps no history (--history 0)")
    return s.rt.history


def _cycle(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise GrlError(
            f"not a cycle: {text} (a cycle number, or -K for K cycles before the last)"
        ) from None


@command("at C EXPR  the value of EXPR at cycle C (-K: K cycles before the last)", whole=True)
def _at(s: Session, args: list[str]) -> None:
    c, _, expr = args[0].partition(" ")
    if not c or not expr.strip():
        raise GrlError("usage: ,at C EXPR")
    history = _history(s)
    with s.rt.lock:
        cycle = history.cycle_of(_cycle(c))
        value = history.at(cycle, expr.strip())
    s.write(f"{expr.strip()} at cycle {cycle} = {write_string(value)}")


@command("why NAME [C]  why NAME has its value (at cycle C, default the last)")
def _why(s: Session, args: list[str]) -> None:
    if len(args) not in (1, 2):
        raise GrlError("usage: ,why NAME [C]")
    history = _history(s)
    with s.rt.lock:
        lines = history.why(args[0], _cycle(args[1]) if len(args) == 2 else None)
    for line in lines:
        s.write(line)


@command(
    "break [EXPR]  pause when EXPR becomes true; without EXPR, list the breakpoints", whole=True
)
def _break(s: Session, args: list[str]) -> None:
    text = args[0]
    if not text:
        if not s.breaks:
            s.write("no breakpoints")
        for b in s.breaks:
            s.write(f"  break {b.number}: {b.text}")
        return
    number = s.next_break
    name = f"{BREAK_PREFIX}{number}"
    # a signal like any other, compiled into the network: refused if it does not link
    s.rt.eval(f"(define-signal {name} {text})", source=f"<break-{number}>")
    d = s.rt.definition(name)
    if d is None or d.type != "bool":
        s.rt.eval(f"(define-signal {name} #f)")  # out of the way: nothing reads it
        raise GrlError(f"a breakpoint is a boolean signal: {text} is of type {d and d.type}")
    s.next_break += 1
    with s.rt.lock:
        s.breaks.append(Break(number, text, name))
    s.write(f"break {number}: {text}")


@command("unbreak K  remove the breakpoint K")
def _unbreak(s: Session, args: list[str]) -> None:
    if len(args) != 1:
        raise GrlError("usage: ,unbreak K")
    number = _cycle(args[0])
    found = [b for b in s.breaks if b.number == number]
    if not found:
        raise GrlError(f"no breakpoint {number} (,break lists them)")
    with s.rt.lock:
        s.breaks.remove(found[0])
        if s.fired is found[0]:
            s.fired = None
    s.rt.eval(f"(define-signal {found[0].signal} #f)")  # a constant: nothing computed
    s.write(f"removed break {number}: {found[0].text}")


@command("rewind K  put the program and the simulated world back K cycles, and pause")
def _rewind(s: Session, args: list[str]) -> None:
    if len(args) != 1 or _cycle(args[0]) < 1:
        raise GrlError("usage: ,rewind K (K cycles, at least 1)")
    if s.host is not None:
        raise GrlError("a real robot's world cannot be put back: ,rewind is for the simulator")
    s.loop.pause()
    with s.rt.lock:
        k = _cycle(args[0])
        cycle = s.sim.rewind(k) if s.sim is not None else s.rt.rewind(k)
        s.rewound(cycle)
    s.write(f"rewound to cycle {cycle}, paused: ,resume or ,step runs it again")


@command("whatif [S]  the last S seconds (default all) of inputs through the current program")
def _whatif(s: Session, args: list[str]) -> None:
    seconds = float(args[0]) if args else None
    history = _history(s)
    with s.rt.lock:
        result = history.whatif(seconds)
    for line in result.lines():
        s.write(line)
    if s.frontend.rich and result.differs_at is not None:
        picture = _picture(result)
        if picture is not None:
            s.display(picture)


def _picture(result: WhatIf) -> dict[str, str] | None:
    """Both runs' outputs over time (None without matplotlib or a number to draw)."""
    from grl.sim import runs

    series = {}
    for name in result.outputs:
        old, new = runs.numbers(name, result.old[name]), runs.numbers(name, result.new[name])
        series.update({label: (old[label], new.get(label, [])) for label in old})
    try:
        fig = runs.two_runs(result.times, series)
    except GrlError:
        return None
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=80)
    return {
        "image/png": base64.b64encode(out.getvalue()).decode("ascii"),
        "text/plain": f"<picture: what happened and what if, cycles {result.first} to "
        f"{result.last}>",
    }

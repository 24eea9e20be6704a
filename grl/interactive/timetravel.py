"""The debugger's meta-commands: break, look back, ask why, rewind, and what if.

They read the runtime's history (grl/runtime/history.py), which a session keeps for its
last `--history` seconds (default 60): every past cycle in it can be computed again
exactly, with the program that ran it.
"""

from __future__ import annotations

import base64
import io
from collections import deque
from dataclasses import dataclass

from grl import GrlError, History, WhatIf
from grl.interactive.commands import command
from grl.interactive.control import number
from grl.interactive.session import OWN, Session
from grl.reader import write_string

BREAK = f"{OWN}break-"  # a breakpoint's signal: %break-1, ...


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


def _count(text: str, what: str) -> int:
    """A whole number of at least 1 (,rewind's cycles, ,unbreak's breakpoint)."""
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise GrlError(f"not {what}: {text} (a whole number, 1 or more)")
    return n


@command("at C EXPR  the value of EXPR at cycle C (-K: K cycles before the last)", whole=True)
def _at(s: Session, args: list[str]) -> None:
    c, _, expr = args[0].partition(" ")
    if not c or not expr.strip():
        raise GrlError("usage: ,at C EXPR")
    history = _history(s)
    with s.rt.lock:
        cycle = history.cycle_of(_cycle(c))
    value = history.at(cycle, expr.strip())  # the values under the lock, the rest not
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


@dataclass
class Break:
    """A breakpoint: its number, its expression's text, the signal that computes it."""

    number: int
    text: str
    signal: str
    was: bool = False  # its value in the last cycle: it fires when it becomes true


class Breakpoints:
    """A session's breakpoints, checked after each cycle (an `after_cycle` hook)."""

    def __init__(self, s: Session) -> None:
        self.session, self.rt = s, s.rt
        self.breaks: list[Break] = []
        self.next = 1
        s.after_cycle.append(self.check)

    def check(self) -> None:
        """Stop after the first cycle in which a breakpoint became true (under the lock:
        from the loop's thread, or ,step's worker)."""
        s = self.session
        if s.rt is not self.rt:  # a ,reset since: none of these is in its program
            return
        for b in self.breaks:
            try:
                now = s.rt.value(b.signal) is True
            except GrlError:  # not computed yet (defined since the last cycle)
                continue
            if now and not b.was and s.stopped is None:
                s.stop_here(f"break {b.number}: {b.text} at cycle {s.rt.cycle - 1}")
            b.was = now

    def again(self) -> None:
        """After a rewind: each remembers its value of the cycle before, as it was."""
        for b in self.breaks:
            try:
                b.was = self.rt.value(b.signal) is True
            except GrlError:
                b.was = False


def breakpoints(s: Session) -> Breakpoints:
    """The session's breakpoints, which its after-cycle hook holds: made with its runtime
    (a ,reset's new one has none)."""
    for hook in list(s.after_cycle):
        points = getattr(hook, "__self__", None)
        if isinstance(points, Breakpoints):
            if points.rt is s.rt:
                return points
            s.after_cycle.remove(hook)
    return Breakpoints(s)


@command("break [EXPR]  pause when EXPR becomes true (without EXPR: the list)", whole=True)
def _break(s: Session, args: list[str]) -> None:
    text = args[0]
    points = breakpoints(s)
    if not text:
        if not points.breaks:
            s.write("no breakpoints")
        for b in points.breaks:
            s.write(f"  break {b.number}: {b.text}")
        return
    number = points.next
    name = f"{BREAK}{number}"
    # a signal like any other, compiled into the network: refused if it does not link
    s.rt.eval(f"(define-signal {name} {text})", source=f"<break-{number}>")
    d = s.rt.definition(name)
    if d is None or d.type != "bool":
        s.rt.eval(f"(define-signal {name} #f)")  # out of the way: nothing reads it
        raise GrlError(f"a breakpoint is a boolean signal: {text} is of type {d and d.type}")
    points.next += 1
    with s.rt.lock:
        points.breaks.append(Break(number, text, name))
    s.write(f"break {number}: {text}")


@command("unbreak K  remove the breakpoint K")
def _unbreak(s: Session, args: list[str]) -> None:
    if len(args) != 1:
        raise GrlError("usage: ,unbreak K")
    number = _count(args[0], "a breakpoint's number")
    points = breakpoints(s)
    found = [b for b in points.breaks if b.number == number]
    if not found:
        raise GrlError(f"no breakpoint {number} (,break lists them)")
    with s.rt.lock:
        points.breaks.remove(found[0])
    s.rt.eval(f"(define-signal {found[0].signal} #f)")  # a constant: nothing computed
    s.write(f"removed break {number}: {found[0].text}")


@command("rewind K  put the program and the simulated world back K cycles, and pause")
def _rewind(s: Session, args: list[str]) -> None:
    if len(args) != 1:
        raise GrlError("usage: ,rewind K (K cycles, at least 1)")
    k = _count(args[0], "a number of cycles")
    if s.host is not None:
        raise GrlError("a real robot's world cannot be put back: ,rewind is for the simulator")
    _history(s)
    running = s.loop.running
    s.loop.pause()
    try:
        with s.rt.lock:
            cycle = s.sim.rewind(k) if s.sim is not None else s.rt.rewind(k)
            _rewound(s, cycle)
    except GrlError:
        if running:  # refused: nothing changed, the loop goes on
            s.loop.resume()
        raise
    s.write(f"rewound to cycle {cycle}, paused: ,resume or ,step runs it again")


def _rewound(s: Session, cycle: int) -> None:
    """The program was put back to just before `cycle`: what the session kept of the
    cycles since goes too (the caller holds the lock)."""
    kept = s.rt.time  # the rewound runtime's: that of the cycle before `cycle`
    s.values = deque((row for row in s.values if row[0] <= kept), s.values.maxlen)
    s.stopped = None
    s.restart_trace()
    breakpoints(s).again()


@command("whatif [S]  the last S seconds (default all) of inputs through the current program")
def _whatif(s: Session, args: list[str]) -> None:
    seconds = number(args[0]) if args else None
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

    try:
        fig = runs.two_runs(result.times, runs.series(result.outputs, result.old, result.new))
    except GrlError:
        return None
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=80)
    return {
        "image/png": base64.b64encode(out.getvalue()).decode("ascii"),
        "text/plain": f"<picture: what happened and what if, cycles {result.first} to "
        f"{result.last}>",
    }

"""The meta-commands that run the session: the loop, the program, the session itself."""

from __future__ import annotations

import math
import time

from grl import GrlError
from grl.interactive.commands import command, usage_lines
from grl.interactive.session import Quit, Session


@command("help  this list")
def _help(s: Session, args: list[str]) -> None:
    s.write(
        f"Type any GRL or Scheme form; a{'n' if s.unit[0] in 'aeiou' else ''} {s.unit}'s "
        "forms are one transaction, and a redefinition takes effect at the next cycle."
    )
    s.write("*1 *2 *3 are the last results, *e the last error. Meta-commands:")
    for line in usage_lines():
        s.write(line)


@command("load FILE  evaluate a file (one transaction)")
def _load(s: Session, args: list[str]) -> None:
    if len(args) != 1:
        raise GrlError("usage: ,load FILE")
    s.load(args[0])


@command("run [HZ]  run the control loop (at HZ cycles a second)")
def _run(s: Session, args: list[str]) -> None:
    hz = number(args[0]) if args else None
    s.loop.resume(hz)
    s.write(f"running at {s.loop.hz:g} Hz")


@command("pause  pause the control loop")
def _pause(s: Session, args: list[str]) -> None:
    s.loop.pause()
    with s.rt.lock:  # a cycle already under way ends first: the count is the last one
        s.write(f"paused at cycle {s.rt.cycle}")


@command("resume  continue the control loop")
def _resume(s: Session, args: list[str]) -> None:
    s.loop.resume()
    s.write(f"running at {s.loop.hz:g} Hz from cycle {s.rt.cycle}")


@command("step [N]  pause, then run N cycles (default 1)")
def _step(s: Session, args: list[str]) -> None:
    n = int(number(args[0])) if args else 1
    s.loop.pause()
    try:
        s.run_cycles(n)
    except KeyboardInterrupt:
        s.write(f"interrupted after cycle {s.rt.cycle - 1}")
    s.write(f"cycle {s.rt.cycle}")
    for name in s.watched:
        s.write(f"  {name} = {s.value_text(name)}")


@command("stop [NAME ...]  pause the control loop, or stop the actions or plans named")
def _stop(s: Session, args: list[str]) -> None:
    if not args:
        _pause(s, args)
        return
    for name in args:
        s.rt.stop(name)
        s.write(f"stopped {name}")


@command("sim [WORLD]  drive the simulated robot in WORLD (default arena)")
def _sim(s: Session, args: list[str]) -> None:
    if s.host is not None:
        raise GrlError("this session drives a robot: ,sim is for a session without one")
    s.use_world(args[0] if args else "arena")
    if s.sim is not None:
        s.write(f"the simulated robot in {s.sim.world.name} is driven by base")


@command("stats  rate, lateness, time per cycle, overruns, the last relink")
def _stats(s: Session, args: list[str]) -> None:
    loop = s.loop
    s.write(
        f"target {loop.hz:g} Hz, achieved {loop.rate:.1f} Hz "
        f"({'running' if loop.running else 'paused'})"
    )
    s.write(f"cycles: {s.rt.cycle} (the loop ran {loop.cycles})")
    s.write(
        f"time per cycle: {1000 * loop.cycle_time:.3f} ms; "
        f"worst lateness: {1000 * loop.lateness_max:.1f} ms; "
        f"late cycles: {loop.late} (started over half a period after their deadline)"
    )
    s.write(relink_line(s))
    s.write(history_line(s))
    overruns = s.rt.overruns
    if not overruns.count:
        s.write("overruns: none (no cycle took longer than its period)")
        return
    s.write(f"overruns: {overruns.count} cycles took longer than their period")
    if overruns.told is not None:
        s.write(f"  told: {overruns.told}")
    if overruns.last is not None and overruns.last is not overruns.told:
        s.write(f"  the last: {overruns.last}")


def history_line(s: Session) -> str:
    """What the history holds and what it costs."""
    history = s.rt.history
    if history is None:
        return "history: none kept (--history 0)"
    held = len(history.frames)
    return (
        f"history: {history.describe_span()} ({held} of at most {history.capacity} cycles, "
        f"{s.history_seconds:g} s; about {history.memory() / 1e6:.1f} MB)"
    )


def relink_line(s: Session) -> str:
    """How the last definition was linked: only what changed, or everything and why."""
    step = s.rt.step_function
    if step is None or s.rt.generation <= 1:
        return "last relink: none yet"
    if step.incremental:
        return f"last relink: incremental (generation {s.rt.generation})"
    why = step.why_full_relink or "the first link"
    return f"last relink: full (generation {s.rt.generation}): {why}"


@command("time EXPR  evaluate and say how long it took", whole=True)
def _time(s: Session, args: list[str]) -> None:
    started = time.perf_counter()
    s.evaluate(args[0])
    s.write(f"; {1000 * (time.perf_counter() - started):.3f} ms")


@command("allow NAME ...  let the next input change these inputs' or outputs' type or shape")
def _allow(s: Session, args: list[str]) -> None:
    if not args:
        raise GrlError("usage: ,allow NAME ...")
    s.rt.allow_change(*args)
    s.write(
        f"the next input may change {' '.join(args)} (what feeds or reads it must "
        "then agree, or the loop pauses)"
    )


@command("reset  a fresh runtime (reloading the file)")
def _reset(s: Session, args: list[str]) -> None:
    s.reset()
    s.write("reset" + (f": reloaded {s.file}" if s.file else ""))


@command("quit  leave (Ctrl-D too)")
def _quit(s: Session, args: list[str]) -> None:
    raise Quit


def number(text: str) -> float:
    """A meta-command's positive finite number argument."""
    try:
        v = float(text)
    except ValueError:
        raise GrlError(f"not a number: {text}") from None
    if not math.isfinite(v) or v <= 0:
        raise GrlError(f"must be a finite number above zero: {text}")
    return v

"""The meta-commands: `,name args` at the prompt."""

from __future__ import annotations

import fnmatch
import math
import threading
import time
from collections.abc import Callable

from grl import GrlError
from grl.reader import write_string
from grl_repl.session import Quit, Session

COMMANDS: dict[str, tuple[Callable[[Session, list[str]], None], str]] = {}


def command(usage: str):
    def register(f):
        COMMANDS[usage.split()[0]] = (f, usage)
        return f

    return register


def run_command(session: Session, text: str) -> None:
    """Run the meta-command `text` (without its comma)."""
    name, _, rest = text.partition(" ")
    entry = COMMANDS.get(name)
    if entry is None:
        matches = [c for c in COMMANDS if c.startswith(name)] if name else []
        if len(matches) != 1:
            session.write(f"unknown command ,{name} (,help lists them)")
            return
        entry = COMMANDS[matches[0]]
    try:
        entry[0](session, rest.split() if entry[0] is not _time else [rest])
    except GrlError as e:
        session._error(e)


@command("help  this list")
def _help(s: Session, args: list[str]) -> None:
    s.write("Type any GRL or Scheme form; a redefinition takes effect at the next cycle.")
    s.write("*1 *2 *3 are the last results, *e the last error. Meta-commands:")
    for _, usage in COMMANDS.values():
        head, _, what = usage.partition("  ")
        s.write(f"  ,{head:<18} {what.strip()}")


@command("load FILE  evaluate a file (one transaction)")
def _load(s: Session, args: list[str]) -> None:
    if len(args) != 1:
        s.write("usage: ,load FILE")
        return
    before = s._definitions()
    s.rt.load(args[0])
    for line in s._changes(before):
        s.write(line)
    s._attach()
    s.write(f"loaded {args[0]}")


@command("run [HZ]  run the control loop (at HZ cycles a second)")
def _run(s: Session, args: list[str]) -> None:
    hz = _number(args[0]) if args else None
    s.loop.resume(hz)
    s.write(f"running at {s.loop.hz:g} Hz")


@command("pause  pause the control loop")
def _pause(s: Session, args: list[str]) -> None:
    s.loop.pause()
    s.write(f"paused at cycle {s.rt.cycle}")


@command("resume  continue the control loop")
def _resume(s: Session, args: list[str]) -> None:
    s.loop.resume()
    s.write(f"running at {s.loop.hz:g} Hz from cycle {s.rt.cycle}")


@command("step [N]  pause, then run N cycles (default 1)")
def _step(s: Session, args: list[str]) -> None:
    n = int(_number(args[0])) if args else 1
    s.loop.pause()
    # The cycles run in a worker thread: Ctrl-C (which only reaches the main thread)
    # then stops them between cycles, never in the middle of one's commit.
    stop = threading.Event()
    failure: list[BaseException] = []

    def work() -> None:
        try:
            with s.rt.lock:
                for _ in range(n):
                    if stop.is_set():
                        return
                    s._cycle()
        except BaseException as e:  # reported by the main thread below
            failure.append(e)

    worker = threading.Thread(target=work, name="grl-step", daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(0.05)
    except KeyboardInterrupt:
        stop.set()
        worker.join()
        s.write(f"interrupted after cycle {s.rt.cycle - 1}")
    if failure:
        raise failure[0]
    s.write(f"cycle {s.rt.cycle}")
    for name in s.watched:
        s.write(f"  {name} = {_value(s, name)}")


@command("watch NAME ...  show signals' values in the toolbar")
def _watch(s: Session, args: list[str]) -> None:
    known = set(s.rt.names()) | {"time", "dt", "cycle"}
    for name in args:
        if name not in known:
            s.write(f"no signal named {name}")
        elif name not in s.watched:
            s.watched.append(name)
    s.sync_watch()
    s.write("watching: " + (" ".join(s.watched) or "nothing"))


@command("unwatch [NAME ...]  stop watching (all, without names)")
def _unwatch(s: Session, args: list[str]) -> None:
    s.watched = [n for n in s.watched if args and n not in args]
    s.sync_watch()
    s.write("watching: " + (" ".join(s.watched) or "nothing"))


@command("record [FILE.mcap | stop]  record the cycles to an MCAP file, or finish it")
def _record(s: Session, args: list[str]) -> None:
    if not args:
        rec = s.recording
        s.write(f"recording to {rec.file.path}" if rec is not None else "not recording")
    elif args == ["stop"]:
        s.stop_recording()
    elif len(args) == 1 and args[0].endswith(".mcap"):
        s.start_recording(args[0])
    else:
        s.write("usage: ,record FILE.mcap  or  ,record stop")


@command("trace NAME ...  print signals' values in every cycle they change")
def _trace(s: Session, args: list[str]) -> None:
    known = set(s.rt.names()) | {"time", "dt", "cycle"}
    with s.rt.lock:
        for name in args:
            if name not in known:
                s.write(f"no signal named {name}")
            elif name not in s.traced:
                s.traced.append(name)
        s._traced_last = []
    s.write("tracing: " + (" ".join(s.traced) or "nothing"))


@command("untrace [NAME ...]  stop tracing (all, without names)")
def _untrace(s: Session, args: list[str]) -> None:
    with s.rt.lock:
        s.traced = [n for n in s.traced if args and n not in args]
        s._traced_last = []
    s.write("tracing: " + (" ".join(s.traced) or "nothing"))


@command("signals [PATTERN]  named signals and their values (PATTERN: a glob)")
def _signals(s: Session, args: list[str]) -> None:
    pattern = args[0] if args else "*"
    if not any(c in pattern for c in "*?["):
        pattern = f"*{pattern}*"
    roles = {d.name: d.role for d in s.rt.definitions()}
    for name in s.rt.names():
        if fnmatch.fnmatchcase(name, pattern):
            s.write(f"  {name:<20} {roles.get(name, 'signal'):<9} {_value(s, name)[:60]}")


@command("plans  every plan and action with its state")
def _plans(s: Session, args: list[str]) -> None:
    with s.rt.lock:
        callees = s.callees()
        if not callees:
            s.write("no plans or actions")
        for name, is_plan in callees:
            running = "running" if s.rt.running(name) else "idle"
            state = f"  {s.rt.plan_state(name)}" if is_plan else ""
            s.write(f"  {name:<16} {'plan' if is_plan else 'action':<7} {running:<8}{state}")


@command("show NAME  a definition: where it is, and its generated code")
def _show(s: Session, args: list[str]) -> None:
    if len(args) != 1:
        s.write("usage: ,show NAME")
        return
    name = args[0]
    d = s.rt.definition(name)
    if d is not None:
        s.write(f"{name}: {d.role}" + (f" at {d.span}" if d.span is not None else ""))
        if d.span is not None:
            from grl.reader import source_line

            line = source_line(d.span.source, d.span.line)
            if line:
                s.write(f"  {line.rstrip()}")
        s.write(s.rt.generated_source(name))
        return
    if s.rt.is_bound(name):
        s.write(f"{name} = {write_string(s.rt.lookup(name))}")
        return
    s.write(f"nothing is named {name}")


@command("stats  rate, lateness, time per cycle, overruns")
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
    overruns = s.rt.overruns
    if not overruns.count:
        s.write("overruns: none (no cycle took longer than its period)")
        return
    s.write(f"overruns: {overruns.count} cycles took longer than their period")
    if overruns.told is not None:
        s.write(f"  told: {overruns.told}")
    if overruns.last is not None and overruns.last is not overruns.told:
        s.write(f"  the last: {overruns.last}")


@command("time EXPR  evaluate and say how long it took")
def _time(s: Session, args: list[str]) -> None:
    started = time.perf_counter()
    s.evaluate(args[0])
    s.write(f"; {1000 * (time.perf_counter() - started):.3f} ms")


@command("allow NAME ...  let the next input change these inputs' or outputs' type or shape")
def _allow(s: Session, args: list[str]) -> None:
    if not args:
        s.write("usage: ,allow NAME ...")
        return
    s.rt.allow_change(*args)
    s.write(
        f"the next input may change {' '.join(args)} (what feeds or reads it must "
        "then agree, or the loop pauses)"
    )


@command("reset  a fresh runtime (reloading the file)")
def _reset(s: Session, args: list[str]) -> None:
    running = s.loop.running
    if s.recording is not None:  # a fresh runtime is another run: ,record FILE.mcap records it
        s.stop_recording()
    s.close()
    s.last_error = s.toolbar_error = None
    s._start(running)
    s.write("reset" + (f": reloaded {s.file}" if s.file else ""))


@command("quit  leave (Ctrl-D too)")
def _quit(s: Session, args: list[str]) -> None:
    raise Quit


def _number(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise GrlError(f"not a number: {text}") from None
    if not math.isfinite(v) or v <= 0:
        raise GrlError(f"must be a finite number above zero: {text}")
    return v


def _value(s: Session, name: str) -> str:
    try:
        with s.rt.lock:
            return write_string(s.rt.value(name))
    except GrlError as e:
        return f"({e.sentence() if hasattr(e, 'sentence') else e})"

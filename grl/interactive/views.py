"""The meta-commands that look at the program: watched and traced signals, tables,
definitions, plans, pictures, recordings.

What a command shows as a table or a picture goes through `session.display` ({MIME type:
data}): a notebook shows it in the cell, the REPL writes its text (a picture it saves).
"""

from __future__ import annotations

import base64
import fnmatch
import html
import io
import shutil
import subprocess
import threading

from grl import GrlError
from grl.interactive.commands import command
from grl.interactive.session import Session
from grl.reader import write_string

CLOCKS = ("time", "dt", "cycle")


def known(s: Session, names: list[str]) -> list[str]:
    """The names that are signals (or clocks); an error for the first that is not."""
    signals = set(s.rt.names()) | set(CLOCKS)
    for name in names:
        if name not in signals:
            raise GrlError(f"no signal named {name}")
    return names


@command("watch NAME ...  show signals' values in the toolbar")
def _watch(s: Session, args: list[str]) -> None:
    for name in known(s, args):
        if name not in s.watched:
            s.watched.append(name)
    s.sync_watch()
    s.write("watching: " + (" ".join(s.watched) or "nothing"))


@command("unwatch [NAME ...]  stop watching (all, without names)")
def _unwatch(s: Session, args: list[str]) -> None:
    s.watched = [n for n in s.watched if args and n not in args]
    s.sync_watch()
    s.write("watching: " + (" ".join(s.watched) or "nothing"))


@command("trace NAME ... [N]  print signals' values when they change; with N, a table of N cycles")
def _trace(s: Session, args: list[str]) -> None:
    if args and args[-1].isdigit():
        _trace_table(s, args[:-1], int(args[-1]))
        return
    with s.rt.lock:
        for name in known(s, args):
            if name not in s.traced:
                s.traced.append(name)
        s.restart_trace()
    s.write("tracing: " + (" ".join(s.traced) or "nothing"))


@command("untrace [NAME ...]  stop tracing (all, without names)")
def _untrace(s: Session, args: list[str]) -> None:
    with s.rt.lock:
        s.traced = [n for n in s.traced if args and n not in args]
        s.restart_trace()
    s.write("tracing: " + (" ".join(s.traced) or "nothing"))


def _trace_table(s: Session, names: list[str], n: int) -> None:
    if not names or n == 0:
        raise GrlError("usage: ,trace NAME ... N (N cycles, at least 1)")
    s.recorded = list(dict.fromkeys([*s.recorded, *known(s, names)]))  # ,plot draws them
    rows = record(s, names, n)
    s.display(table(["cycle", "time", *names], rows))


def record(s: Session, names: list[str], n: int) -> list[tuple[object, ...]]:
    """The next `n` cycles' (cycle, time, values...): run by the loop if it is running,
    else stepped here (an interrupt stops between two cycles)."""
    rows: list[tuple[object, ...]] = []
    full = threading.Event()

    def take() -> None:
        if len(rows) < n:
            rows.append((s.rt.cycle - 1, s.rt.time, *(_value(s, m) for m in names)))
        if len(rows) >= n:
            full.set()

    s.after_cycle.append(take)
    try:
        if s.loop.running:
            while not full.wait(0.05):
                if not s.loop.running:  # a cycle failed and paused the loop
                    break
        else:
            s.run_cycles(done=full)
    finally:
        s.after_cycle.remove(take)
    return rows


def _value(s: Session, name: str) -> object:
    try:
        return s.rt.value(name)
    except GrlError:
        return None


def table(header: list[str], rows: list[tuple[object, ...]]) -> dict[str, str]:
    """Rows as text/plain (aligned columns) and text/html (a table)."""
    cells = [[_cell(v) for v in row] for row in rows]
    widths = [
        max(len(h), *(len(r[i]) for r in cells)) if cells else len(h) for i, h in enumerate(header)
    ]
    lines = ["  ".join(h.rjust(w) for h, w in zip(header, widths))]
    lines += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells]
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in cells
    )
    return {
        "text/plain": "\n".join(lines),
        "text/html": f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>",
    }


def _cell(v: object) -> str:
    if isinstance(v, float) and not isinstance(v, bool):
        return f"{v:.6g}"
    return "?" if v is None else write_string(v)


@command("signals [PATTERN]  named signals and their values (PATTERN: a glob)")
def _signals(s: Session, args: list[str]) -> None:
    pattern = args[0] if args else "*"
    if not any(c in pattern for c in "*?["):
        pattern = f"*{pattern}*"
    roles = {d.name: d.role for d in s.rt.definitions()}
    for name in s.program_names():
        if fnmatch.fnmatchcase(name, pattern):
            s.write(f"  {name:<20} {roles.get(name, 'signal'):<9} {s.value_text(name)[:60]}")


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


@command("show NAME [--dot]  a definition and its generated code, or its network (SVG)")
def _show(s: Session, args: list[str]) -> None:
    if "--dot" in args:
        _show_dot(s, [a for a in args if a != "--dot"])
        return
    if len(args) != 1:
        raise GrlError("usage: ,show NAME")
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


def _show_dot(s: Session, names: list[str]) -> None:
    if len(names) > 1:
        raise GrlError("usage: ,show [NAME] --dot")
    name = names[0] if names else ""
    if name:
        known(s, [name])
    with s.rt.lock:
        dot = s.rt.dot(name or None)
    if name and f'"{name}\\n' not in dot:
        raise GrlError(
            f"{name} is a group or a constant: ,show NAME --dot draws a "
            "signal's network (without NAME, the whole program's)"
        )
    svg = _svg(dot)
    if svg is None:
        s.write("Graphviz is not installed (no dot command): the network as DOT text")
        s.display({"text/plain": dot})
    else:
        s.display({"image/svg+xml": svg, "text/plain": dot})


def _svg(dot: str) -> str | None:
    """`dot` laid out by Graphviz as SVG, or None without Graphviz."""
    program = shutil.which("dot")
    if program is None:
        return None
    try:
        done = subprocess.run(
            [program, "-Tsvg"], input=dot, capture_output=True, text=True, timeout=30, check=False
        )
    except (OSError, subprocess.TimeoutExpired) as e:
        raise GrlError(f"Graphviz failed: {e}") from None
    if done.returncode != 0:
        raise GrlError(f"Graphviz failed: {done.stderr.strip()}")
    return done.stdout


@command("plot [NAME ...]  the world, the robot's path and traced signals, as a picture")
def _plot(s: Session, args: list[str]) -> None:
    from grl.sim import figure

    history = list(s.values)
    recorded = {name for _, row in history for name in row}
    for name in args:
        if name not in recorded:
            raise GrlError(f"no values of {name} to plot: ,trace {name} first")
    names = args or [n for n in dict.fromkeys([*s.traced, *s.recorded]) if n in recorded]
    times = [t for t, row in history if all(n in row for n in names)]
    traces = {n: [row[n] for _, row in history if all(m in row for m in names)] for n in names}
    with s.rt.lock:
        fig = figure(s.sim, traces, times)
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=80)
    what = f"the robot in {s.sim.world.name}" if s.sim is not None else "traced signals"
    s.display(
        {
            "image/png": base64.b64encode(out.getvalue()).decode("ascii"),
            "text/plain": f"<picture: {what}" + (f"; {', '.join(names)}" if names else "") + ">",
        }
    )


@command("record [FILE.mcap | stop]  record the cycles to an MCAP file, or finish it")
def _record(s: Session, args: list[str]) -> None:
    if not args:
        path = s.recording_path()
        s.write(f"recording to {path}" if path is not None else "not recording")
    elif args == ["stop"]:
        s.stop_recording()
    elif len(args) == 1 and args[0].endswith(".mcap"):
        s.start_recording(args[0])
    else:
        raise GrlError("usage: ,record FILE.mcap  or  ,record stop")

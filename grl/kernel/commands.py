"""The meta-commands a notebook adds to the REPL's: pictures and tables in the cell.

`,sim WORLD`, `,plot [NAME ...]`, `,trace NAME ... N` (a table of the next N cycles),
`,show NAME --dot` (an SVG of the network) and `,stop [NAME]`; every other command
is the REPL's own (`repl.commands`, imported on first use).
"""

from __future__ import annotations

import base64
import html
import io
import shutil
import subprocess
import threading
from collections.abc import Callable

from grl import GrlError
from grl.reader import write_string

NOTEBOOK: dict[str, tuple[Callable, str]] = {}

CLOCKS = ("time", "dt", "cycle")


def command(usage: str) -> Callable[[Callable], Callable]:
    def register(f: Callable) -> Callable:
        NOTEBOOK[usage.split()[0]] = (f, usage)
        return f

    return register


def run(session, text: str) -> None:
    """Run the meta-command `text` (without its comma) in a notebook's session."""
    from grl_repl.commands import COMMANDS, run_command

    name, _, rest = text.partition(" ")
    if name not in NOTEBOOK and name not in COMMANDS:
        matches = [c for c in {**COMMANDS, **NOTEBOOK} if c.startswith(name)] if name else []
        if len(matches) == 1:
            name = matches[0]
    entry = NOTEBOOK.get(name)
    if entry is None:
        run_command(session, f"{name} {rest}".strip())
        return
    try:
        entry[0](session, rest.split())
    except GrlError as e:
        session._error(e)


@command("help  this list")
def _help(s, args: list[str]) -> None:
    from grl_repl.commands import COMMANDS

    s.write(
        "Type any GRL or Scheme form; a cell's forms are one transaction, and a "
        "redefinition takes effect at the next cycle."
    )
    s.write("*1 *2 *3 are the last results, *e the last error. Meta-commands:")
    for _, usage in sorted({**COMMANDS, **NOTEBOOK}.values(), key=lambda e: e[1]):
        head, _, what = usage.partition("  ")
        s.write(f"  ,{head:<22} {what.strip()}")


@command("sim [WORLD]  drive the simulated robot in WORLD (default arena)")
def _sim(s, args: list[str]) -> None:
    from grl.sim import load_world

    spec = args[0] if args else "arena"
    world = load_world(spec)
    with s.rt.lock:
        s.world, s._world, s.sim = spec, world, None
    s.history.clear()
    s._attach(starting=True)
    if s.sim is not None:
        s.write(f"the simulated robot in {world.name} is driven by base")


@command("stop [NAME]  pause the control loop, or stop the action or plan NAME")
def _stop(s, args: list[str]) -> None:
    if args:
        for name in args:
            s.rt.stop(name)
            s.write(f"stopped {name}")
        return
    s.loop.pause()
    s.write(f"paused at cycle {s.rt.cycle}")


@command("trace NAME ... [N]  trace signals; with N, a table of the next N cycles")
def _trace(s, args: list[str]) -> None:
    if not args or not args[-1].isdigit():
        from grl_repl.commands import COMMANDS

        COMMANDS["trace"][0](s, args)
        return
    names, n = args[:-1], int(args[-1])
    if not names or n == 0:
        s.write("usage: ,trace NAME ... N (N cycles, at least 1)")
        return
    known = set(s.rt.names()) | set(CLOCKS)
    for name in names:
        if name not in known:
            raise GrlError(f"no signal named {name}")
    rows = record(s, names, n)
    s.recorded = list(dict.fromkeys([*s.recorded, *names]))  # ,plot can draw them
    s.display(table(["cycle", "time", *names], rows))


def record(s, names: list[str], n: int) -> list[tuple]:
    """The next `n` cycles' (cycle, time, values...): run by the loop if it is running,
    else stepped here (in a worker, so an interrupt stops between two cycles)."""
    rows: list[tuple] = []
    full = threading.Event()

    def take() -> None:
        if len(rows) < n:
            rows.append((s.rt.cycle - 1, s.rt.time, *(_value(s, m) for m in names)))
        if len(rows) >= n:
            full.set()

    s.recorders.append(take)
    try:
        if s.loop.running:
            while not full.wait(0.05):
                if not s.loop.running:  # a cycle failed and paused the loop
                    break
        else:
            _step(s, n, full)
    finally:
        s.recorders.remove(take)
    return rows


def _step(s, n: int, done: threading.Event) -> None:
    failure: list[BaseException] = []

    def work() -> None:
        try:
            with s.rt.lock:
                while not done.is_set():
                    s._cycle()
        except BaseException as e:  # reported by the cell's thread below
            failure.append(e)
            done.set()

    worker = threading.Thread(target=work, name="grl-trace", daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(0.05)
    except KeyboardInterrupt:
        done.set()
        worker.join()
        raise
    if failure:
        raise failure[0]


def _value(s, name: str) -> object:
    try:
        return s.rt.value(name)
    except GrlError:
        return None


def table(header: list[str], rows: list[tuple]) -> dict[str, str]:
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


@command("plot [NAME ...]  the world, the robot's path and traced signals, as a picture")
def _plot(s, args: list[str]) -> None:
    from grl.sim import figure

    history = list(s.history)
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


@command("show NAME [--dot]  a definition and its generated code, or its network as SVG")
def _show(s, args: list[str]) -> None:
    if "--dot" not in args:
        from grl_repl.commands import COMMANDS

        COMMANDS["show"][0](s, args)
        return
    names = [a for a in args if a != "--dot"]
    if len(names) > 1:
        s.write("usage: ,show [NAME] --dot")
        return
    name = names[0] if names else ""
    if name and name not in s.rt.names():
        raise GrlError(f"no signal named {name}")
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

"""The `grl` command line: read, scheme, run, sim, show, check, repl, examples, and the
hosts' own commands (bridge, robot, kernel).

Every mistake in a program prints one clear message with file:line:col and exits
with status 1; a Python traceback appears only with `--debug` (or for a bug in grl).
"""

from __future__ import annotations

import argparse
import errno
import math
import os
import sys
from collections.abc import Sequence

from grl.errors import GrlError, ProgramExit


def _read(args: argparse.Namespace) -> int:
    from grl.reader import read_all, write_string

    text = _file_text(args.file)
    for datum in read_all(text, args.file):
        print(write_string(datum))
    return 0


def _scheme(args: argparse.Namespace) -> int:
    from grl.scheme import Interpreter, SchemeExit

    try:
        Interpreter().load(args.file)
    except SchemeExit as e:
        return e.code
    finally:
        sys.stdout.flush()
    return 0


DT = 0.05
"""Seconds per cycle unless told: grl run and grl sim (--dt), the REPL and the bridge
(--hz 20) all run at this one rate, so a trace of `grl run` reads as the robot's would."""


def _load(path: str, dt: float = DT):
    from grl import Runtime

    rt = Runtime(dt=dt)
    rt.load(path)
    return rt


def _run(args: argparse.Namespace) -> int:
    replay: list = []
    dt = args.dt
    recording = None
    if args.any_program and not args.inputs.endswith(".mcap"):
        raise GrlError("--any-program is for replaying an MCAP recording (--inputs FILE.mcap)")
    if args.inputs.endswith(".mcap"):  # an MCAP recording: its inputs, its dt
        from grl.observe import read_recording

        recording = read_recording(args.inputs)
        replay, dt = recording.cycles, dt or recording.dt
    elif args.inputs:  # replay a recording: one cycle per row, inputs set before each
        from grl.sim import read_inputs

        inputs, replay, times = read_inputs(args.inputs)
        if dt is None and len(times) > 1:
            dt = times[1] - times[0]  # the recording's own step
    rt = _load(args.file, dt or DT)
    if recording is not None:
        recording.check(rt, args.file, args.any_program)
        for note in recording.notes:  # cut short, ...
            print(note, file=sys.stderr)
    if args.trace:
        names = args.trace
    else:
        names = [d.name for d in rt.definitions() if d.role == "output"] or rt.names()
        if not names:
            raise GrlError(
                f"{args.file} defines no signals, so there is nothing to trace "
                "(grl scheme runs plain Scheme)"
            )
    trace = rt.trace(names)
    cycles = args.cycles if args.cycles is not None else len(replay) if args.inputs else 10
    print(_csv_header(names))
    for k in range(cycles):
        if recording is not None and k < len(replay):
            recording.feed(rt, k)
        elif k < len(replay):
            for name, value in zip(inputs, replay[k]):
                rt.set_input(name, value)
        rt.step()
        print(_csv_row(trace.rows.pop()))
    return 0


def _csv_header(names: list[str]) -> str:
    return ",".join(["cycle", "time", *names])


def _csv_row(row: tuple) -> str:
    """A trace row as SPEC §10 writes it: Scheme values, RFC 4180 quoting."""
    from grl.reader import write_string

    return ",".join([str(row[0]), _time_text(row[1]), *(_csv(write_string(v)) for v in row[2:])])


def _names(text: str) -> list[str]:
    """`--trace a,b`: the names; an empty one (`a,,b`) is a usage error."""
    names = [n.strip() for n in text.split(",")]
    if text.strip() and not all(names):
        raise argparse.ArgumentTypeError(f"an empty signal name in {text!r}")
    return [n for n in names if n]


def _positive(text: str) -> float:
    """A duration or rate: a finite number above zero."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(x) or x <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number above zero, not {text}")
    return x


def _cycles(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if n < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, not {n}")
    return n


def _output_file(text: str) -> str:
    """A file to write at the end of a run: its folder must exist before the run."""
    folder = os.path.dirname(text) or "."
    if not os.path.isdir(folder):
        raise argparse.ArgumentTypeError(f"cannot write {text}: no folder {folder}")
    if os.path.isdir(text):
        raise argparse.ArgumentTypeError(f"cannot write {text}: it is a folder")
    return text


def _picture_file(text: str) -> str:
    """`--plot OUT`: a file matplotlib can write (OUT with no extension is OUT.png), in a
    folder that exists, checked before the run."""
    text = _output_file(text)
    if not text:
        return text
    if not os.path.splitext(text)[1]:
        text += ".png"
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        raise argparse.ArgumentTypeError(
            "a picture needs matplotlib: pip install 'grl[plot]'"
        ) from None
    kinds = FigureCanvasBase.get_supported_filetypes()
    ext = os.path.splitext(text)[1][1:].lower()
    if ext not in kinds:
        raise argparse.ArgumentTypeError(
            f"cannot draw {text}: matplotlib writes {', '.join(sorted(kinds))}, "
            f"not {ext or 'a name that ends in a dot'}"
        )
    return text


def _sim(args: argparse.Namespace) -> int:
    from grl.progress import stopping
    from grl.sim import Recorder, Simulation, load_world

    world = load_world(args.world)
    rt = _load(args.file, args.dt)
    sim = Simulation(rt, world, sonar=args.sonar, noise=args.noise, seed=args.seed)
    if args.realtime:  # a cycle longer than dt is told on stderr (docs/reliability.md)
        rt.real_time(1.0 / args.dt)
    if args.plot:  # a mark naming no signal, a malformed declaration: now, not after
        marks, _ = sim.marks(args.mark), sim.units()
    cycles = args.cycles if args.cycles is not None else round(args.seconds / args.dt)
    names = args.trace
    trace = rt.trace(names) if names else None
    # a trace nobody asked to keep elsewhere is the standard output, as `grl run`
    # prints it; the summary then goes to standard error, so `> out.csv` is clean CSV
    csv_out = bool(names) and not args.plot and not args.csv
    report = sys.stderr if csv_out else sys.stdout
    csv_record = args.record and not args.record.endswith(".mcap")
    recorder = Recorder(args.record, sim.sensors) if csv_record else None
    observer = _observer(args, rt, f"grl sim, world {world.name}", sim)
    fault = None
    # Ctrl-C or SIGTERM ends the run at a cycle boundary: what ran is then summed up,
    # drawn and recorded as a finished run is (a second Ctrl-C interrupts at once)
    with stopping() as stop:
        try:
            _simulate(args, sim, cycles, recorder, observer, stop)
        except GrlError as e:  # the robot was given the zero command: say where it stopped
            fault = e
        finally:
            if recorder is not None:
                recorder.close()
            if observer is not None:
                observer.close()
            if trace is not None and (csv_out or args.csv):
                _write_trace(trace, args.csv)
    print("\n".join(sim.summary()), file=report)
    if args.record:
        recorded = recorder.rows if recorder is not None else rt.cycle
        print(f"recorded {recorded} cycles to {args.record}", file=report)
    if fault is not None:
        print("stopped: the cycle failed and the robot was given the zero command", file=report)
    elif stop.by:
        print(
            f"stopped by {stop.by} after {sim.cycles} of {cycles} cycles: "
            "the summary and the picture are of the part that ran",
            file=report,
        )
    if args.plot:
        from grl.sim import save_picture

        save_picture(sim.plot(trace, marks), args.plot)
        print(f"picture: {args.plot}", file=report)
    if fault is not None:
        raise fault
    return 0


def _simulate(args: argparse.Namespace, sim, cycles: int, recorder, observer, stop) -> None:
    """`grl sim`'s loop: up to `cycles` cycles, fewer if `stop` is set."""
    import time

    from grl.progress import progress

    rt = sim.rt
    deadline = time.perf_counter()
    with progress(cycles, "grl sim", args.quiet) as advance:
        for k in range(cycles):
            if stop.is_set():
                advance(k % 100)  # the bar ends at the cycle it stopped at
                return
            if recorder is not None:
                recorder.record(rt.cycle, rt.cycle * rt.dt, sim.sense())
            if args.realtime:  # a cycle each dt of wall time; lateness not carried over
                deadline = max(deadline + rt.dt, time.perf_counter() - rt.dt)
                stop.wait(max(0.0, deadline - time.perf_counter()))
            try:
                sim.step()
            except GrlError as e:
                if observer is not None:
                    observer.error(e)
                raise
            if observer is not None:
                observer.publish()
                if k == 0 and observer.server is not None and not args.realtime:
                    _wait_for_viewer(observer, stop)
            if k % 100 == 99:
                advance(100)


def _observer(args: argparse.Namespace, rt, host: str, sim=None):
    """The Observer that `--record FILE.mcap`, `--foxglove` and `--watch` ask for, or None."""
    record = args.record if args.record.endswith(".mcap") else None
    if not (record or args.foxglove):
        return None
    from grl.observe import Observer, watch_simulation

    observer = Observer(
        rt, record=record, serve=args.foxglove, watch=args.watch, program=args.file, host=host
    )
    if sim is not None:
        watch_simulation(observer, sim)
    if observer.server is not None:
        print(f"foxglove: {observer.server.url}", file=sys.stderr, flush=True)
    return observer


def _wait_for_viewer(observer, stop) -> None:
    """A run faster than real time waits after its first cycle (so that every channel
    is advertised and cycle 0 is latched) for a viewer to subscribe, or for Ctrl-C."""
    import threading

    print(
        "waiting for a Foxglove viewer to subscribe (Ctrl-C to stop)", file=sys.stderr, flush=True
    )
    waiting = threading.Thread(target=observer.wait_for_viewer, daemon=True)
    waiting.start()
    while waiting.is_alive() and not stop.wait(0.1):
        pass


def _address(text: str) -> tuple[str, int]:
    """`--foxglove [HOST:]PORT`."""
    from grl.observe.options import address

    return address(text)


def _recording(text: str) -> str:
    """`--record`: a .csv (sensor inputs) or .mcap (everything) file in a folder that exists."""
    text = _output_file(text)
    if text and not text.endswith((".csv", ".mcap")):
        raise argparse.ArgumentTypeError(f"cannot record to {text}: name a .csv or an .mcap file")
    return text


def _foxglove_layout(args: argparse.Namespace) -> int:
    from grl.observe import layout_text

    print(layout_text(args.watch))
    return 0


def _write_trace(trace, path: str) -> None:
    """The trace as CSV: into the file `path`, or on the standard output."""
    lines = [_csv_header(trace.names), *(_csv_row(r) for r in trace.rows)]
    if not path:
        print("\n".join(lines))
        return
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")


def _time_text(t: float) -> str:
    return repr(round(t, 9))


def _csv(text: str) -> str:
    return f'"{text}"' if "," in text or '"' in text else text


def _show(args: argparse.Namespace) -> int:
    rt = _load(args.file)
    for path in args.then:  # redefinitions, as the REPL's ,load makes them
        rt.load(path)
    if args.why_full_relink:  # how the last load was linked (docs/signals.md)
        step = rt.step_function
        print("incremental" if step.incremental else f"full relink: {step.why_full_relink}")
        return 0
    if args.dot:
        print(rt.dot(args.name or None))
    else:
        print(rt.generated_source(args.name or None))
    return 0


def _check(args: argparse.Namespace) -> int:
    from grl import check_program

    try:
        rt, errors = check_program(args.file)
    except OSError as e:
        raise GrlError(f"cannot read {args.file}: {e.strerror}") from None
    if errors:
        sys.stdout.flush()
        for e in errors:
            print(e.format(), file=sys.stderr)
        print(f"{args.file}: {len(errors)} error{'' if len(errors) == 1 else 's'}", file=sys.stderr)
        return 1
    print(f"{args.file}: ok ({len(rt.names())} named signals, {rt.size()} nodes)")
    return 0


def _repl(args: argparse.Namespace) -> int:
    from grl.bridge.cli import robot_options
    from grl_repl.app import main as repl_main

    robot = robot_options(args)  # --robot: the bridge is the host (docs/bridge.md)
    if robot and args.sim:
        raise GrlError("--sim and --robot: the REPL drives one robot, choose one")
    return repl_main(
        args.file or None, args.sim, args.hz, args.foxglove, robot=robot, record=args.record
    )


def _file_text(path: str) -> str:
    from grl.reader import read_source

    try:
        return read_source(path)
    except OSError as e:
        raise GrlError(f"cannot read {path}: {e.strerror}") from None


def _version() -> str:
    import grl

    return grl.__version__


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="grl", description="GRL, the Generic Robot Language.")
    p.add_argument("--debug", action="store_true", help="show Python tracebacks")
    p.add_argument("--version", action="version", version=f"grl {_version()}")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("read", help="read a file and print each datum with write")
    r.add_argument("file")
    r.set_defaults(run=_read)
    s = sub.add_parser("scheme", help="run a plain Scheme program and print its output")
    s.add_argument("file")
    s.set_defaults(run=_scheme)
    r = sub.add_parser("run", help="run a GRL program and print a CSV trace")
    r.add_argument("file")
    r.add_argument(
        "--cycles",
        type=_cycles,
        default=None,
        help="how many cycles (default 10, or one per row of --inputs)",
    )
    r.add_argument(
        "--inputs", default="", help="replay recorded inputs (a grl sim --record CSV or MCAP file)"
    )
    r.add_argument(
        "--any-program",
        action="store_true",
        help="replay an MCAP recording through a program other than the one that made it",
    )
    r.add_argument(
        "--dt",
        type=_positive,
        default=None,
        help=f"seconds per cycle (default {DT:g}, as grl sim, grl repl and grl bridge run; "
        "a recording given by --inputs its own step)",
    )
    r.add_argument(
        "--trace",
        type=_names,
        default=[],
        help="comma-separated signal names (default: the outputs, or every named signal)",
    )
    r.set_defaults(run=_run)
    m = sub.add_parser("sim", help="run a GRL program on the simulated robot")
    m.add_argument("file")
    m.add_argument(
        "--world",
        default="arena",
        help="a bundled world (arena, corridor, cluttered) or a JSON world file",
    )
    m.add_argument("--seconds", type=_positive, default=30.0, help="simulated seconds (default 30)")
    m.add_argument("--cycles", type=_cycles, default=None, help="cycles (instead of --seconds)")
    m.add_argument("--dt", type=_positive, default=DT, help=f"seconds per cycle (default {DT:g})")
    m.add_argument(
        "--trace", type=_names, default=[], help="comma-separated signals to plot under the map"
    )
    m.add_argument(
        "--mark",
        type=_names,
        default=[],
        help="points to draw on the picture: X:Y signal pairs (numbers or "
        "vectors; X or Y may be a number, 1000:2500) or xy-vector signals, "
        "comma-separated (waypoints, goals)",
    )
    m.add_argument(
        "--plot",
        type=_picture_file,
        default="",
        help="write a picture of the world, path and traces (OUT.png, or any format "
        "matplotlib writes: .svg, .pdf, ...; no extension: OUT.png)",
    )
    m.add_argument(
        "--record",
        type=_recording,
        default="",
        help="record the run: FILE.mcap (every channel, replayable; needs "
        "grl[observe]) or FILE.csv (the sensor inputs)",
    )
    m.add_argument(
        "--realtime", action="store_true", help="run at 1/dt cycles a second of wall time"
    )
    observe_options(m)
    m.add_argument(
        "--csv",
        type=_output_file,
        default="",
        help="write the --trace signals per cycle to a CSV file",
    )
    m.add_argument("--quiet", action="store_true", help="no progress bar")
    m.add_argument(
        "--sonar",
        choices=("ray", "sector"),
        default="ray",
        help="one ray per sonar (default), or each sonar the nearest thing in "
        "its 22.5-degree sector, as a lidar scan reduced to sectors reads",
    )
    from grl.sim import noise_options

    noise_options(m)  # --noise, --seed
    m.set_defaults(run=_sim)
    w = sub.add_parser(
        "show", help="print the generated step function, or the network as Graphviz DOT"
    )
    w.add_argument("file")
    w.add_argument("name", nargs="?", default="", help="only this signal")
    w.add_argument("--dot", action="store_true", help="the signal network as DOT")
    w.add_argument(
        "--then",
        action="append",
        default=[],
        metavar="FILE",
        help="load FILE into the program afterwards (its redefinitions); repeatable",
    )
    w.add_argument(
        "--why-full-relink",
        action="store_true",
        help="say whether the last load was relinked incrementally, and if not why",
    )
    w.set_defaults(run=_show)
    e = sub.add_parser("repl", help="the live REPL: change a program while it runs")
    e.add_argument("file", nargs="?", default="", help="a program to load first")
    e.add_argument(
        "--sim",
        nargs="?",
        const="arena",
        default=None,
        metavar="WORLD",
        help="drive the simulated robot (in WORLD, default arena)",
    )
    e.add_argument("--hz", type=_positive, default=20.0, help="cycles a second (default 20)")
    e.add_argument(
        "--foxglove",
        nargs="?",
        type=_address,
        default=None,
        const=("127.0.0.1", 8765),
        metavar="[HOST:]PORT",
        help="serve a live Foxglove view (default 127.0.0.1:8765); ,watch "
        "NAME publishes NAME on /grl/signals/NAME",
    )
    from grl.observe.options import mcap_file

    e.add_argument(
        "--record",
        type=mcap_file,
        default="",
        metavar="FILE.mcap",
        help="record the session's cycles to FILE.mcap (redefinitions are in its /grl/log)",
    )
    from grl.bridge.cli import robot_arguments

    robot_arguments(e)
    e.set_defaults(run=_repl)
    f = sub.add_parser("foxglove-layout", help="print the Foxglove layout for grl's channels")
    f.add_argument(
        "--watch",
        type=_names,
        default=[],
        help="comma-separated signals to plot (as --watch gave them)",
    )
    f.set_defaults(run=_foxglove_layout)
    x = sub.add_parser("examples", help="list the bundled example programs, or copy them")
    x.add_argument("--copy", metavar="DIR", default="", help="copy them into DIR")
    x.set_defaults(run=_examples)
    c = sub.add_parser("check", help="load and link a GRL program, reporting errors")
    c.add_argument("file")
    c.set_defaults(run=_check)
    from grl.bridge.cli import add_commands  # bridge, robot (zenoh loaded only when run)

    add_commands(sub)
    from grl.kernel.install import add_commands as add_kernel  # jupyter loaded when run

    add_kernel(sub)
    from grl.testing.cli import add_commands as add_test  # grl test

    add_test(sub)
    return p


def observe_options(p: argparse.ArgumentParser) -> None:
    """--foxglove and --watch, as every host has them."""
    from grl.observe.options import add_options

    add_options(p)


def _examples(args: argparse.Namespace) -> int:
    from grl.bundled import bundled_files, copy_examples, describe, library_names, program_names

    if args.copy:
        written = copy_examples(args.copy)
        kept = len(bundled_files()) - len(written)
        print(
            f"copied {len(written)} files (the examples and the tour notebook) into {args.copy}"
            + (f" ({kept} already there were kept)" if kept else "")
        )
        return 0
    programs, libraries = program_names(), library_names()
    width = max(map(len, programs + libraries))
    for name in programs:
        print(f"{name:<{width}}  {describe(name)}")
    if libraries:
        print('libraries, for (include "NAME.grl") in a program, not run by themselves:')
        for name in libraries:
            print(f"{name:<{width}}  {describe(name)}")
    print(
        "run one by name: grl sim wall-follow --world corridor; copy them: grl examples --copy DIR"
    )
    return 0


def _bundled(args: argparse.Namespace) -> None:
    """The program file, a bundled example's if it names one; `grl sim` of a bundled
    library is an error: it defines no output to drive the robot. (`grl run` traces its
    signals; the REPL may load it to build a program on it.)"""
    from grl.bundled import library_error, program_path

    args.file = program_path(args.file)
    if args.command == "sim":
        error = library_error(args.file)
        if error is not None:
            raise error


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        if getattr(args, "file", ""):  # a bundled example may be named: grl sim wall-follow
            _bundled(args)
        return args.run(args)
    except ProgramExit as e:  # (exit N): the program's own status, no message
        sys.stdout.flush()
        return e.status
    except GrlError as e:
        if args.debug:
            raise
        sys.stdout.flush()
        print(e.format(), file=sys.stderr)
        return 1
    except BrokenPipeError:  # `grl run ... | head`: the reader left, nothing to report
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except OSError as e:
        if e.errno != errno.EIO:
            raise
        # the terminal hung up (SIGHUP: the run has ended and closed what it wrote); its
        # summary has nowhere to go, and neither has a traceback
        for stream in (sys.stdout, sys.stderr):
            os.dup2(os.open(os.devnull, os.O_WRONLY), stream.fileno())
        return 0

"""`grl sim`: a program on the simulated robot, its summary, picture, trace and recording."""

from __future__ import annotations

import argparse
import os
import sys

from grl.cli import DT, csv_header, csv_row, cycle_count, load_program, names, output_file, positive
from grl.errors import GrlError
from grl.observe.options import add_options, add_questions, answer_questions, check_questions

from .noise import add_options as noise_options


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Add `sim` to the `grl` command line."""
    from grl.backends.cli import add_backend_option

    m = sub.add_parser("sim", help="run a GRL program on the simulated robot")
    m.add_argument("file")
    m.add_argument(
        "--world",
        default="arena",
        help="a bundled world (arena, corridor, cluttered) or a JSON world file",
    )
    m.add_argument("--seconds", type=positive, default=30.0, help="simulated seconds (default 30)")
    m.add_argument("--cycles", type=cycle_count, default=None, help="cycles (instead of --seconds)")
    m.add_argument("--dt", type=positive, default=DT, help=f"seconds per cycle (default {DT:g})")
    add_backend_option(m)
    m.add_argument(
        "--trace", type=names, default=[], help="comma-separated signals to plot under the map"
    )
    m.add_argument(
        "--mark",
        type=names,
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
    add_options(m)  # --foxglove, --watch
    m.add_argument(
        "--csv",
        type=output_file,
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
    noise_options(m)  # --noise, --seed
    add_questions(m, history=True)  # --history S, --at C --why NAME / --value EXPR
    m.set_defaults(run=_sim)


def _picture_file(text: str) -> str:
    """`--plot OUT`: a file matplotlib can write (OUT with no extension is OUT.png), in a
    folder that exists, checked before the run."""
    text = output_file(text)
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


def _recording(text: str) -> str:
    """`--record`: a .csv (sensor inputs) or .mcap (everything) file in a folder that exists."""
    text = output_file(text)
    if text and not text.endswith((".csv", ".mcap")):
        raise argparse.ArgumentTypeError(f"cannot record to {text}: name a .csv or an .mcap file")
    return text


def _sim(args: argparse.Namespace) -> int:
    from grl.progress import stopping
    from grl.sim import Recorder, Simulation, load_world

    check_questions(args)
    world = load_world(args.world)
    rt = load_program(args.file, args.dt, args.backend)
    sim = Simulation(rt, world, sonar=args.sonar, noise=args.noise, seed=args.seed)
    if args.history:  # what --at asks about (and costs a few percent of a cycle)
        sim.keep_history(args.history)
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
    answer_questions(args, rt.history, report)  # of the cycles that ran, a fault's too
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


def _write_trace(trace, path: str) -> None:
    """The trace as CSV: into the file `path`, or on the standard output."""
    lines = [csv_header(trace.names), *(csv_row(r) for r in trace.rows)]
    if not path:
        print("\n".join(lines))
        return
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")

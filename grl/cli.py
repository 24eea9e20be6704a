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
import warnings
from collections.abc import Sequence

from grl.errors import FallbackWarning, GrlError, ProgramExit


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


def load_program(path: str, dt: float = DT, backend: str = "python"):
    from grl import Runtime

    rt = Runtime(dt=dt, backend=backend)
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
    rt = load_program(args.file, dt or DT, args.backend)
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
    print(csv_header(names))
    for k in range(cycles):
        if recording is not None and k < len(replay):
            recording.feed(rt, k)
        elif k < len(replay):
            for name, value in zip(inputs, replay[k]):
                rt.set_input(name, value)
        rt.step()
        print(csv_row(trace.rows.pop()))
    return 0


def csv_header(names: list[str]) -> str:
    return ",".join(["cycle", "time", *names])


def csv_row(row: tuple) -> str:
    """A trace row as SPEC §10 writes it: Scheme values, RFC 4180 quoting."""
    from grl.reader import write_string

    return ",".join([str(row[0]), _time_text(row[1]), *(_csv(write_string(v)) for v in row[2:])])


def names(text: str) -> list[str]:
    """`--trace a,b`: the names; an empty one (`a,,b`) is a usage error."""
    names = [n.strip() for n in text.split(",")]
    if text.strip() and not all(names):
        raise argparse.ArgumentTypeError(f"an empty signal name in {text!r}")
    return [n for n in names if n]


def positive(text: str) -> float:
    """A duration or rate: a finite number above zero."""
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(x) or x <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number above zero, not {text}")
    return x


def cycle_count(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
    if n < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, not {n}")
    return n


def output_file(text: str) -> str:
    """A file to write at the end of a run: its folder must exist before the run."""
    folder = os.path.dirname(text) or "."
    if not os.path.isdir(folder):
        raise argparse.ArgumentTypeError(f"cannot write {text}: no folder {folder}")
    if os.path.isdir(text):
        raise argparse.ArgumentTypeError(f"cannot write {text}: it is a folder")
    return text


def _address(text: str) -> tuple[str, int]:
    """`--foxglove [HOST:]PORT`."""
    from grl.observe.options import address

    return address(text)


def _time_text(t: float) -> str:
    return repr(round(t, 9))


def _csv(text: str) -> str:
    return f'"{text}"' if "," in text or '"' in text else text


def _show(args: argparse.Namespace) -> int:
    rt = load_program(args.file)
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
        for error in errors:
            print(error.format(), file=sys.stderr)
        print(f"{args.file}: {len(errors)} error{'' if len(errors) == 1 else 's'}", file=sys.stderr)
        return 1
    print(f"{args.file}: ok ({len(rt.names())} named signals, {rt.size()} nodes)")
    return 0


def _repl(args: argparse.Namespace) -> int:
    from grl.bridge.cli import robot_options

    # the REPL's application is the package grl_repl (the folder repl/), which mypy's
    # files do not hold
    from grl_repl.app import main as repl_main  # type: ignore[import-not-found]

    robot = robot_options(args)  # --robot: the bridge is the host (docs/bridge.md)
    if robot and args.sim:
        raise GrlError("--sim and --robot: the REPL drives one robot, choose one")
    return repl_main(
        args.file or None,
        args.sim,
        args.hz,
        args.foxglove,
        robot=robot,
        record=args.record,
        history=args.history,
        backend=args.backend,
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


COMMANDS = (
    "read",
    "scheme",
    "run",
    "sim",
    "show",
    "repl",
    "replay",
    "foxglove-layout",
    "examples",
    "check",
    "compile",
    "bridge",
    "robot",
    "kernel",
    "test",
)
"""The subcommands in the order `grl --help` lists them."""


def parser() -> argparse.ArgumentParser:
    """The `grl` command line: the program commands here, and each host's own, added by
    its command-line module (their heavy imports wait until a command runs)."""
    from grl.backends.cli import add_commands as add_compile  # compile
    from grl.bridge.cli import add_commands as add_bridge  # bridge, robot
    from grl.kernel.install import add_commands as add_kernel  # kernel
    from grl.observe.options import add_commands as add_observe  # foxglove-layout, replay
    from grl.sim.cli import add_commands as add_sim  # sim
    from grl.testing.cli import add_commands as add_test  # test

    p = argparse.ArgumentParser(prog="grl", description="GRL, the Generic Robot Language.")
    p.add_argument("--debug", action="store_true", help="show Python tracebacks")
    p.add_argument("--version", action="version", version=f"grl {_version()}")
    sub = p.add_subparsers(dest="command", required=True)
    hosts = (add_sim, add_observe, add_bridge, add_kernel, add_test, add_compile)
    for add in (_add_commands, _add_repl, *hosts):
        add(sub)
    _in_order(sub, COMMANDS)
    return p


def _in_order(sub: argparse._SubParsersAction, names: Sequence[str]) -> None:
    """List the subcommands in the order of `names` (argparse lists them as added)."""
    rank = {name: k for k, name in enumerate(names)}
    sub._choices_actions.sort(key=lambda a: rank.get(a.dest, len(rank)))
    parsers = sorted(sub.choices.items(), key=lambda item: rank.get(item[0], len(rank)))
    sub.choices.clear()
    sub.choices.update(parsers)


def _add_commands(sub: argparse._SubParsersAction) -> None:
    """read, scheme, run, show, examples and check: a program, with no host."""
    r = sub.add_parser("read", help="read a file and print each datum with write")
    r.add_argument("file")
    r.set_defaults(run=_read)
    s = sub.add_parser("scheme", help="run a plain Scheme program and print its output")
    s.add_argument("file")
    s.set_defaults(run=_scheme)
    _add_run(sub)
    _add_show(sub)
    x = sub.add_parser("examples", help="list the bundled example programs, or copy them")
    x.add_argument("--copy", metavar="DIR", default="", help="copy them into DIR")
    x.set_defaults(run=_examples)
    c = sub.add_parser("check", help="load and link a GRL program, reporting errors")
    c.add_argument("file")
    c.set_defaults(run=_check)


def _add_run(sub: argparse._SubParsersAction) -> None:
    from grl.backends.cli import add_backend_option

    r = sub.add_parser("run", help="run a GRL program and print a CSV trace")
    r.add_argument("file")
    r.add_argument(
        "--cycles",
        type=cycle_count,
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
        type=positive,
        default=None,
        help=f"seconds per cycle (default {DT:g}, as grl sim, grl repl and grl bridge run; "
        "a recording given by --inputs its own step)",
    )
    r.add_argument(
        "--trace",
        type=names,
        default=[],
        help="comma-separated signal names (default: the outputs, or every named signal)",
    )
    add_backend_option(r)
    r.set_defaults(run=_run)


def _add_show(sub: argparse._SubParsersAction) -> None:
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


def _add_repl(sub: argparse._SubParsersAction) -> None:
    """repl: the live REPL (repl/, its session grl.interactive)."""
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
    e.add_argument("--hz", type=positive, default=20.0, help="cycles a second (default 20)")
    from grl.backends.cli import add_backend_option

    add_backend_option(e)
    e.add_argument(
        "--history",
        type=seconds,
        default=60.0,
        metavar="S",
        help="keep the last S seconds of cycles for ,at ,why ,rewind ,whatif (default 60; 0: none)",
    )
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


def seconds(text: str) -> float:
    """A number of seconds, 0 or more (argparse's type)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: {text}") from None
    if not (v >= 0 and v != float("inf")):
        raise argparse.ArgumentTypeError(f"seconds must be a finite number, 0 or more: {text}")
    return v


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


def run() -> None:
    """The `grl` command: main's status as the process's. When a middleware's connection
    hung closing (grl.bridge.middleware.abandoned, reported already), the process ends at
    once rather than wait on the library again at interpreter exit."""
    # --backend c: a program the C back end refuses is said once, by the logger `grl`
    # (the FallbackWarning is for hosts that turn warnings into errors)
    warnings.simplefilter("ignore", FallbackWarning)
    status = main()
    middleware = sys.modules.get("grl.bridge.middleware")
    if middleware is not None and middleware.abandoned:
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(status)
    raise SystemExit(status)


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

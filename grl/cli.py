"""The `grl` command line: `grl read`, `grl scheme`, `grl run`, `grl check`.

Every mistake in a program prints one clear message with file:line:col and exits
with status 1; a Python traceback appears only with `--debug` (or for a bug in grl).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from grl.errors import GrlError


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


def _load(path: str, dt: float = 0.01):
    from grl import Runtime

    rt = Runtime(dt=dt)
    rt.load(path)
    return rt


def _run(args: argparse.Namespace) -> int:
    from grl.reader import write_string

    rt = _load(args.file, args.dt)
    if args.trace:
        names = [n.strip() for n in args.trace.split(",") if n.strip()]
    else:
        names = [n for n, c in rt.table.cells.items() if c.role == "output"] or rt.names()
    trace = rt.trace(names)
    print(",".join(["cycle", "time", *names]))
    for _ in range(args.cycles):
        rt.step()
        row = trace.rows.pop()
        print(",".join([str(row[0]), _time_text(row[1]),
                        *(_csv(write_string(v)) for v in row[2:])]))
    return 0


def _time_text(t: float) -> str:
    return repr(round(t, 9))


def _csv(text: str) -> str:
    return f'"{text}"' if "," in text or '"' in text else text


def _check(args: argparse.Namespace) -> int:
    rt = _load(args.file)
    n = len(rt.step_function.network.nodes)
    print(f"{args.file}: ok ({len(rt.names())} named signals, {n} nodes)")
    return 0


def _file_text(path: str) -> str:
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except OSError as e:
        raise GrlError(f"cannot read {path}: {e.strerror}") from None


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="grl", description="GRL, the Generic Robot Language.")
    p.add_argument("--debug", action="store_true", help="show Python tracebacks")
    sub = p.add_subparsers(dest="command", required=True)
    r = sub.add_parser("read", help="read a file and print each datum with write")
    r.add_argument("file")
    r.set_defaults(run=_read)
    s = sub.add_parser("scheme", help="run a plain Scheme program and print its output")
    s.add_argument("file")
    s.set_defaults(run=_scheme)
    r = sub.add_parser("run", help="run a GRL program and print a CSV trace")
    r.add_argument("file")
    r.add_argument("--cycles", type=int, default=10, help="how many cycles (default 10)")
    r.add_argument("--dt", type=float, default=0.01, help="seconds per cycle (default 0.01)")
    r.add_argument("--trace", default="", help="comma-separated signal names "
                   "(default: the outputs, or every named signal)")
    r.set_defaults(run=_run)
    c = sub.add_parser("check", help="load and link a GRL program, reporting errors")
    c.add_argument("file")
    c.set_defaults(run=_check)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        return args.run(args)
    except GrlError as e:
        if args.debug:
            raise
        sys.stdout.flush()
        print(e.format(), file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130

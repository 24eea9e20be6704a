"""The `grl` command line: `grl read FILE`, `grl scheme FILE`.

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

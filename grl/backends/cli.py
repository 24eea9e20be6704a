"""`grl compile FILE --target c -o DIR`: a program as portable C (docs/c-backend.md)."""

from __future__ import annotations

import argparse
import os
from pathlib import Path


def add_backend_option(parser: argparse.ArgumentParser, help: str = "") -> None:
    """`--backend python|c`: what runs the step function (grl run, sim, bridge, repl,
    test; `grl kernel install`'s kernel, with its own `help`)."""
    parser.add_argument(
        "--backend",
        choices=["python", "c"],
        default="python",
        help=help
        or "run the step function as Python (default) or compiled to native code through "
        "the system C compiler (docs/c-backend.md)",
    )


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Add `compile` to the `grl` command line."""
    c = sub.add_parser(
        "compile",
        help="compile a GRL program to C (its step function, a header and a harness)",
        description="Compile a GRL program to portable C99: NAME.c and NAME.h hold the "
        "step function, NAME_harness.c a main that replays a grl sim --record CSV on stdin "
        "and prints the trace grl run --inputs prints (docs/c-backend.md).",
    )
    c.add_argument("file")
    c.add_argument("--target", choices=["c"], default="c", help="the language (default c)")
    c.add_argument(
        "-o", "--output", default="", metavar="DIR", help="the folder to write (default build/NAME)"
    )
    c.add_argument("--name", default="", help="the C prefix (default: the file's name)")
    c.add_argument(
        "--float",
        action="store_true",
        dest="single",
        help="real numbers as C float, for boards without a double unit",
    )
    c.add_argument(
        "--no-share",
        action="store_false",
        dest="share",
        help="no function shared by plans of one shape (their tables are RAM on an AVR)",
    )
    c.set_defaults(run=_compile)


def _compile(args: argparse.Namespace) -> int:
    from grl import Runtime

    from .c import compile_program
    from .c.harness import harness

    rt = Runtime()
    rt.load(args.file)
    stem = Path(args.file).stem
    program = compile_program(
        rt.step_function,
        args.name or stem,
        single=args.single,
        source=args.file,
        initial=rt.committed_state,
        share=args.share,
    )
    folder = Path(args.output or os.path.join("build", stem))
    folder.mkdir(parents=True, exist_ok=True)
    files = {**program.files, f"{program.name}_harness.c": harness(program)}
    for name, text in files.items():
        (folder / name).write_text(text, encoding="utf-8")
    print(f"wrote {', '.join(str(folder / n) for n in files)}")
    return 0

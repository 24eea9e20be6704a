"""The command-line options every host shares: --foxglove [HOST:]PORT and --watch NAMES
(and --record FILE.mcap where the host has no recording of its own)."""

from __future__ import annotations

import argparse
import os
from typing import TYPE_CHECKING, TextIO

from grl.cli import names, seconds
from grl.errors import GrlError
from grl.reader import write_string

from .sinks import DEFAULT_PORT, parse_address

if TYPE_CHECKING:
    from grl import History


def address(text: str) -> tuple[str, int]:
    """`--foxglove [HOST:]PORT`, as argparse wants a type."""
    try:
        return parse_address(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def mcap_file(text: str) -> str:
    """`--record FILE.mcap`: in a folder that exists."""
    folder = os.path.dirname(text) or "."
    if not os.path.isdir(folder):
        raise argparse.ArgumentTypeError(f"cannot write {text}: no folder {folder}")
    if text and not text.endswith(".mcap"):
        raise argparse.ArgumentTypeError(f"cannot record to {text}: name an .mcap file")
    return text


def add_options(p: argparse.ArgumentParser, record: bool = False, watch: bool = True) -> None:
    """--foxglove, and --watch (for a host that runs a program) and --record FILE.mcap
    (for one that has no recording of its own)."""
    p.add_argument(
        "--foxglove",
        nargs="?",
        type=address,
        default=None,
        const=("127.0.0.1", DEFAULT_PORT),
        metavar="[HOST:]PORT",
        help=f"serve a live Foxglove view (default 127.0.0.1:{DEFAULT_PORT})",
    )
    if watch:
        p.add_argument(
            "--watch",
            type=names,
            default=[],
            help="comma-separated signals to publish on /grl/signals/NAME",
        )
    if record:
        p.add_argument(
            "--record",
            type=mcap_file,
            default="",
            metavar="FILE.mcap",
            help="record every channel to FILE.mcap"
            + (" (replay: grl run FILE --inputs FILE.mcap)" if watch else ""),
        )


def add_questions(p: argparse.ArgumentParser, history: bool = False) -> None:
    """--at C with --why NAME or --value EXPR: the debugger's questions about one cycle,
    answered from the history when the run is over (grl sim, grl replay); with
    `history`, --history S too (how much of the run is kept to ask about)."""
    if history:
        p.add_argument(
            "--history",
            type=seconds,
            default=60.0,
            metavar="S",
            help="keep the last S seconds of cycles for --at (default 60; 0: none)",
        )
    p.add_argument(
        "--at", type=int, default=None, metavar="C", help="a cycle (-K: K before the last)"
    )
    p.add_argument("--why", default="", metavar="NAME", help="with --at: why NAME had its value")
    p.add_argument("--value", default="", metavar="EXPR", help="with --at: EXPR's value")


def check_questions(args: argparse.Namespace) -> None:
    """Refuse --why or --value without --at, and --at without either (before the run)."""
    if (args.why or args.value) and args.at is None:
        raise GrlError("--why and --value ask about one cycle: give it with --at C")
    if args.at is not None and not (args.why or args.value):
        raise GrlError("--at C: say what to ask about it with --why NAME or --value EXPR")
    if args.at is not None and getattr(args, "history", 1) == 0:
        raise GrlError("--at C asks the history: not with --history 0")


def answer_questions(args: argparse.Namespace, history: History | None, out: TextIO) -> None:
    """Print the answers to --at's questions (nothing without --at)."""
    if args.at is None:
        return
    if history is None:
        raise GrlError("no history was kept to ask about")
    if args.value:
        value = write_string(history.at(args.at, args.value))
        print(f"{args.value} at cycle {history.cycle_of(args.at)} = {value}", file=out)
    if args.why:
        print("\n".join(history.why(args.why, args.at)), file=out)


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Add `foxglove-layout` and `replay` to the `grl` command line."""
    f = sub.add_parser("foxglove-layout", help="print the Foxglove layout for grl's channels")
    f.add_argument(
        "--watch",
        type=names,
        default=[],
        help="comma-separated signals to plot (as --watch gave them)",
    )
    f.add_argument(
        "--program",
        default="",
        metavar="P.grl",
        help="a State Transitions series for each plan, action and arbitration of P.grl",
    )
    f.set_defaults(run=_foxglove_layout)
    from .rerun import add_command as add_replay

    add_replay(sub)


def _foxglove_layout(args: argparse.Namespace) -> int:
    from grl.observe import layout_text

    callees: list[str] = []
    arbitrations: list[str] = []
    if args.program:
        from grl import Runtime

        rt = Runtime()
        rt.load(args.program)
        callees = [d.name for d in rt.definitions() if d.role in ("action", "plan")]
        arbitrations = [a.name for a in rt.arbitrations()]
    print(layout_text(args.watch, callees, arbitrations))
    return 0

"""`grl test [PATH ...] [-k SUBSTRING] [--junit OUT.xml] [--plots DIR] [--seed N] [-x]
[-j N] [--backend c]`: find the tests, run each in a fresh Runtime, print one line per
test and, for a failure, what failed where. Exit 0 when all pass, 1 when any fails (a test
file that does not load counts as failed), 2 on a usage error.
"""

from __future__ import annotations

import argparse
import os
import sys

USAGE = 2


def add_commands(sub: argparse._SubParsersAction) -> None:
    """Add `test` to the `grl` command line."""
    t = sub.add_parser(
        "test",
        help="run the behavior tests of *.test.grl and test_*.grl files",
        description="Run behavior tests: each define-test of each test file in a fresh "
        "Runtime, on the simulator or on scripted inputs (docs/testing.md). Exit status "
        "0 when all pass, 1 when any fails, 2 on a usage error.",
    )
    t.add_argument(
        "paths", nargs="*", metavar="PATH", help="test files or folders to search (default: .)"
    )
    t.add_argument(
        "-k", dest="keyword", default="", metavar="SUBSTRING", help="only tests whose name holds it"
    )
    t.add_argument("--junit", default="", metavar="OUT.xml", help="write JUnit XML for CI")
    t.add_argument(
        "--plots", default="", metavar="DIR", help="write the picture of each failing run into DIR"
    )
    t.add_argument(
        "--seed",
        type=_count(0),
        default=0,
        metavar="N",
        help="the noise seed of every test that names none (default 0)",
    )
    t.add_argument("-x", dest="first", action="store_true", help="stop at the first failure")
    t.add_argument(
        "-j", dest="jobs", type=_count(1), default=1, metavar="N", help="run in N processes"
    )
    from grl.backends.cli import add_backend_option

    add_backend_option(t)
    t.set_defaults(run=run)


def _count(least: int):
    def parse(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if n < least:
            raise argparse.ArgumentTypeError(f"{n} is less than {least}")
        return n

    return parse


def _usage(message: str) -> int:
    print(f"error: {message}", file=sys.stderr)
    return USAGE


def run(args: argparse.Namespace) -> int:
    from grl.errors import GrlError

    from .report import junit, tally, text
    from .run import Options
    from .session import find_files, plan, run_jobs

    paths = args.paths or ["."]
    for out in (args.junit, args.plots):  # checked before any test runs, as grl sim does
        folder = os.path.dirname(os.path.abspath(out)) if out else ""
        if out and not os.path.isdir(folder):
            return _usage(f"cannot write {out}: no folder {folder}")
    if args.plots and os.path.exists(args.plots) and not os.path.isdir(args.plots):
        return _usage(f"--plots {args.plots}: not a folder")
    try:
        files = find_files(paths)
    except GrlError as e:
        return _usage(e.sentence())
    if not files:
        where = ", ".join(paths)
        return _usage(f"no test files in {where} (test files are *.test.grl and test_*.grl)")
    jobs, broken = plan(files, args.keyword)
    if not jobs and not broken:
        if args.keyword:
            return _usage(f"no test's name holds {args.keyword!r}")
        return _usage(f"no define-test in {', '.join(files)}")
    if args.backend == "c":  # no compiler: said once, before any test runs
        from grl import Runtime

        try:
            Runtime(backend="c")
        except GrlError as e:
            return _usage(e.sentence())
    options = Options(
        seed=args.seed, plots=args.plots or None, keep_trace=False, backend=args.backend
    )
    for result in broken:
        print(text(result), flush=True)
    stop = args.first and bool(broken)
    results = list(broken)
    if not stop:
        results += run_jobs(
            jobs,
            options,
            workers=args.jobs,
            stop_at_failure=args.first,
            each=lambda r: print(text(r), flush=True),
        )
    print(tally(results) + (" (on the C back end)" if args.backend == "c" else ""))
    if args.junit:
        try:
            with open(args.junit, "wb") as f:
                f.write(junit(results))
        except OSError as e:
            return _usage(f"cannot write {args.junit}: {e.strerror}")
    return 0 if all(r.passed for r in results) else 1

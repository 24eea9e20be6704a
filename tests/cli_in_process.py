"""`grl` run in the test's own process, as a fresh `python -m grl` would run it: the
`grl_cli` fixture (tests/conftest.py) and the helpers of folders whose fixtures are not
per test (tests/observe/observe_helpers.py). A module of its own, not conftest.py: a
folder's conftest would find another folder's under the same name."""

from __future__ import annotations

import io
import os
import signal
import sys
from dataclasses import dataclass
from pathlib import Path


@dataclass
class CLIResult:
    """What a `grl` command did, as subprocess.run(capture_output=True, text=True) says it."""

    args: list[str]
    returncode: int
    stdout: str
    stderr: str


# signals a command may take over (grl/progress.py `stopping()`); put back after each call
_SIGNALS = [s for s in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, s)]


def run_grl_in_process(
    argv: list[str], cwd: str | Path | None = None, stdin: str = ""
) -> CLIResult:
    """`grl.cli.main(argv)` as a fresh `python -m grl` process would run it: in `cwd`, with
    `stdin` as standard input, standard output and error captured (not terminals), no
    logging handler (so logging's last resort writes to that standard error, as in a
    process), and everything the command may change put back afterwards: the working
    folder, the environment, the signal handlers, the logging configuration, matplotlib's
    settings, the recursion limit, the threads' stack size and sys.path; a thread the
    command leaves running (one that would keep a process from exiting) fails the test.
    A Python exception that escapes main() is its traceback on standard error and status
    1, as in a process."""
    import logging
    import threading
    import traceback

    from grl import cli

    try:
        import matplotlib
    except ImportError:
        matplotlib = None
    saved_rc = matplotlib.rcParams.copy() if matplotlib else None
    saved_cwd = os.getcwd()
    saved_env = dict(os.environ)
    saved_handlers = {s: signal.getsignal(getattr(signal, s)) for s in _SIGNALS}
    saved_streams = sys.stdin, sys.stdout, sys.stderr
    root, grl_log = logging.getLogger(), logging.getLogger("grl")
    saved_root = root.handlers[:], root.level
    saved_grl = grl_log.handlers[:], grl_log.level, grl_log.propagate
    saved_limit, saved_stack = sys.getrecursionlimit(), threading.stack_size()
    saved_path = sys.path[:]
    threads = set(threading.enumerate())
    out, err = io.StringIO(), io.StringIO()
    try:
        if cwd is not None:
            os.chdir(cwd)
        root.handlers = []
        sys.stdin, sys.stdout, sys.stderr = io.StringIO(stdin), out, err
        try:
            code = cli.main(argv)
        except SystemExit as e:  # argparse's usage errors (2), --help and --version (0)
            if e.code is None or isinstance(e.code, int):
                code = e.code or 0
            else:
                print(e.code, file=sys.stderr)
                code = 1
        except Exception:
            traceback.print_exc()
            code = 1
        sys.stdout.flush()
        sys.stderr.flush()
    finally:
        sys.stdin, sys.stdout, sys.stderr = saved_streams
        os.chdir(saved_cwd)
        os.environ.clear()
        os.environ.update(saved_env)
        for s, handler in saved_handlers.items():
            signal.signal(getattr(signal, s), handler)
        root.handlers, root.level = saved_root
        grl_log.handlers, grl_log.level, grl_log.propagate = saved_grl
        if matplotlib:
            matplotlib.rcParams.update(saved_rc)
        sys.setrecursionlimit(saved_limit)
        threading.stack_size(saved_stack)
        sys.path[:] = saved_path
    # a thread the command left running would keep a real process from exiting
    for t in set(threading.enumerate()) - threads:
        if not t.daemon:
            t.join(timeout=10)
            assert not t.is_alive(), f"grl {' '.join(argv)} left the thread {t.name} running"
    return CLIResult(list(argv), code, out.getvalue(), err.getvalue())

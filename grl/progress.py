"""A long run's progress bar (prompt_toolkit's, on standard error, only on a terminal),
and its stop at a cycle boundary on Ctrl-C or SIGTERM.

A log file or a pipe gets no carriage-return frames: off a terminal (or with
`--quiet`) the bar is not drawn at all.
"""

from __future__ import annotations

import signal
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def progress(total: int, label: str, quiet: bool = False) -> Iterator:
    """Yields `advance(n)`, to call as work gets done; draws nothing off a terminal."""
    if quiet or total <= 0 or not sys.stderr.isatty():
        yield lambda n=1: None
        return
    from prompt_toolkit.output import create_output
    from prompt_toolkit.shortcuts import ProgressBar
    from prompt_toolkit.shortcuts.progress_bar import formatters as f

    shown = [
        f.Label(),
        f.Text(" "),
        f.Percentage(),
        f.Text(" "),
        f.Bar(),
        f.Text(" "),
        f.Progress(),
        f.Text(" cycles, "),
        f.IterationsPerSecond(),
        f.Text("/s, eta "),
        f.TimeLeft(),
    ]
    with ProgressBar(formatters=shown, output=create_output(stdout=sys.stderr)) as bar:
        counter = bar(label=label, total=total)

        def advance(n: int = 1) -> None:
            counter.items_completed += n
            bar.invalidate()

        yield advance
        counter.done = True


class Stop(threading.Event):
    """Set by the first Ctrl-C or SIGTERM; `by` names the signal ("" until then)."""

    by = ""


@contextmanager
def stopping() -> Iterator[Stop]:
    """A Stop set by the first Ctrl-C (SIGINT) or SIGTERM, so a long run ends at a cycle
    boundary and its host can still say what ran; the second Ctrl-C interrupts at once
    (KeyboardInterrupt). Off the main thread, where no handler can be installed, the
    Stop is never set and Ctrl-C interrupts as it always does."""
    stop = Stop()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return

    def handler(signum, frame) -> None:
        if stop.is_set() and signum == signal.SIGINT:
            raise KeyboardInterrupt
        stop.by = stop.by or ("Ctrl-C (SIGINT)" if signum == signal.SIGINT else "SIGTERM")
        stop.set()

    old = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield stop
    finally:
        for s, h in old.items():
            signal.signal(s, h)

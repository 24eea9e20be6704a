"""A long run's progress bar (prompt_toolkit's, on standard error, only on a terminal),
a live status line for runs without an end (`grl bridge`, `grl robot`), and their stop
at a cycle boundary on Ctrl-C or SIGTERM.

A log file or a pipe gets no carriage-return frames: off a terminal (or with
`--quiet`) the bar is not drawn at all, and the status line is a plain line now and
then.
"""

from __future__ import annotations

import os
import shutil
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TextIO


@contextmanager
def progress(total: int, label: str, quiet: bool = False) -> Iterator:
    """Yields `advance(n)`, to call as work gets done; draws nothing off a terminal."""
    if quiet or total <= 0 or not on_terminal(sys.stderr):
        yield lambda n=1: None
        return
    from prompt_toolkit.output import create_output
    from prompt_toolkit.shortcuts import ProgressBar
    from prompt_toolkit.shortcuts.progress_bar import ProgressBarCounter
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
        counter: ProgressBarCounter[int] = bar(label=label, total=total)

        def advance(n: int = 1) -> None:
            counter.items_completed += n
            bar.invalidate()

        yield advance
        # a run stopped early (Ctrl-C) is drawn where it stopped, not as a full bar
        if counter.items_completed >= total:
            counter.done = True
        else:
            counter.stopped = True


def on_terminal(stream: object) -> bool:
    """Whether `stream` is a terminal, where a line can be redrawn in place."""
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty())


REDRAW = 0.25  # seconds between redraws of a status line on a terminal


class Status:
    """One live line on `stream` (standard error) saying how a run goes.

    On a terminal the line is redrawn in place at most every REDRAW seconds, and a
    `note` (a report of its own) is printed above it. Elsewhere (a log, a pipe) there
    are no carriage returns: every `every` seconds the status is a plain line of its
    own, `LABEL: TEXT` (the first `every` seconds after the first update), and notes
    are plain lines. `every=0` shows no status at all
    (notes are still printed). Safe to call from several threads."""

    def __init__(self, label: str, every: float = 10.0, stream: TextIO | None = None) -> None:
        self.label = label
        self.every = every
        self.stream: TextIO = stream if stream is not None else sys.stderr
        self.live = on_terminal(self.stream) and every > 0
        self.period = REDRAW if self.live else every
        self._shown = ""  # the line on the terminal now ("" when none)
        self._due: float | None = None  # when the next line is due; set by the first update
        self._lock = threading.Lock()

    def update(self, text: Callable[[], str]) -> None:
        """Show `text()` if a line is due (it is called only then: it may be costly)."""
        if self.every <= 0 or (self._due is not None and time.monotonic() < self._due):
            return
        with self._lock:
            now = time.monotonic()
            if self._due is None and not self.live:  # the first plain line after `every`
                self._due = now + self.every
            if self._due is not None and now < self._due:
                return
            self._due = now + self.period
            line = f"{self.label}: {text()}"
            if self.live:
                width = max(20, self._columns() - 1)
                self._shown = line[:width]
                self._write(f"\r{self._shown}\x1b[K")
            else:
                self._write(line + "\n")

    def note(self, text: str) -> None:
        """A line of its own (a report); on a terminal, above the status line."""
        with self._lock:
            if self._shown:
                self._write(f"\r\x1b[K{text}\n{self._shown}\x1b[K")
            else:
                self._write(text + "\n")

    def close(self) -> None:
        """Clear the status line from the terminal (what follows starts a clean line)."""
        with self._lock:
            if self._shown:
                self._write("\r\x1b[K")
                self._shown = ""
            self.every = 0

    def _columns(self) -> int:
        try:  # the stream's own terminal: standard output may be a pipe
            return os.get_terminal_size(self.stream.fileno()).columns
        except (AttributeError, OSError, ValueError):
            return shutil.get_terminal_size((100, 24)).columns

    def _write(self, text: str) -> None:
        try:
            self.stream.write(text)
            self.stream.flush()
        except OSError:  # the terminal is gone (SIGHUP: EIO): nothing more is shown, and
            # the run's own ending (the zero command, the recording's close) goes on
            self.every = 0
            self._shown = ""


class Stop(threading.Event):
    """Set by the first Ctrl-C, SIGTERM or SIGHUP; `by` names the signal ("" until then)."""

    by = ""


_SIGNAL_WORDS = {signal.SIGINT: "Ctrl-C (SIGINT)"}
if hasattr(signal, "SIGHUP"):
    _SIGNAL_WORDS[signal.SIGHUP] = "SIGHUP (the terminal closed)"


@contextmanager
def stopping() -> Iterator[Stop]:
    """A Stop set by the first Ctrl-C (SIGINT), SIGTERM or SIGHUP, so a long run ends at a
    cycle boundary and its host can still say what ran; the second Ctrl-C interrupts at once
    (KeyboardInterrupt). Off the main thread, where no handler can be installed, the
    Stop is never set and Ctrl-C interrupts as it always does."""
    stop = Stop()
    if threading.current_thread() is not threading.main_thread():
        yield stop
        return

    def handler(signum, frame) -> None:
        if stop.is_set() and signum == signal.SIGINT:
            raise KeyboardInterrupt
        stop.by = stop.by or _SIGNAL_WORDS.get(signum, signal.Signals(signum).name)
        stop.set()

    # SIGHUP (the terminal or the ssh session closed) ends a run the same way, unless it
    # is ignored already (under nohup the run must go on)
    wanted = [signal.SIGINT, signal.SIGTERM]
    if hasattr(signal, "SIGHUP") and signal.getsignal(signal.SIGHUP) is not signal.SIG_IGN:
        wanted.append(signal.SIGHUP)
    old = {s: signal.signal(s, handler) for s in wanted}
    try:
        yield stop
    finally:
        for s, h in old.items():
            signal.signal(s, h)

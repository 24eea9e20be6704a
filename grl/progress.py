"""A progress bar for long runs: prompt_toolkit's, on standard error, only on a terminal.

A log file or a pipe gets no carriage-return frames: off a terminal (or with
`--quiet`) the bar is not drawn at all.
"""

from __future__ import annotations

import sys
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

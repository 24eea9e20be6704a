"""A notebook's session: the REPL's session, with a cell's outcome kept for its reply.

The session semantics are the REPL's own (`repl.session.Session`, imported here only
when a kernel starts, so nothing in grl imports the REPL at module level): a cell's
forms are one transaction, redefinitions are reported, a running plan restarted by a
redefinition says so. What differs is where things go: the value of a cell becomes its
`execute_result`, an error its `error` reply, and everything else a stream message.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cache

from grl import GrlError, IncompleteInput

HISTORY = 5000
"""Cycles of traced values kept for `,plot` (the oldest are dropped)."""


@dataclass
class Part:
    """A piece of a cell: forms (one transaction) or one meta-command line."""

    text: str
    first_line: int  # 0-based line of the cell where the piece starts
    command: bool


def split_cell(text: str) -> list[Part]:
    """The cell's pieces: runs of form lines, and lines starting with `,` between forms."""
    from grl.reader import read_all

    def complete(src: str) -> bool:
        try:
            read_all(src, "<cell>")
        except IncompleteInput:
            return False
        except GrlError:
            return True  # evaluating it reports the syntax error
        return True

    parts: list[Part] = []
    pending: list[str] = []
    start = 0
    for i, line in enumerate(text.split("\n")):
        if line.lstrip().startswith(",") and complete("\n".join(pending)):
            if "\n".join(pending).strip():
                parts.append(Part("\n".join(pending), start, False))
            parts.append(Part(line.strip(), i, True))
            pending, start = [], i + 1
        else:
            pending.append(line)
    if "\n".join(pending).strip():
        parts.append(Part("\n".join(pending), start, False))
    return parts


@dataclass
class Outcome:
    """What one cell gave: its result text, the errors it met."""

    result: str | None = None
    errors: list[GrlError] = field(default_factory=list)


@cache
def session_class() -> type:
    """The REPL's Session, specialised for cells (built on first use: see the module)."""
    from grl_repl.session import Session

    class CellSession(Session):
        """A Session whose results and errors belong to the cell being run."""

        source_name = "cell"

        def __init__(
            self,
            write: Callable[[str], None],
            write_error: Callable[[str], None],
            display: Callable[[dict], None],
            hz: float = 20.0,
        ) -> None:
            self.write_error = write_error
            self.display = display  # a rich output: {mime type: data}
            self.outcome: Outcome | None = None  # set while a cell runs
            self._cell_thread: threading.Thread | None = None
            self.history: deque = deque(maxlen=HISTORY)  # (time, {name: value}) per cycle
            self.recorded: list[str] = []  # names recorded into history besides ,trace's
            self.recorders: list[Callable[[], None]] = []  # called after each cycle
            super().__init__(write=write, hz=hz)

        def begin_cell(self) -> Outcome:
            self.outcome = Outcome()
            self._cell_thread = threading.current_thread()
            return self.outcome

        def end_cell(self) -> None:
            self.outcome = None
            self._cell_thread = None

        def _in_cell(self) -> bool:
            return self.outcome is not None and threading.current_thread() is self._cell_thread

        def show_result(self, value: object) -> None:
            if self._in_cell():
                self.outcome.result = self.show_value(value)
            else:
                super().show_result(value)

        def _error(self, e: GrlError) -> None:
            self.errors = getattr(self, "errors", 0) + 1
            self.last_error = e
            self.rt.define("*e", e)
            if self._in_cell():
                self.outcome.errors.append(e)
            else:  # a cycle of the background loop failed: say so where the user looks
                self.write_error(e.format())

        def _cycle(self) -> None:
            super()._cycle()
            names = list(dict.fromkeys([*self.traced, *self.recorded]))
            if names:
                row = {}
                for name in names:
                    try:
                        row[name] = self.rt.value(name)
                    except GrlError:
                        pass
                self.history.append((self.rt.time, row))
            for recorder in list(self.recorders):
                recorder()

    return CellSession

"""A notebook's front end of the interactive session (grl/interactive): a cell's outcome
kept for its reply.

The session semantics are the REPL's own: a cell's forms are one transaction,
redefinitions are reported, a running plan restarted by a redefinition says so. What
differs is where things go: the value of a cell becomes its `execute_result`, an error its
`error` reply, a table or a picture a `display_data`, and everything else a stream message.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field

from grl import GrlError
from grl.interactive import Frontend, Session, complete


@dataclass
class Part:
    """A piece of a cell: forms (one transaction) or one meta-command line."""

    text: str
    first_line: int  # 0-based line of the cell where the piece starts
    command: bool


def split_cell(text: str) -> list[Part]:
    """The cell's pieces: runs of form lines, and lines starting with `,` between forms."""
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


class CellFrontend(Frontend):
    """Results and errors of the cell being run belong to its reply; the background
    loop's (a cycle that failed between cells) go to the stream where the user looks."""

    rich = True

    def __init__(
        self,
        write: Callable[[str], None],
        write_error: Callable[[str], None],
        display: Callable[[dict[str, str]], None],
    ) -> None:
        super().__init__(write)
        self.write_error = write_error
        self.show = display
        self.outcome: Outcome | None = None  # set while a cell runs
        self._cell_thread: threading.Thread | None = None

    def begin_cell(self) -> Outcome:
        self.outcome = Outcome()
        self._cell_thread = threading.current_thread()
        return self.outcome

    def end_cell(self) -> None:
        self.outcome = None
        self._cell_thread = None

    def _cell(self) -> Outcome | None:
        """The outcome of the cell this thread is running, if it is the cell's thread."""
        if threading.current_thread() is self._cell_thread:
            return self.outcome
        return None

    def result(self, text: str) -> None:
        outcome = self._cell()
        if outcome is not None:
            outcome.result = text
        else:
            self.write(text)

    def error(self, e: GrlError) -> None:
        outcome = self._cell()
        if outcome is not None:
            outcome.errors.append(e)
        else:
            self.write_error(e.format())

    def display(self, data: dict[str, str]) -> None:
        self.show(data)


def cell_session(frontend: CellFrontend, hz: float = 20.0, backend: str = "python") -> Session:
    """The session a kernel runs: no program, no world yet (,sim WORLD adds one), on
    `backend` (a GrlError for "c" without a C compiler)."""
    return Session(hz=hz, frontend=frontend, source_name="cell", unit="cell", backend=backend)

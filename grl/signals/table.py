"""The signal table: every global GRL name bound to a `Cell`, with transactions.

A transaction (one `load` or one `eval`) records each cell's previous definition the
first time it changes, so a transaction whose network fails to link can be undone
exactly (SPEC §4). The table also numbers the state elements created while a
definition is evaluated: (definition name, ordinal) is the key that lets a state
element keep its value across a redefinition.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from grl.signals.signal import Cell
from grl.source import Span


class SignalTable:
    """Global GRL names → cells, in the order they were first defined."""

    def __init__(self) -> None:
        self.cells: dict[str, Cell] = {}
        self._journal: dict[str, tuple[Any, ...]] | None = None
        self._retired: dict[str, Cell] = {}
        self._created: list[str] = []
        self._defining: list[list[Any]] = [["<top level>", 0]]
        self.requests: list[tuple[Any, ...]] = []

    # --- cells -------------------------------------------------------------------

    def cell(self, name: str, role: str = "signal") -> Cell:
        """The cell called `name`, made (declared, undefined) if it is new."""
        c = self.cells.get(name)
        if c is None:
            # a cell made by a rejected transaction is revived, not replaced: code
            # that was built in it (a procedure's body) still refers to that object
            c = self._retired.pop(name, None) or Cell(name, role)
            c.role = role
            self.cells[name] = c
            self._created.append(name)
        return c

    def declare(self, name: str, role: str, span: Span | None) -> Cell:
        """`(define-signal name)`: the cell, remembering where a new one was declared."""
        c = self.cell(name, role)
        if c.definition is None and c.defined_at is None:
            c.defined_at = span
        return c

    def define(self, name: str, definition: object, role: str, span: Span | None) -> Cell:
        """Give the cell `name` a new definition (journaled for rollback)."""
        c = self.cell(name, role)
        if self._journal is not None and name not in self._journal:
            self._journal[name] = (c.definition, c.role, c.defined_at)
        c.definition = definition
        c.role = role
        c.defined_at = span
        return c

    # --- transactions --------------------------------------------------------------

    def begin(self) -> None:
        self._journal = {}
        self._created = []
        # outside any definition, the ordinal is never reused: state built by plain
        # Scheme code in two transactions must not share a key
        self._defining = [self._defining[0]]

    def changed(self) -> list[str]:
        """Names whose definitions the open transaction changed."""
        return list(self._journal or ())

    def rollback(self) -> None:
        """Put back every definition the open transaction changed."""
        self.requests = []
        for name, (definition, role, span) in (self._journal or {}).items():
            c = self.cells[name]
            c.definition, c.role, c.defined_at = definition, role, span
        for name in self._created:  # cells the transaction made: gone again
            made = self.cells.pop(name, None)
            if made is not None:
                made.definition, made.defined_at = None, None
                self._retired[name] = made
        self._journal = None
        self._created = []

    def commit(self) -> None:
        self._journal = None

    # --- state keys --------------------------------------------------------------

    @contextmanager
    def defining(self, name: str) -> Iterator[None]:
        """State elements made inside are keyed (name, 0), (name, 1), ..."""
        self._defining.append([name, 0])
        try:
            yield
        finally:
            self._defining.pop()

    def defining_name(self) -> str:
        """The name of the definition being evaluated (names anonymous actions)."""
        name: str = self._defining[-1][0]
        return name

    # --- host requests made by the program (top-level start and stop) ------------

    def request(self, kind: str, target: str, args: list[Any], span: Span | None) -> object:
        """Queue a top-level `(start (p ...))` / `(stop p)`: the runtime carries it out
        when the transaction has linked, so it acts from the next cycle on."""
        self.requests.append((kind, target, args, span))
        from grl.reader.datum import UNSPECIFIED

        return UNSPECIFIED

    def take_requests(self) -> list[tuple[Any, ...]]:
        out, self.requests = self.requests, []
        return out

    def state_key(self) -> tuple[str, int]:
        top = self._defining[-1]
        key = (top[0], top[1])
        top[1] += 1
        return key

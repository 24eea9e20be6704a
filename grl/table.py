"""A table of named entries: what every part of grl that grows keeps its kinds of thing in.

The plan forms (grl/plans/vocabulary.py), the run-time operators
(grl/compiler/operator_table.py), the bridge's conversions (grl/bridge/conversions.py) and
middlewares (grl/bridge/middleware.py), the channel kinds (grl/observe/encode.py) and the
meta-commands (grl/interactive/commands.py) are each one `Table`: an entry (a NamedTuple or
frozen dataclass with a `name`) is added, removed, or added for the length of a `with`
(`added`, a host's or a test's way to extend grl and put it back as it was).

Each table says what its entries are called in its errors (`what`: "plan form X is already
defined"), whether a name already there is refused (the default) or replaced in its place
(`replace`), and what else adding or removing an entry does: `on_add(entry)` runs after the
duplicate check and before the entry goes in (an exception it raises refuses the entry, and
the table is unchanged), `on_remove(entry)` after it is taken out (a side index kept in step,
a procedure made for it taken away).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Generic, Protocol, TypeVar


class Named(Protocol):
    """What a table's entry has: its name, read-only (a NamedTuple's field is)."""

    @property
    def name(self) -> str: ...


T = TypeVar("T", bound=Named)


class Table(Generic[T]):
    """Entries by name, in the order they were added (`entries`, a plain dict that a
    module can export as its table, e.g. `CONVERSIONS`)."""

    def __init__(
        self,
        what: str,
        *,
        replace: bool = False,
        on_add: Callable[[T], None] | None = None,
        on_remove: Callable[[T], None] | None = None,
    ) -> None:
        self.what = what
        self.replace = replace
        self.on_add = on_add
        self.on_remove = on_remove
        self.entries: dict[str, T] = {}

    def add(self, entry: T) -> T:
        """Add `entry`; a name already there is refused (ValueError "WHAT NAME is already
        defined"), or with `replace` takes the place of the one there."""
        if entry.name in self.entries and not self.replace:
            raise ValueError(f"{self.what} {entry.name} is already defined")
        if self.on_add is not None:
            self.on_add(entry)
        self.entries[entry.name] = entry
        return entry

    def remove(self, name: str) -> None:
        """Take the entry `name` out (KeyError when there is none)."""
        entry = self.entries.pop(name)
        if self.on_remove is not None:
            self.on_remove(entry)

    @contextmanager
    def added(self, entry: T) -> Iterator[T]:
        """`with table.added(entry): ...`: the table with `entry`, as it was after (the
        entry it replaced, in a `replace` table, is put back in its place)."""
        before = self.entries.get(entry.name)
        self.add(entry)
        try:
            yield entry
        finally:
            if before is None:
                self.remove(entry.name)
            else:
                self.add(before)

    def get(self, name: str) -> T | None:
        return self.entries.get(name)

    def __getitem__(self, name: str) -> T:
        return self.entries[name]

    def __contains__(self, name: object) -> bool:
        return name in self.entries

    def __iter__(self) -> Iterator[str]:
        return iter(self.entries)

    def __len__(self) -> int:
        return len(self.entries)

    def __repr__(self) -> str:
        return f"Table({self.what!r}, {list(self.entries)})"

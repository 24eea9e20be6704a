"""The meta-commands' table: `,name args` in the REPL and in a notebook cell alike.

One entry per command (`Command`: its name, its usage line for ,help, and what it does
to a `Session`), registered with `@command(usage)` (grl/interactive/control.py and
views.py hold the bundled ones) or `add(Command(...))` by a host or a plugin. A command
writes text through `session.write` and rich output through `session.display`; a front
end renders both its own way (the kernel as a table or a picture in the cell).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from grl import GrlError
from grl.table import Table

if TYPE_CHECKING:
    from grl.interactive.session import Session

Run = Callable[["Session", list[str]], None]


@dataclass(frozen=True)
class Command:
    """One meta-command. `usage` is `NAME ARGS  what it does`, as ,help lists it; with
    `whole`, the arguments come as one string (`,time (f 1 2)`), else split at spaces."""

    name: str
    usage: str
    run: Run
    whole: bool = False


TABLE = Table[Command]("meta-command", replace=True)
"""The meta-commands (grl/table.py): `add(entry)` makes `entry` a meta-command (a command
of the same name is replaced, in its place); `remove(name)`; `with added(entry): ...`."""

COMMANDS: dict[str, Command] = TABLE.entries

add = TABLE.add
remove = TABLE.remove
added = TABLE.added


def command(usage: str, whole: bool = False) -> Callable[[Run], Run]:
    """Register the decorated function as the command `usage` names."""

    def register(f: Run) -> Run:
        add(Command(usage.split()[0], usage, f, whole))
        return f

    return register


def find(name: str) -> Command:
    """The command `name`, or the one command it is a prefix of (`,st` is ambiguous,
    `,sta` is ,stats); else an error that suggests the closest names."""
    if name in COMMANDS:
        return COMMANDS[name]
    matches = [c for c in COMMANDS if c.startswith(name)] if name else []
    if len(matches) == 1:
        return COMMANDS[matches[0]]
    if len(matches) > 1:
        raise GrlError(f"ambiguous command ,{name}: " + " ".join(f",{m}" for m in sorted(matches)))
    close = difflib.get_close_matches(name, COMMANDS, n=3, cutoff=0.6)
    hint = f": did you mean {' or '.join(f',{c}' for c in close)}?" if close else ""
    raise GrlError(f"unknown command ,{name}{hint} (,help lists them)")


def run_command(session: Session, text: str) -> None:
    """Run the meta-command `text` (without its comma); its error is reported as an
    input's error is (counted, shown, *e)."""
    name, _, rest = text.strip().partition(" ")
    try:
        entry = find(name)
        entry.run(session, [rest.strip()] if entry.whole else rest.split())
    except GrlError as e:
        session.report(e)


def usage_lines() -> list[str]:
    """,help's list: every command's usage, in the order they were registered."""
    width = max((len(c.usage.partition("  ")[0]) for c in COMMANDS.values()), default=0)
    out = []
    for c in COMMANDS.values():
        head, _, what = c.usage.partition("  ")
        out.append(f"  ,{head:<{width}}  {what.strip()}")
    return out

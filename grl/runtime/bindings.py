"""The inputs and outputs a host is bound to: their type and shape hold across
redefinitions unless the host accepts a change.

A host that feeds an input (`set_input`, `on_input`) or reads an output (`on_output`,
`require_finite`) was written for that signal's type and shape: a simulator sends
scalar poses, a motor driver expects an rt-vector. A redefinition that changes one
under it would pass the linker (every consumer inside the program is re-checked when
the network is relinked) and then fail in the host. So the transaction is refused as a
LinkError instead, unless the host said beforehand, with `Runtime.allow_change(name)`,
that it can take the change.
"""

from __future__ import annotations

from typing import Any

from grl.compiler.network import GroupNode, Network, Node
from grl.errors import LinkError
from grl.signals.signal import article


def check_bindings(
    old: Network, new: Network, fed: set[str], read: set[str], accepted: set[str]
) -> None:
    """Raise a LinkError for the first bound name whose role, type or shape `new`
    changes, unless it is in `accepted`."""
    names = sorted(fed - accepted) + sorted(read - fed - accepted)  # causes first
    for name in names:
        before, after = old.cells.get(name), new.cells.get(name)
        if before is None:
            continue
        role = "input" if name in fed else "output"
        if (
            after is not None
            and new.roles.get(name) == old.roles.get(name)
            and _same(_signature(before), _signature(after))
        ):
            continue
        host = (
            "feeds (set_input, on_input)"
            if role == "input"
            else "reads (on_output, require_finite)"
        )
        if new.roles.get(name) != role:
            change = f"it {article(new.roles.get(name) or 'signal')}, not an {role}"
        else:
            change = _change(name, before, after)
        raise LinkError(
            f"{name} is an {role} that the host {host}: the new definition makes "
            f"{change}; a host that can take the change accepts it first "
            f'(Runtime.allow_change("{name}"))',
            new.spans.get(name),
        )


def _change(name: str, before: Node | GroupNode, after: Node | GroupNode | None) -> str:
    """What changed, down to the field of a group that did: `its translation a vector
    of 3 numbers instead of a number`."""
    path = ""
    while (
        isinstance(before, GroupNode)
        and isinstance(after, GroupNode)
        and before.gtype is after.gtype
    ):
        for field, p, q in zip(before.gtype.fields, before.parts, after.parts):
            if not _same(_signature(p), _signature(q)):
                path, before, after = f"{path}{'.' if path else ''}{field}", p, q
                break
        else:
            break
    return f"{'its ' + path if path else 'it'} {_describe(after)} instead of {_describe(before)}"


def _signature(x: Node | GroupNode) -> tuple[Any, ...]:
    if isinstance(x, GroupNode):
        return ("group", x.gtype.name, tuple(_signature(p) for p in x.parts))
    return ("node", x.vtype, x.shape)


def _same(a: tuple[Any, ...], b: tuple[Any, ...]) -> bool:
    """Signatures equal, where a type the linker could not tell ("any") fits any."""
    if a[0] != b[0] or a[0] == "group" and a[1] != b[1]:
        return False
    if a[0] == "group":
        return all(_same(p, q) for p, q in zip(a[2], b[2]))
    return a[2] == b[2] and (a[1] == b[1] or "any" in (a[1], b[1]))


def _describe(x: Node | GroupNode | None) -> str:
    if x is None:
        return "undefined"
    if isinstance(x, GroupNode):
        return article(x.gtype.name)
    what = {"number": "number", "bool": "boolean", "symbol": "symbol"}.get(x.vtype, "value")
    return f"a vector of {x.shape[0]} {what}s" if x.shape else article(what)

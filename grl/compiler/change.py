"""The change an incremental redefinition makes (docs/architecture.md, "The compiler's
stages"): what the relink did (`Change`, one `Redefined` per element), so that it can be
finished or taken back, and `Fallback`, how every stage says it cannot be sure to give
what the full link and generation give.

The stages come in a line, each importing only those before it: this module; the
relinking of actions and plans (elements.py) and of signals (incremental.py); the
regeneration of the elements' code (regroup.py) and of the signals' lines and the step
function (rebuild.py).
"""

from __future__ import annotations

from grl.signals.machine import Linked
from grl.source import Span

from . import certain
from .network import Node


class Fallback(Exception):
    """The incremental path cannot be sure to give what the full link gives: the caller
    links and generates in full. `reason` says why, in a few words."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class Redefined:
    """What the relink did to one element (an action or a plan), for its regeneration."""

    def __init__(self, name: str, old: Linked, registers: list[Node]) -> None:
        self.name = name
        self.old = old  # the Linked it was an element of
        self.registers = registers  # its registers' nodes (the old ones, kept)
        self.body: list[Node] = []  # the nodes its code computes (new, or its old ones)
        self.removed: list[Node] = []  # the old ones nothing reads any more
        self.old_nodes: list[Node] = []  # the old nodes of its code (what it owned)
        # kept nodes of its behavior, with the new form's span they are now at
        self.respan: list[tuple[Node, Span | None]] = []


class Change:
    """What the relink did, to finish (`commit`) or take back (`rollback`)."""

    def __init__(self, linker, net) -> None:
        self.linker = linker
        self.net = net
        # (old root or None for a new definition, new nodes, removed nodes)
        self.replaced: list[tuple[Node | None, list[Node], list[Node]]] = []
        self.made: list[Node] = []  # every node made while relinking
        self.elements: list[Redefined] = []  # the elements relinked
        self.undo: list = []

    def rollback(self) -> None:
        for fn in reversed(self.undo):
            fn()
        self.undo = []
        for n in self.made:  # a Scheme value may hold their signals: never reuse them
            n.order = -2

    def commit(self) -> None:
        removed = [n for _, _, gone in self.replaced for n in gone]
        for n in removed + [n for r in self.elements for n in r.removed]:
            n.order = -2  # a later read of its signal object relinks in full
        self.linker.net = self.net
        self.undo = []


def typed(linker, fresh: list[Node]) -> list[Node]:
    """Type and number the new nodes in order, and say what they certainly hold; a
    state element or an input among them is a Fallback (the full link places those)."""
    for n in fresh:
        if n.kind in ("state", "input"):
            raise Fallback(f"a new {n.kind} element ({n.label})")
    for n in fresh:
        linker.typecheck(n)
        n.order = linker.next_order
        linker.next_order += 1
    certain.infer(fresh)
    return fresh


def no_slot(node: Node, sub: str, init: object) -> int:
    """The slot callback of generation on the incremental path: a state element is
    never made there (`typed`), so asking for a slot is a Fallback."""
    raise Fallback(f"a state slot for {node.label}")

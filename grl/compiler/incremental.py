"""Incremental redefinition: relink and regenerate only the definitions that changed.

A transaction that redefines signals whose new definitions have the type facts of the
old ones (type, shape, exactness, ...) changes no line of anything that reads them:
their readers keep their nodes and their code. `relink` resolves each changed
definition anew and puts the new root's contents into the old root node (which every
reader points to, and whose local name every reader's line uses); `regenerate`
(rebuild.py) writes the lines of the new nodes into the chunk that held the old root, and
assemble.py recompiles only the chunks whose text changed. A new definition is linked
the same way and its lines go at the end of the last chunk. A redefined action or
plan is relinked and regenerated on its own by elements.py.

Whenever this cannot be sure to give what a full link and generation give, it says
so (None) and the caller does the full work: a retyped definition, a changed role, a
state element, a group, a new action or plan (and what elements.py cannot do),
a definition whose nodes another definition reads through a shared Scheme value, in
one that read an unnamed node of another definition (whether that node is computed
in a plan state or an `if`'s arm depends on who reads it: parts.py), a new definition
that reads something computed after it or inside an arm, an `if` in a redefinition
that keeps one of the old definition's nodes, or any error
(the full link reports it with its usual message). The code of the actions and plans
(the group functions, assemble.py) reads the redefined root by its unchanged local name.
"""

from __future__ import annotations

import itertools

from grl.errors import GrlError
from grl.reader.printer import write_string
from grl.signals.machine import machine_of
from grl.signals.signal import Cell, Signal
from grl.signals.table import SignalTable

from . import certain, elements
from . import link as _link
from .generate import _info
from .network import GroupNode, Network, Node, flatten, holds_floats, in_order

STRUCTURE = {"kind", "op", "args", "value", "fn", "label", "span", "index", "state", "key", "order"}
"""Node fields that say what a node computes; the others are facts its readers use."""
MAX_CHANGED = 16


class _Fallback(Exception):
    """The incremental path cannot be sure: do the full link."""


class Linker(_link.Linker):
    """The linker, remembering which definition made each node, so that a later
    redefinition can be relinked on its own (`relink`)."""

    def __init__(self, table: SignalTable, clocks: dict) -> None:
        super().__init__(table, clocks)
        self.owner: dict[int, str] = {}  # id(node) → the definition that made it
        self.owned: dict[str, list[Node]] = {}
        self.shared: set[str] = set()  # definitions whose nodes others read directly
        self.crossed: set[int] = set()  # ids of those nodes
        self.next_order = 0
        self.recent: list[int] = []  # memo keys set while relinking one definition
        self.labels: dict[tuple, str] = {}  # a constant → its label

    def link(self) -> Network:
        net = super().link()
        self.next_order = len(net.nodes)
        return net

    def resolve(self, sig: object) -> Node | GroupNode:
        hit = self.memo.get(id(sig))  # (only signals, which this keeps alive, are keys)
        if hit is not None:
            if type(sig) is not Cell:  # a signal object reached twice (a Scheme value)
                for n in flatten([hit]):
                    if n.order == -2:
                        raise _Fallback  # a node a redefinition removed
                    owner = self.owner.get(id(n))
                    if owner is not None and owner != self.context[-1][0]:
                        self.shared.add(owner)
                        self.crossed.add(id(n))
            return hit
        out = super().resolve(sig)
        if isinstance(sig, Signal):
            self.recent.append(id(sig))
        if isinstance(out, Node) and id(out) not in self.owner and out.kind != "clock":
            name = self.context[-1][0]
            self.owner[id(out)] = name
            self.owned.setdefault(name, []).append(out)
            self.keep.append(out)  # its id stays its own while `owner` names it
        return out

    def constant(self, value: object, span) -> Node:
        # the label is the value as Scheme writes it: the same few constants recur
        key = (type(value), repr(value)) if type(value) in (int, float) else None
        if key is None:
            return super().constant(value, span)
        label = self.labels.get(key)
        if label is None:
            label = self.labels[key] = write_string(value)
        return Node("const", label, span, value=value)


class Change:
    """What `relink` did, to finish (`commit`) or take back (`rollback`)."""

    def __init__(self, linker: Linker, net: Network) -> None:
        self.linker = linker
        self.net = net
        self.replaced: list[tuple[Node, list[Node], list[Node]]] = []  # root, new, removed
        self.made: list[Node] = []  # every node made while relinking
        self.elements: list = []  # the elements relinked (elements.Redefined)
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


def relink(linker: Linker | None, table: SignalTable) -> tuple[Network, Change] | None:
    """The network with the transaction's changed definitions relinked, or None."""
    if linker is None or not isinstance(linker, Linker):
        return None
    net = linker.net
    changed = table.changed()
    if not changed or len(changed) > MAX_CHANGED:
        return None
    # cells are never removed: new ones come last, after the same cells in the same order
    added = [name for name in changed if name not in net.cells]
    redefined = [
        name
        for name in changed
        if name not in added and machine_of(table.cells[name].definition) is not None
    ]
    if redefined and not net.machines:
        return None
    if len(table.cells) != len(net.cells) + len(added):
        return None
    if added and list(itertools.islice(reversed(table.cells), len(added)))[::-1] != added:
        return None
    new_net = _copy(net)
    change = Change(linker, new_net)
    try:
        for name in changed:
            if name in redefined:
                continue  # an action or a plan: after the signals it may read
            one = _link_new if name in added else _relink_one
            if not one(linker, table, new_net, name, change):
                change.rollback()
                return None
        if redefined and not elements.relink(linker, table, new_net, redefined, change):
            change.rollback()
            return None
    except (_Fallback, GrlError, RecursionError):
        change.rollback()
        return None
    except BaseException:
        change.rollback()
        raise
    return new_net, change


def _copy(net: Network) -> Network:
    out = Network()
    out.nodes = list(net.nodes)
    out.inputs = net.inputs
    out.cells = dict(net.cells)
    out.roles = net.roles
    out.spans = dict(net.spans)
    out.machines = net.machines
    out.extra_roots = net.extra_roots
    out.node_of = net.node_of
    return out


def _relink_one(linker: Linker, table: SignalTable, net: Network, name: str, ch: Change) -> bool:
    cell = table.cells[name]
    old = net.cells.get(name)
    if cell.definition is None or cell.role != net.roles.get(name) or name in linker.shared:
        return False
    if not isinstance(old, Node) or old.kind != "op" or linker.owner.get(id(old)) != name:
        return False
    old_owned = linker.owned.get(name, [])
    if any(n.kind in ("state", "input") for n in old_owned):
        return False
    old_ids = {id(n) for n in old_owned}
    if not _reads_only_named(old_owned, old_ids, net):
        return False
    memo, owned = linker.memo, linker.owned
    shared = set(linker.shared)

    def undo() -> None:
        memo[id(cell)] = old
        owned[name] = old_owned
        linker.shared = shared

    ch.undo.append(undo)
    del memo[id(cell)]
    owned[name] = []
    linker.context, linker.resolving, linker.pending = [("program", None)], [], []
    linker.recent = []
    try:
        new = linker.resolve(cell)
    finally:
        ch.made.extend(n for n in owned[name])
    if linker.pending or not isinstance(new, Node) or new.kind != "op" or id(new) in old_ids:
        return False
    if linker.owner.get(id(new)) != name:
        return False
    # what the new definition computes: its own nodes, old ones it reuses included
    reach = _reach(linker, name, new)
    if id(old) in reach:
        return False
    fresh = _typed(linker, in_order([new], lambda n: id(n) in reach and id(n) not in old_ids))
    if fresh is None or not _same_facts(old, new):
        return False
    if len(fresh) < len(reach) and any(n.op == "if" for n in [*old_owned, *fresh]):
        return False  # an old node kept, and an `if` block that may have held it (parts.py)
    owned[name] = [n for n in old_owned if id(n) in reach] + [n for n in fresh if n is not new]
    owned[name].append(old)
    removed = [n for n in old_owned if id(n) not in reach and n is not old]
    # the old root takes the new root's contents: readers keep pointing at it
    saved = {s: getattr(old, s, _UNSET) for s in Node.__slots__}

    def restore() -> None:
        for s, v in saved.items():
            _set(old, s, v)

    ch.undo.append(restore)
    for s in Node.__slots__:
        if s != "order":
            _set(old, s, getattr(new, s, _UNSET))
    for key in linker.recent:  # the signals that resolved to the new root: to the old
        if memo.get(key) is new:
            memo[key] = old
    memo[id(cell)] = old
    linker.owner[id(old)] = name
    fresh = [n for n in fresh if n is not new]
    if fresh:
        at = net.nodes.index(old)  # (nodes compare by identity)
        net.nodes[at:at] = fresh
    for n in removed:
        try:
            del net.nodes[net.nodes.index(n)]
        except ValueError:  # made but never read (the arm a constant test did not take)
            pass
    net.spans[name] = cell.defined_at
    ch.replaced.append((old, fresh, removed))
    return True


_UNSET = object()


def _reads_only_named(nodes: list[Node], ids: set[int], net: Network) -> bool:
    """Whether what `nodes` read outside themselves is named signals, inputs, constants
    and clocks only: computed every cycle whoever reads them (parts.py), so that the
    others' placement in the elements' code cannot change when `nodes` stop reading."""
    for n in nodes:
        for a in n.args:
            if id(a) not in ids and a.kind not in ("const", "clock", "input"):
                if net.cells.get(a.label) is not a:
                    return False
    return True


def _set(node: Node, slot: str, v: object) -> None:
    if v is _UNSET:
        if hasattr(node, slot):
            delattr(node, slot)
    else:
        setattr(node, slot, v)


def _link_new(linker: Linker, table: SignalTable, net: Network, name: str, ch: Change) -> bool:
    """A new definition: its nodes after every other (all it reads is computed before)."""
    cell = table.cells[name]
    if cell.definition is None:
        return False
    memo, owned = linker.memo, linker.owned

    def undo() -> None:
        memo.pop(id(cell), None)
        owned.pop(name, None)

    ch.undo.append(undo)
    owned[name] = []
    linker.context, linker.resolving, linker.pending = [("program", None)], [], []
    try:
        new = linker.resolve(cell)
    finally:
        ch.made.extend(owned[name])
    if linker.pending or not isinstance(new, Node) or new.kind != "op":
        return False
    if linker.owner.get(id(new)) != name or new.label != name:
        return False
    reach = _reach(linker, name, new)
    fresh = _typed(linker, in_order([new], lambda n: id(n) in reach))
    if fresh is None:
        return False
    owned[name] = fresh
    net.cells[name] = new
    if net.roles is linker.net.roles:
        net.roles = dict(net.roles)
    net.roles[name] = cell.role
    net.spans[name] = cell.defined_at
    net.nodes.extend(fresh)
    ch.replaced.append((None, fresh, []))
    return True


def _reach(linker: Linker, name: str, root: Node) -> dict[int, Node]:
    """The nodes of definition `name` from `root`: those it owns, and new clocks."""
    reach: dict[int, Node] = {}
    stack = [root]
    while stack:
        n = stack.pop()
        if id(n) in reach:
            continue
        reach[id(n)] = n
        stack.extend(a for a in n.args if linker.owner.get(id(a)) == name or _new_clock(a))
    return reach


def _typed(linker: Linker, fresh: list[Node]) -> list[Node] | None:
    """Type and number the new nodes in order, and say what they certainly hold; None
    if one is a state element or an input (the full link places those)."""
    if any(n.kind in ("state", "input") for n in fresh):
        return None
    for n in fresh:
        linker.typecheck(n)
        n.order = linker.next_order
        linker.next_order += 1
    certain.infer(fresh)
    return fresh


def _new_clock(n: Node) -> bool:
    """A clock (`time`, `dt`, `cycle`) the program reads for the first time: belongs to
    no definition (see Linker.resolve), but is one more node of the network."""
    return n.kind == "clock" and n.order < 0


def _facts(n: Node) -> tuple:
    info = _info(n)
    return tuple(getattr(info, s, None) for s in type(info).__slots__)


def _same_facts(old: Node, new: Node) -> bool:
    """Whether readers of `old` would be generated the same when reading `new`: the
    same facts on the node, and the same facts the generator gives its readers."""
    if holds_floats(old) != holds_floats(new) or _facts(old) != _facts(new):
        return False
    return all(
        getattr(old, s, None) == getattr(new, s, None) for s in Node.__slots__ if s not in STRUCTURE
    )

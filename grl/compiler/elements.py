"""Incremental redefinition of state-machine elements (actions, plans): the one that
changed is relinked here (its code is then regenerated and its group function compiled
again by regroup.py); every other element, signal and line stays as it is.

A redefined element has the shape of the old one (its family says so: `Linked.redefine`
compiles it against the others and checks calls and recursion as the full link does):
each of its registers (`Linked.registers_of`: trigger, arguments, its own state) is
given the old one's node, so every reader and slot stays, and a register whose key
changed (a plan's state: keyed by its version, so that a redefined plan restarts, SPEC
§4) keeps its slot under the new key, which the runtime then starts from its initial
value as it does after a full relink. What the new code reads is linked like a
definition: its new nodes are computed in the parts of its code that read them
(parts.py), and what it reads of the rest must be computed every cycle whoever reads
it (a named signal, an input, a constant, a clock, a state element), so that no other
node moves. Whenever that is not certain this raises Fallback (change.py) with the
reason, and the caller does the full link; an error is the full link's to report.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from grl.signals.machine import Linked, Linking, MachineGroup, StateMachine, machine_of
from grl.signals.signal import StateElement
from grl.signals.table import SignalTable
from grl.source import Span

from .change import Change, Fallback, Redefined, typed
from .network import GroupNode, Network, Node, in_order
from .owners import Linker
from .typecheck import LinkTyping


def relink(linker: Linker, table: SignalTable, net: Network, names: list[str], ch: Change) -> None:
    """Relink the elements `names` (redefined, all of one family) into `net`; a Fallback
    if the full link must. In steps: the family with the new elements; their registers
    given the old ones' nodes; what their code reads resolved; the new nodes typed and
    the elements checked; their bodies."""
    old, new = _family(table, net, names)
    restore = _Restore(linker, names)
    ch.undo.append(restore.undo)
    done = [_registers(linker, table, old, new, name, restore) for name in names]
    linker.context, linker.resolving, linker.pending = [("program", None)], [], []
    try:
        roots = {r.name: _reads(linker, table, new, r, restore) for r in done}
    finally:
        ch.made.extend(n for r in done for n in linker.owned[r.name] if n.order == -1)
    typing = LinkTyping(linker)
    for r in done:
        new.type_registers_of(r.name, typing)
    for n, v in restore.values:  # a let variable of another type: its slot's initial value
        if not _same(n.value, v):
            raise Fallback(f"the register {n.label}'s initial value changed type")
    heads = [n for x in roots.values() for n in x]
    fresh = typed(linker, in_order(heads, lambda n: n.order == -1))
    for r in done:
        new.check_of(r.name, typing)
    _bodies(linker, table, net, done, roots, fresh, restore.owned)
    _remove(net.nodes, [n for r in done for n in r.removed])
    net.nodes += fresh
    net.machines = [new]
    ch.elements = done


class _Restore:
    """What relinking the elements changes in the linker and in kept nodes, to undo: the
    memo entries it maps, the keys, values and spans of the nodes it reuses, what each
    element owned and which definitions were shared."""

    def __init__(self, linker: Linker, names: list[str]) -> None:
        self.linker = linker
        self.shared = set(linker.shared)
        self.owned = {name: linker.owned.get(name, []) for name in names}
        self.mapped: list[int] = []
        self.keys: list[tuple[Node, tuple | None]] = []
        self.values: list[tuple[Node, object]] = []
        self.spans: list[tuple[Node, Span | None]] = []

    def undo(self) -> None:
        for node, span in self.spans:
            node.span = span
        for i in self.mapped:
            self.linker.memo.pop(i, None)
        for node, key in self.keys:
            node.key = key
        for node, value in self.values:
            node.value = value
        self.linker.owned.update(self.owned)
        self.linker.shared = self.shared


def _registers(
    linker: Linker, table: SignalTable, old: Linked, new: Linked, name: str, restore: _Restore
) -> Redefined:
    """Element `name` with its new registers given the old ones' nodes (`_pair`),
    located as the full link locates them; it owns nothing yet."""
    news = new.registers_of(name)
    regs = _pair(name, old.registers_of(name), news, linker, restore.mapped, restore.keys)
    restore.values += [(n, n.value) for n in regs]
    restore.spans += [(n, n.span) for n in regs]
    for reg, n in zip(news, regs):
        if reg.span is None:
            reg.span = table.cells[name].defined_at
        n.span = reg.span
    linker.owned[name] = []
    return Redefined(name, old, regs)


def _reads(
    linker: Linker, table: SignalTable, new: Linked, r: Redefined, restore: _Restore
) -> list[Node]:
    """What the new code of `r` reads, resolved (the nodes it reads); its behavior kept
    as it was (`_same_behavior`) and its old nodes, but the registers and those kept."""
    kept = _same_behavior(linker, table, r)
    restore.spans += [(n, n.span) for n, _ in r.respan]
    for n, span in r.respan:  # where the full link would say they are
        n.span = span
    reg_ids = {id(n) for n in r.registers}
    r.old_nodes = [n for n in restore.owned[r.name] if id(n) not in reg_ids and id(n) not in kept]
    out: list[Node] = []
    for sig, who in new.reads_of(r.name):
        linker.context.append(who)
        try:
            node = linker.resolve(sig)
        finally:
            linker.context.pop()
        if isinstance(node, GroupNode):  # the full link says what is wrong
            raise Fallback(f"{r.name} reads a group as a value")
        out.append(node)
        linker.resolve_pending()
    return out


def _family(table: SignalTable, net: Network, names: list[str]) -> tuple[Linked, Linked]:
    """The family of elements, old and with the redefined `names` (its `redefine`
    checks them against the others as the full link does); else a Fallback."""
    if len(net.machines) != 1:
        raise Fallback(f"the program has {len(net.machines)} families of elements")
    old = net.machines[0]
    known = set(old.names())
    news: dict[str, StateMachine] = {}
    for name in names:
        cell = table.cells[name]
        if name not in known:
            raise Fallback(f"{name} is a new action or plan")
        if cell.role != net.roles.get(name):
            raise Fallback(f"{name} changed its role")
        m = machine_of(cell.definition)
        assert m is not None  # an element of the family, redefined as one (its role)
        news[name] = m
    new = old.redefine(news, Linking(table, news, table.changed()))
    if new is None:
        # another kind or other parameters, or what the family's link checks anew
        raise Fallback(f"{' and '.join(names)}: the family of elements must be linked anew")
    return old, new


def _bodies(
    linker: Linker,
    table: SignalTable,
    net: Network,
    done: list[Redefined],
    roots: dict[str, list[Node]],
    fresh: list[Node],
    saved_owned: dict[str, list[Node]],
) -> None:
    """Each redefined element's body (the nodes its code computes, each after what it
    reads), its old nodes nothing reads any more, and what it owns now; a Fallback if
    another definition reads its old code or two of them read one new node."""
    owned = linker.owned
    made = {id(n) for n in fresh}
    taken: set[int] = set()
    for r in done:
        old_ids = {id(n) for n in r.old_nodes}
        r.body = in_order(roots[r.name], _among(made | old_ids))
        taken.update(id(n) for n in r.body)
        reached = {id(n) for n in r.body}
        r.removed = [n for n in r.old_nodes if id(n) not in reached]
        if any(id(n) in linker.crossed for n in r.old_nodes):
            raise Fallback(f"another definition reads a node of {r.name}'s old code")
        regs = {id(n) for n in r.registers}
        kept = [n for n in saved_owned[r.name] if id(n) not in old_ids and id(n) not in regs]
        owned[r.name] = [*r.registers, *kept, *(n for n in r.body if n.kind != "clock")]
        net.spans[r.name] = table.cells[r.name].defined_at
    if len(taken & made) != len(made) or len(taken) != sum(len(r.body) for r in done):
        raise Fallback("two redefined elements read one node (a shared Scheme value)")


def _among(ids: set[int]) -> Callable[[Node], bool]:
    return lambda n: id(n) in ids


def _remove(nodes: list[Node], gone: list[Node]) -> None:
    """Take `gone` out of `nodes` (an element's nodes are mostly together: each is
    looked for after the one before, then from the start)."""
    at = 0
    for n in sorted(gone, key=lambda n: n.order):
        try:
            at = nodes.index(n, at)
        except ValueError:
            at = nodes.index(n)  # (nodes compare by identity)
        del nodes[at]


def _pair(
    name: str,
    olds: list[StateElement],
    news: list[StateElement],
    linker: Linker,
    mapped: list[int],
    keys: list[tuple[Node, tuple | None]],
) -> list[Node]:
    """The old registers' nodes of element `name`, each now also the node of the new
    register in its place; a Fallback if they do not pair (number, kind, initial value)."""
    if len(olds) != len(news):
        raise Fallback(f"{name} has {len(news)} registers, not {len(olds)}")
    memo = linker.memo
    out: list[Node] = []
    for o, n in zip(olds, news):
        node = memo.get(id(o))
        if not (isinstance(o, StateElement) and isinstance(n, StateElement)):
            raise Fallback(f"a register of {name} is not a state element")
        if not isinstance(node, Node) or node.kind != "state" or node.op != "register" or o is n:
            raise Fallback(f"a register of {name} was not linked as one")
        if n.state_kind != "register" or id(n) in memo:
            raise Fallback(f"a register of {name} is now another kind of state element")
        if not _same(o.init, n.init):
            raise Fallback(f"a register of {name} has another initial value")
        if any(node is x for x in out):
            raise Fallback(f"two registers of {name} are one node")
        memo[id(n)] = node
        linker.keep.append(n)  # its id stays its own while the memo names it
        mapped.append(id(n))
        if n.key != node.key:
            keys.append((node, node.key))
            node.key = n.key
        out.append(node)
    return out


def _same(a: object, b: object) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray)
            and isinstance(b, np.ndarray)
            and type(a) is type(b)
            and a.dtype == b.dtype
            and np.array_equal(a, b, a.dtype.kind == "f")
        )
    return type(a) is type(b) and a == b


def _same_behavior(linker: Linker, table: SignalTable, r: Redefined) -> set[int]:
    """The cell of an element that is also a signal (an action's behavior: its
    activation and motor vector) resolves as before, to the same nodes: their ids (the
    old ones kept), or a Fallback."""
    cell = table.cells[r.name]
    root = linker.memo.get(id(cell))
    d = cell.definition
    if not isinstance(d, MachineGroup):  # a plan: its cell is its trigger, a register kept
        if any(root is x for x in r.registers):
            return set()
        raise Fallback(f"{r.name}'s cell is not its trigger")
    if not isinstance(root, GroupNode) or len(root.parts) != len(d.inputs):
        raise Fallback(f"{r.name}'s behavior has other parts")
    kept: set[int] = set()
    for part, sig in zip(root.parts, d.inputs):
        linker.context.append((r.name, cell.defined_at))
        linker.recent = []
        try:
            got = linker.resolve(sig)
        finally:
            linker.context.pop()
        pairs: dict[int, tuple[Node, Node]] = {}
        if not _same_tree(got, part, pairs):
            raise Fallback(f"{r.name}'s behavior (its motor vector) changed")
        for key in linker.recent:  # their signals read the old nodes
            hit = linker.memo.get(key)
            if hit is not None and id(hit) in pairs:
                linker.memo[key] = pairs[id(hit)][1]
        for new, old in pairs.values():
            new.order = -2  # never part of the network
            kept.add(id(old))
            if new.span != old.span:
                r.respan.append((old, new.span))
        if isinstance(part, Node) and part.kind != "state":
            kept.add(id(part))
    return kept


def _same_tree(new: object, old: object, pairs: dict) -> bool:
    """Whether `new` (just linked) computes what `old` does, node for node; `pairs`:
    id(new node) → (new, old) of the nodes made anew."""
    if new is old:
        return True
    if not (isinstance(new, Node) and isinstance(old, Node)) or new.order != -1:
        return False
    if (new.kind, new.op, new.fn, len(new.args)) != (old.kind, old.op, old.fn, len(old.args)):
        return False
    if new.kind in ("state", "input", "clock") or not _same(new.value, old.value):
        return False
    pairs[id(new)] = (new, old)
    return all(_same_tree(a, b, pairs) for a, b in zip(new.args, old.args))

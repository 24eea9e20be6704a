"""Incremental redefinition of state-machine elements (actions, plans): the one that
changed is relinked, its code regenerated and its group function (assemble.py)
compiled again; every other element, signal and line stays as it is.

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
node moves. Whenever that is not certain this says so and the caller does the full
link: an element new or gone, another kind or other parameters, registers that differ
in number, initial value or type, a register of its own that starts or stops being
loaded every cycle (read in more than one state), a node of the new code computed
every cycle (an action's trigger-when), a new state element, an action whose motor
vector changed, a
read of another definition's unnamed node, a plan that starts to collect writes in
`__w`, any error (the full link reports it with its usual message).
"""

from __future__ import annotations

import numpy as np

from grl.signals.machine import Linking, MachineGroup, machine_of
from grl.signals.signal import StateElement

from . import folding, incremental, parts, rebuild
from .assemble import Group, Line
from .generate import StateSlot, _node_code, element_code
from .network import UNFOLDABLE, GroupNode, Network, Node, flatten, in_order
from .typecheck import LinkTyping

EVERY = parts.EVERY


class Redefined:
    """What `relink` did to one element, for regenerate."""

    def __init__(self, name: str, old: object, registers: list[Node]) -> None:
        self.name = name
        self.old = old  # the Linked it was an element of
        self.registers = registers  # its registers' nodes (the old ones, kept)
        self.body: list[Node] = []  # the nodes its code computes (new, or its old ones)
        self.removed: list[Node] = []  # the old ones nothing reads any more
        self.old_nodes: list[Node] = []  # the old nodes of its code (what it owned)
        self.respan: list[Node] = []  # kept nodes of its behavior, now at the new form


def relink(linker, table, net: Network, names: list[str], ch) -> bool:
    """Relink the elements `names` (redefined, all of one family) into `net`."""
    if len(net.machines) != 1:
        return False
    old = net.machines[0]
    known = set(old.names())
    news = {}
    for name in names:
        cell = table.cells[name]
        if name not in known or cell.role != net.roles.get(name):
            return False
        news[name] = machine_of(cell.definition)
    new = old.redefine(news, Linking(table, news, table.changed()))
    if new is None:
        return False
    memo, owned = linker.memo, linker.owned
    shared = set(linker.shared)
    saved_owned = {name: owned.get(name, []) for name in names}
    mapped: list[int] = []
    keys: list[tuple[Node, tuple]] = []
    values: list[tuple[Node, object]] = []
    spans: list[tuple[Node, object]] = []

    def undo() -> None:
        for node, span in spans:
            node.span = span
        for i in mapped:
            memo.pop(i, None)
        for node, key in keys:
            node.key = key
        for node, value in values:
            node.value = value
        owned.update(saved_owned)
        linker.shared = shared

    ch.undo.append(undo)
    done = []
    for name in names:
        regs = _pair(old.registers_of(name), new.registers_of(name), linker, mapped, keys)
        if regs is None:
            return False
        values += [(n, n.value) for n in regs]
        spans += [(n, n.span) for n in regs]
        for reg, n in zip(new.registers_of(name), regs):  # located as the full link does
            if reg.span is None:
                reg.span = table.cells[name].defined_at
            n.span = reg.span
        done.append(Redefined(name, old, regs))
        owned[name] = []
    linker.context, linker.resolving, linker.pending = [("program", None)], [], []
    roots: dict[str, list[Node]] = {}
    try:
        for r in done:
            kept = _same_behavior(linker, table, r)
            if kept is None:
                return False
            spans += [(n, n.span) for n, _ in r.respan]
            for n, span in r.respan:  # where the full link would say they are
                n.span = span
            r.respan = [n for n, _ in r.respan]
            regs = {id(n) for n in r.registers}
            r.old_nodes = [
                n for n in saved_owned[r.name] if id(n) not in regs and id(n) not in kept
            ]
            roots[r.name] = []
            for sig, who in new.reads_of(r.name):
                linker.context.append(who)
                try:
                    node = linker.resolve(sig)
                finally:
                    linker.context.pop()
                if isinstance(node, GroupNode):
                    return False  # the full link says what is wrong
                roots[r.name].append(node)
                linker.resolve_pending()
    finally:
        ch.made.extend(n for r in done for n in owned[r.name] if n.order == -1)
    typing = LinkTyping(linker)
    for r in done:
        new.type_registers_of(r.name, typing)
    if any(not _same(n.value, v) for n, v in values):
        return False  # a let variable of another type: its slot's initial value changes
    heads = [n for x in roots.values() for n in x]
    fresh = incremental._typed(linker, in_order(heads, lambda n: n.order == -1))
    if fresh is None:
        return False
    for r in done:
        new.check_of(r.name, typing)
    made = {id(n) for n in fresh}
    taken: set[int] = set()
    for r in done:
        old_ids = {id(n) for n in r.old_nodes}
        r.body = in_order(roots[r.name], lambda n, ids=made | old_ids: id(n) in ids)
        taken.update(id(n) for n in r.body)
        reached = {id(n) for n in r.body}
        r.removed = [n for n in r.old_nodes if id(n) not in reached]
        if any(id(n) in linker.crossed for n in r.old_nodes):
            return False  # another definition reads a node of its old code
        regs = {id(n) for n in r.registers}
        kept = [n for n in saved_owned[r.name] if id(n) not in old_ids and id(n) not in regs]
        owned[r.name] = [*r.registers, *kept, *(n for n in r.body if n.kind != "clock")]
        net.spans[r.name] = table.cells[r.name].defined_at
    if len(taken & made) != len(made) or len(taken) != sum(len(r.body) for r in done):
        return False  # a node two of them read (a shared value): the full link
    _remove(net.nodes, [n for r in done for n in r.removed])
    net.nodes += fresh
    net.machines = [new]
    ch.elements = done
    return True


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


def _pair(olds: list, news: list, linker, mapped: list, keys: list) -> list[Node] | None:
    """The old registers' nodes, each now also the node of the new register in its
    place; None if they do not pair (number, kind, initial value)."""
    if len(olds) != len(news):
        return None
    memo = linker.memo
    out = []
    for o, n in zip(olds, news):
        node = memo.get(id(o))
        if not (isinstance(o, StateElement) and isinstance(n, StateElement)):
            return None
        if node is None or node.kind != "state" or node.op != "register" or o is n:
            return None
        if n.state_kind != "register" or not _same(o.init, n.init) or id(n) in memo:
            return None
        if any(node is x for x in out):
            return None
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
            type(a) is type(b) and a.dtype == b.dtype and np.array_equal(a, b, a.dtype.kind == "f")
        )
    return type(a) is type(b) and a == b


def _same_behavior(linker, table, r: Redefined) -> set[int] | None:
    """The cell of an element that is also a signal (an action's behavior: its
    activation and motor vector) resolves as before, to the same nodes: their ids (the
    old ones kept), or None."""
    cell = table.cells[r.name]
    root = linker.memo.get(id(cell))
    d = cell.definition
    if not isinstance(d, MachineGroup):  # a plan: its cell is its trigger, a register kept
        return set() if any(root is x for x in r.registers) else None
    if not isinstance(root, GroupNode) or len(root.parts) != len(d.inputs):
        return None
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
            return None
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


# --- generation -----------------------------------------------------------------------


def regenerate(a, net: Network, change, dirty: set[int], dirty_groups: set[int]) -> list[int]:
    """The redefined elements' code into their groups (raises incremental._Fallback);
    the slots whose keys changed."""
    if not a.chunked or not a.groups:
        raise incremental._Fallback
    linked = net.machines[0]
    if a.root_ids is None:  # (kept while the cells are the same nodes: incremental.py)
        a.root_ids = frozenset(id(n) for n in flatten(net.cells.values()))
    roots = a.root_ids
    if a.uses is None:
        a.uses = set().union(*(b.uses for b in a.blocks))
    uses = a.uses
    blocks = list(a.blocks)
    slots = a.state["slots"]
    renewed: list[int] = []
    for r in change.elements:
        placed = _placement(a, net, linked, r, roots)
        local: dict[object, list] = {}
        mini = Network()
        mini.nodes = r.body
        mini.extra_roots = [net.node_of(sig) for sig, _ in linked.reads_of(r.name)]
        folds = folding.folds(mini)
        for n in r.body:
            text = _node_code(n, a.code, a.ns, rebuild._no_slot, a.state["state_slot"], folds)
            if text is not None:
                local.setdefault(placed[id(n)], []).append(Line(text, n, n.label))
        key = (0, r.name)
        k = a.group_of.get(key)
        if k is None:
            raise incremental._Fallback
        ss = a.state["state_slot"]
        lines = element_code(net, linked, key, a.code, ss, a.ns, placed, local)
        if local or not lines:
            raise incremental._Fallback
        block = lines[0].block
        block.lines = lines
        if not block.uses <= uses:
            raise incremental._Fallback  # `__w` where there was none: the step function
        old = a.groups[k]
        g = Group([block if b.key == key else b for b in old.blocks])
        g.own, g.aliases, g.exports = old.own, old.aliases, old.exports
        _imports(a, g, dirty)
        a.groups[k] = g
        dirty_groups.add(k)
        was = next(b for b in old.blocks if b.key == key)
        blocks[blocks.index(was)] = block  # (blocks compare by identity)
        for node in r.registers:  # a register whose key changed: its slot's key too
            j = ss[id(node)]
            s = slots[j]
            if s.key[0] != node.key:
                if slots is a.state["slots"]:
                    slots, keys = list(slots), set(_keys(a))
                renamed = (node.key, *s.key[1:])
                if renamed in keys:
                    raise incremental._Fallback  # a key the program has: the runtime's rule
                keys.discard(s.key)
                keys.add(renamed)
                slots[j] = StateSlot(renamed, s.init, s.label, s.certain)
                renewed.append(j)
    a.blocks = blocks
    _respan(a, net, change, dirty, dirty_groups)
    if slots is not a.state["slots"]:
        a.state = {**a.state, "slots": slots, "keys": keys}
    return renewed


def _respan(a, net: Network, change, dirty: set[int], dirty_groups: set[int]) -> None:
    """The lines whose comment says where a redefined element is: its behavior's kept
    nodes (an action's motor vector, in a chunk) and the aliases of its cell (in a group
    or the step function), at the new form, as the full generation writes them."""
    for r in change.elements:
        for n in r.respan:
            k = a.where.get(id(n))
            if k is None or k < 0:
                continue
            rebuild._own(a, k, dirty)
            c = a.chunks[k]
            c.lines = [_moved(x, x.span if x.node is not n else n.span) for x in c.lines]
    loads = {}  # a register's load line, at its new place
    for r in change.elements:
        for n in r.registers:
            line = a.loads.get(a.code.get(id(n)))
            if line is not None and line.node is n and line.span != n.span:
                loads[id(line)] = _moved(line, n.span)
    if loads:
        a.loads = {x: loads.get(id(line), line) for x, line in a.loads.items()}
        if any(id(line) in loads for line in a.tail_loads):  # (the step function's text)
            a.tail_loads = [loads.get(id(line), line) for line in a.tail_loads]
        for k, g in enumerate(a.groups):
            if any(id(line) in loads for line in g.own):
                g = _owned(a, k, dirty_groups)
                g.own = [loads.get(id(line), line) for line in g.own]
    spans = {r.name: net.spans.get(r.name) or False for r in change.elements}

    def span_of(line: Line) -> object:
        name = (line.label or "").split(".")[0]
        return spans.get(name, line.span) if name in spans else line.span

    # the aliases of a cell's registers are where their loads are
    places = {a.load_owner.get(a.code.get(id(n)), -1) for r in change.elements for n in r.registers}
    for k in sorted(places - {-1}):
        if any(span_of(x) != x.span for x in a.groups[k].aliases):
            g = _owned(a, k, dirty_groups)
            g.aliases = [_moved(x, span_of(x)) for x in g.aliases]
    if -1 in places and any(span_of(x) != x.span for x in a.tail if not x.raw):
        a.tail = [x if x.raw else _moved(x, span_of(x)) for x in a.tail]


def _owned(a, k: int, dirty_groups: set[int]) -> Group:
    """Group k of the new assembly, copied before its first change (its lists are the
    old group's: each change makes a new list)."""
    if k not in dirty_groups:
        old = a.groups[k]
        g = a.groups[k] = Group(old.blocks)
        g.own, g.aliases, g.exports, g.imports = old.own, old.aliases, old.exports, old.imports
        dirty_groups.add(k)
    return a.groups[k]


def _moved(line: Line, span: object) -> Line:
    if span == line.span:
        return line
    return Line(line.code, line.node, line.label, span=span, indent=line.indent)


def _keys(a) -> set:
    """The keys of the program's slots (kept with them once made)."""
    keys = a.state.get("keys")
    if keys is None:
        keys = a.state["keys"] = {s.key for s in a.state["slots"]}
    return keys


def _imports(a, g: Group, dirty: set[int]) -> None:
    """What the group's lines read: their own locals, a load, or a chunk's local (the
    group imports it, the chunk returns it)."""
    defined = set()
    lines = g.lines()
    for line in lines:
        head = line.code.strip().split(" = ", 1)
        if len(head) == 2 and head[0].startswith("s") and head[0][1:].isdigit():
            defined.add(head[0])
    own = {line.local for line in g.own}
    g.imports = {}
    for line in lines:
        for x in line.read():
            if x in defined or x in own or x in a.loads or x in g.imports:
                continue
            j = a.home.get(x)
            if j is None:
                raise incremental._Fallback  # a local of the step function: not here
            if x not in a.chunks[j].exports:
                rebuild._own(a, j, dirty)
                a.chunks[j].exports.append(x)
            g.imports[x] = (j, a.chunks[j].exports.index(x))


def _placement(a, net: Network, linked, r: Redefined, roots: set[int]) -> dict[int, object]:
    """Where the new code's nodes are computed (its parts), its registers read: the same
    as a full generation would place them, or _Fallback."""
    new_readers, seen = _readers(net, linked.placed_reads_of(r.name), r.body)
    old_readers, seen_old = _readers(net, r.old.placed_reads_of(r.name), _ordered(r.old_nodes))
    seen.update(seen_old)
    body = {id(n) for n in r.body}
    regs = {id(n): n for n in r.registers}
    old_ids = {id(n) for n in r.old_nodes}
    placed: dict[int, object] = {}
    for n in r.body:
        if n.kind in ("const", "clock"):
            continue
        here = _part(new_readers.get(id(n), set()))
        if n.kind != "op" or n.op in UNFOLDABLE or here is EVERY or here is parts.UNREAD:
            raise incremental._Fallback  # computed every cycle: a line of a chunk
        placed[id(n)] = here
    for n in r.old_nodes:
        if n.kind not in ("const", "clock") and a.where.get(id(n)) is not None:
            raise incremental._Fallback  # the old code's node had a line at the top
    for readers, nodes in ((new_readers, body), (old_readers, old_ids)):
        for i in readers:
            if i not in nodes and i not in regs and not _pinned(seen[i], roots):
                raise incremental._Fallback  # another definition's node that may move
    for i, node in regs.items():
        # loaded at the top (read every cycle), or read where it is used (`__st[j]`);
        # only signals read an element's own registers besides its code (an action's
        # motor vector, kept), and they read them every cycle
        top = a.code.get(id(node)) == f"s{node.order}"
        old_here = _part(old_readers.get(i, set()))
        new_here = _part(new_readers.get(i, set()))
        if top and old_here is EVERY and new_here is not EVERY:
            raise incremental._Fallback  # whether a signal reads it too is not known
        if not top and new_here is EVERY:
            raise incremental._Fallback  # read every cycle now: a load of its own
        if not top:
            placed[i] = new_here
    return placed


def _readers(net: Network, reads: list, nodes: list[Node]) -> tuple[dict, dict]:
    """id(node) → the parts reading it, from the element's reads and `nodes` (its own,
    each after what it reads); and id(node) → node."""
    out: dict[int, set] = {}
    seen: dict[int, Node] = {}
    for sig, part in reads:
        n = net.node_of(sig)
        seen[id(n)] = n
        out.setdefault(id(n), set()).add(part)
    for n in reversed(nodes):
        here = _part(out.get(id(n), set()))
        for x in n.args:
            seen[id(x)] = x
            out.setdefault(id(x), set()).add(here)
    return out, seen


def _part(readers: set) -> object:
    """parts.py's rule: a node one part alone reads is computed there."""
    if len(readers) == 1 and EVERY not in readers:
        return next(iter(readers))
    return EVERY if readers else parts.UNREAD


def _pinned(n: Node, roots: set[int]) -> bool:
    """Computed every cycle whoever reads it (parts.py)."""
    if n.kind in ("const", "clock", "input") or id(n) in roots:
        return True
    return (n.kind == "state" and n.op != "register") or (n.kind == "op" and n.op in UNFOLDABLE)


def _ordered(nodes: list[Node]) -> list[Node]:
    return sorted(nodes, key=lambda n: n.order)

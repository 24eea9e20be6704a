"""Regeneration of redefined elements (actions, plans) after their relink (elements.py):
each one's code written anew into its block, and its group function (assemble.py)
compiled again; every other line stays as it is. Whenever the result might differ from
a full generation this raises Fallback (change.py) and the caller generates in full.
"""

from __future__ import annotations

from grl.signals.machine import Linked

from . import folding, parts
from .assemble import own_chunk
from .assembly import Assembly, Block, Group, Line
from .change import Change, Fallback, Redefined, no_slot
from .generate import element_code, node_code
from .layout import StateLayout, StateSlot
from .network import UNFOLDABLE, Network, Node, flatten, scalar

EVERY = parts.EVERY


def regenerate(
    a: Assembly, net: Network, change: Change, dirty: set[int], dirty_groups: set[int]
) -> list[int]:
    """The redefined elements' code into their groups (raises Fallback);
    the slots whose keys changed."""
    if not a.chunking.chunked or not a.grouping.groups:
        raise Fallback("the elements' code is one function (a short program): no group of its own")
    linked = net.machines[0]
    if a.root_ids is None:  # (kept while the cells are the same nodes: incremental.py)
        a.root_ids = frozenset(id(n) for n in flatten(net.cells.values()))
    if a.grouping.uses is None:
        a.grouping.uses = set().union(*(b.uses for b in a.grouping.blocks))
    blocks = list(a.grouping.blocks)
    renaming = _Renaming(a)
    for r in change.elements:
        k, block = _block(a, net, linked, r, a.root_ids, a.grouping.uses)
        was = _regroup(a, k, block, dirty, dirty_groups)
        blocks[blocks.index(was)] = block  # (blocks compare by identity)
        renaming.rename(r)
    a.grouping.blocks = blocks
    _respan(a, net, change, dirty, dirty_groups)
    a.layout = renaming.layout()
    return renaming.renewed


def _block(
    a: Assembly,
    net: Network,
    linked: Linked,
    r: Redefined,
    roots: frozenset[int],
    uses: set[str],
) -> tuple[int, Block]:
    """The new code of element `r` (its Block), placed as the full generation places
    it, and its group; a Fallback if it is not that group's alone to change."""
    placed = _placement(a, net, linked, r, roots)
    local: dict[object, list] = {}
    mini = Network()
    mini.nodes = r.body
    mini.extra_roots = [scalar(net.node_of(sig)) for sig, _ in linked.reads_of(r.name)]
    folds = folding.folds(mini)
    for n in r.body:
        text = node_code(n, a.code, a.ns, no_slot, a.layout.state_slot, folds)
        if text is not None:
            local.setdefault(placed[id(n)], []).append(Line(text, n, n.label))
    key = (0, r.name)
    k = a.grouping.group_of.get(key)
    if k is None:
        raise Fallback(f"{r.name} has no group function of its own")
    lines = element_code(net, linked, key, a.code, a.layout.state_slot, a.ns, placed, local)
    if local or not lines:
        raise Fallback(f"{r.name}'s code left a line unplaced")
    block = lines[0].block
    assert block is not None  # element_code puts its lines in one
    block.lines = lines
    if not block.uses <= uses:
        # `__w` where there was none: the step function's text changes
        raise Fallback(f"{r.name} now collects writes (__w) where the program did not")
    return k, block


def _regroup(a: Assembly, k: int, block: Block, dirty: set[int], dirty_groups: set[int]) -> Block:
    """Group `k` anew with `block` in place of the old block of its key (what it imports
    found again); the old block."""
    old = a.grouping.groups[k]
    g = Group([block if b.key == block.key else b for b in old.blocks])
    g.own, g.aliases, g.exports = old.own, old.aliases, old.exports
    _imports(a, g, dirty)
    a.grouping.groups[k] = g
    dirty_groups.add(k)
    return next(b for b in old.blocks if b.key == block.key)


class _Renaming:
    """The slots of registers whose keys a redefinition changed (a redefined plan's
    state), renamed: a new list of slots once one is (`renewed`: their indices)."""

    def __init__(self, a: Assembly) -> None:
        self.before = a.layout
        self.slots = a.layout.slots
        self.keys: set[tuple] = set()
        self.renewed: list[int] = []

    def rename(self, r: Redefined) -> None:
        for node in r.registers:  # a register whose key changed: its slot's key too
            j = self.before.state_slot[id(node)]
            s = self.slots[j]
            if s.key[0] == node.key:
                continue
            if self.slots is self.before.slots:
                self.slots, self.keys = list(self.slots), set(self.before.keys())
            renamed = (node.key, *s.key[1:])
            if renamed in self.keys:
                # a key the program has: the runtime's rule for a key twice
                raise Fallback(f"{r.name}'s new state key is one the program has")
            self.keys.discard(s.key)
            self.keys.add(renamed)
            self.slots[j] = StateSlot(renamed, s.init, s.label, s.certain)
            self.renewed.append(j)

    def layout(self) -> StateLayout:
        """The layout after the renaming (the one before if nothing was renamed)."""
        if self.slots is self.before.slots:
            return self.before
        return self.before.renamed(self.slots, self.keys)


def _respan(
    a: Assembly, net: Network, change: Change, dirty: set[int], dirty_groups: set[int]
) -> None:
    """The lines whose comment says where a redefined element is: its behavior's kept
    nodes (an action's motor vector, in a chunk) and the aliases of its cell (in a group
    or the step function), at the new form, as the full generation writes them."""
    for r in change.elements:
        for n, _ in r.respan:
            k = a.chunking.where.get(id(n))
            if k is None or k < 0:
                continue
            own_chunk(a.chunking, k, dirty)
            c = a.chunking.chunks[k]
            c.lines = [_moved(x, x.span if x.node is not n else n.span) for x in c.lines]
    loads = {}  # a register's load line, at its new place
    for r in change.elements:
        for n in r.registers:
            line = a.chunking.loads.get(a.code.get(id(n), ""))
            if line is not None and line.node is n and line.span != n.span:
                loads[id(line)] = _moved(line, n.span)
    if loads:
        a.chunking.loads = {x: loads.get(id(line), line) for x, line in a.chunking.loads.items()}
        if any(id(line) in loads for line in a.chunking.tail_loads):  # (the step function's text)
            a.chunking.tail_loads = [loads.get(id(line), line) for line in a.chunking.tail_loads]
        for k, g in enumerate(a.grouping.groups):
            if any(id(line) in loads for line in g.own):
                g = _owned(a, k, dirty_groups)
                g.own = [loads.get(id(line), line) for line in g.own]
    spans = {r.name: net.spans.get(r.name) or False for r in change.elements}

    def span_of(line: Line) -> object:
        name = (line.label or "").split(".")[0]
        return spans.get(name, line.span) if name in spans else line.span

    # the aliases of a cell's registers are where their loads are
    places = {
        a.grouping.load_owner.get(a.code.get(id(n), ""), -1)
        for r in change.elements
        for n in r.registers
    }
    for k in sorted(places - {-1}):
        if any(span_of(x) != x.span for x in a.grouping.groups[k].aliases):
            g = _owned(a, k, dirty_groups)
            g.aliases = [_moved(x, span_of(x)) for x in g.aliases]
    if -1 in places and any(span_of(x) != x.span for x in a.tail if not x.raw):
        a.tail = [x if x.raw else _moved(x, span_of(x)) for x in a.tail]


def _owned(a: Assembly, k: int, dirty_groups: set[int]) -> Group:
    """Group k of the new assembly, copied before its first change (its lists are the
    old group's: each change makes a new list)."""
    if k not in dirty_groups:
        old = a.grouping.groups[k]
        g = a.grouping.groups[k] = Group(old.blocks)
        g.own, g.aliases, g.exports, g.imports = old.own, old.aliases, old.exports, old.imports
        dirty_groups.add(k)
    return a.grouping.groups[k]


def _moved(line: Line, span: object) -> Line:
    if span == line.span:
        return line
    return Line(line.code, line.node, line.label, span=span, indent=line.indent)


def _imports(a: Assembly, g: Group, dirty: set[int]) -> None:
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
            if x in defined or x in own or x in a.chunking.loads or x in g.imports:
                continue
            j = a.chunking.home.get(x)
            if j is None:
                raise Fallback(f"a group reads {x}, a local of the step function")
            if x not in a.chunking.chunks[j].exports:
                own_chunk(a.chunking, j, dirty)
                a.chunking.chunks[j].exports.append(x)
            g.imports[x] = (j, a.chunking.chunks[j].exports.index(x))


def _placement(
    a: Assembly, net: Network, linked: Linked, r: Redefined, roots: frozenset[int]
) -> dict[int, object]:
    """Where the new code's nodes are computed (its parts), its registers read: the same
    as a full generation would place them, or Fallback."""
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
            # computed every cycle: a line of a chunk
            raise Fallback(f"{r.name}'s new code computes {n.label} every cycle")
        placed[id(n)] = here
    for n in r.old_nodes:
        if n.kind not in ("const", "clock") and a.chunking.where.get(id(n)) is not None:
            raise Fallback(f"{r.name}'s old code computed {n.label} every cycle")
    for readers, nodes in ((new_readers, body), (old_readers, old_ids)):
        for i in readers:
            if i not in nodes and i not in regs and not _pinned(seen[i], roots):
                raise Fallback(
                    f"{r.name} reads {seen[i].label}, another definition's node that may move"
                )
    for i, node in regs.items():
        # loaded at the top (read every cycle), or read where it is used (`__st[j]`);
        # only signals read an element's own registers besides its code (an action's
        # motor vector, kept), and they read them every cycle
        top = a.code.get(id(node)) == f"s{node.order}"
        old_here = _part(old_readers.get(i, set()))
        new_here = _part(new_readers.get(i, set()))
        if top and old_here is EVERY and new_here is not EVERY:
            # whether a signal reads it too is not known
            raise Fallback(f"{r.name}'s register {node.label} stops being read every cycle")
        if not top and new_here is EVERY:
            # read every cycle now: a load of its own
            raise Fallback(f"{r.name}'s register {node.label} starts being read every cycle")
        if not top:
            placed[i] = new_here
    return placed


def _readers(net: Network, reads: list, nodes: list[Node]) -> tuple[dict, dict]:
    """id(node) → the parts reading it, from the element's reads and `nodes` (its own,
    each after what it reads); and id(node) → node."""
    out: dict[int, set] = {}
    seen: dict[int, Node] = {}
    for sig, part in reads:
        n = scalar(net.node_of(sig))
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


def _pinned(n: Node, roots: frozenset[int]) -> bool:
    """Computed every cycle whoever reads it (parts.py)."""
    if n.kind in ("const", "clock", "input") or id(n) in roots:
        return True
    return (n.kind == "state" and n.op != "register") or (n.kind == "op" and n.op in UNFOLDABLE)


def _ordered(nodes: list[Node]) -> list[Node]:
    return sorted(nodes, key=lambda n: n.order)

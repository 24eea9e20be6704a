"""Regeneration after an incremental relink (incremental.py): the step function of the
relinked network made from the old one's, rebuilding only what the Change touched.

`regenerate` writes the lines of a redefinition's new nodes into the chunk that held
the old root (an `if` statement's lines included, parts.py), a new definition's at the
end of the last chunk, and a redefined element's code into its group (regroup.py);
assemble.py then compiles only the functions whose text changed. Whenever the result
might differ from a full generation it raises Fallback (change.py) and the caller
generates in full.
"""

from __future__ import annotations

from . import assemble, folding, regroup
from .assemble import own_chunk, reimport
from .assembly import Assembly, Chunk, Line
from .change import Change, Fallback, no_slot
from .generate import body_lines, install, placement
from .network import Network, Node
from .step import StepFunction


def regenerate(
    old: StepFunction, net: Network, change: Change, source_name: str = "program"
) -> StepFunction:
    """The step function of `net` from `old`'s, rebuilding what `change` touched; a
    Fallback if it cannot (the caller generates in full)."""
    prev = old.assembly
    if prev is None:
        raise Fallback("the step function was not made to be rebuilt")
    a = prev.copy()
    dirty: set[int] = set()
    for root, fresh, removed in change.replaced:
        if root is None:  # a new definition
            _add(a, fresh, dirty)
        else:
            _replace(a, root, fresh, removed, dirty)
    for _, _, removed in change.replaced:
        for n in removed:
            a.chunking.home.pop(f"s{n.order}", None)
    groups: set[int] = set()
    renewed = regroup.regenerate(a, net, change, dirty, groups) if change.elements else []
    if not reimport(a, dirty, lambda j: own_chunk(a.chunking, j, dirty)):
        raise Fallback("a local another chunk reads is gone, or is computed after it")
    chunks, before = a.chunking.chunks, prev.chunking.chunks
    same = len(chunks) == len(before) and len(a.values) == len(prev.values)
    same = same and all(len(c.exports) == len(p.exports) for c, p in zip(chunks, before))
    step = install(a, net, source_name, dirty, old.roots if same else None, groups)
    if renewed:
        step.renewed = renewed
    step.incremental = True
    return step


def _replace(
    a: Assembly, root: Node, fresh: list[Node], removed: list[Node], dirty: set[int]
) -> None:
    """A redefinition's lines in place of the old root's (in the chunk that held it), the
    lines of the nodes it no longer reads out of theirs."""
    name = root.label
    k = a.chunking.where.get(id(root))
    if k is None:
        raise Fallback(f"{name} had no line of its own")
    for n in removed:  # their lines leave their chunks
        j = a.chunking.where.pop(id(n), None)
        if j is not None:
            own_chunk(a.chunking, j, dirty)
            a.chunking.chunks[j].lines = [x for x in a.chunking.chunks[j].lines if x.node is not n]
    own_chunk(a.chunking, k, dirty)
    chunk = a.chunking.chunks[k]
    at = next((i for i, x in enumerate(chunk.lines) if x.node is root), None)
    if at is None:
        raise Fallback(f"{name}'s line is not in its chunk")
    end = at  # the root's last line: an `if` statement's lines are all the root's
    while end + 1 < len(chunk.lines) and not chunk.lines[end + 1].splits():
        end += 1
    if any(x.node is not root for x in chunk.lines[at : end + 1]):
        raise Fallback(f"{name}'s if statement holds another definition's lines")
    placed = {id(x.node): (k, i) for i, x in enumerate(chunk.lines) if x.node is not None}
    for n in [*fresh, root]:
        for arg in n.args:  # what it reads is computed before it, as a plain local
            if arg.kind in ("const", "clock") or any(arg is f for f in fresh):
                continue
            j = a.chunking.where.get(id(arg))
            if j is None or j > k or (j == k and placed[id(arg)][1] > at):
                raise Fallback(f"{name} now reads {arg.label}, computed after it")
            if a.code.get(id(arg)) != f"s{arg.order}" or _in_arm(a, arg, j):
                raise Fallback(f"{name} now reads {arg.label}, not a local of every cycle")
    lines = _lines(a, [*fresh, root])
    chunk.lines = chunk.lines[:at] + lines + chunk.lines[end + 1 :]
    for line in lines:
        a.chunking.where[id(line.node)] = k
        if line.local:
            a.chunking.home[line.local] = k


def _add(a: Assembly, fresh: list[Node], dirty: set[int]) -> None:
    """The lines of a new definition at the end of the last chunk (or of a new one), its
    value returned from there."""
    root = fresh[-1]
    k = len(a.chunking.chunks) - 1
    if a.chunking.chunked and len(a.chunking.chunks[k].lines) >= assemble.CHUNK:
        a.chunking.chunks.append(Chunk([], []))
        k += 1
        dirty.add(k)
    own_chunk(a.chunking, k, dirty)
    for n in fresh:
        for arg in n.args:  # every other chunk comes before: only its code matters
            if arg.kind in ("const", "clock") or any(arg is f for f in fresh):
                continue
            j = a.chunking.where.get(id(arg))
            if j is None or a.code.get(id(arg)) != f"s{arg.order}" or _in_arm(a, arg, j):
                raise Fallback(
                    f"the new {root.label} reads {arg.label}, not a local of every cycle"
                )
    lines = _lines(a, fresh)
    a.chunking.chunks[k].lines = a.chunking.chunks[k].lines + lines
    for line in lines:
        a.chunking.where[id(line.node)] = k
        if line.local:
            a.chunking.home[line.local] = k
    local = a.code[id(root)]
    a.values = list(a.values)
    a.roots_template = dict(a.roots_template)
    if a.chunking.chunked:
        a.chunking.chunks[k].exports.append(local)
        a.values.append((k, len(a.chunking.chunks[k].exports) - 1))
    else:
        a.tail_values = [*a.tail_values, local]
        a.values.append((-1, len(a.tail_values) - 1))
    a.roots_template[root.label] = len(a.values) - 1
    a.root_ids = None


def _lines(a: Assembly, nodes: list[Node]) -> list[Line]:
    """The lines of one definition's `nodes` (its root last), generated as the full
    generation does (folds, `if` statements); a Fallback if the root has no line."""
    root = nodes[-1]
    mini = Network()
    mini.nodes = nodes
    mini.cells = {root.label: root}
    placed, arms = placement(mini)
    folds = folding.folds(mini)
    lines, _ = body_lines(nodes, a.code, a.ns, no_slot, a.layout.state_slot, folds, placed, arms)
    if not lines or lines[-1].node is not root or a.code[id(root)] != f"s{root.order}":
        raise Fallback(f"{root.label} has no line of its own (a constant or an alias)")
    return lines


def _in_arm(a: Assembly, node: Node, k: int) -> bool:
    """Whether `node`'s line is inside an `if` statement of chunk `k` (computed only in
    one arm: a reader elsewhere cannot read it)."""
    if k < 0:
        return False
    first = next(
        (x for x in a.chunking.chunks[k].lines if x.node is node), None
    )  # (an `if`: its head)
    return first is not None and first.indent > 1

"""Where the signals that state-machine elements read are computed: every cycle, only
inside one part of an element's code (a plan state), or not at all.

An element says what its code reads and in which part (`Linked.placed_reads`). A node
is computed inside part P when everything that reads it reads it only in P: then it
is computed in the cycles P runs, and only then (its value is not used in the other
cycles, so a failure there would fail nothing that SPEC §7 computes). What SPEC needs
every cycle stays at the top: every named signal (a host may read it with `rt.value`,
so only unnamed signals move), every state element but a register (they advance every
cycle) and what they read, and a lifted procedure (called every cycle). A register
that only one part reads is read where it is used (`__st[j]`: the committed state is
never written during a cycle), and one that nothing reads is not loaded at all: the
next state is a copy of the committed one (`__nx = __st[:]`), so a register that is
not written keeps its value unread.
"""

from __future__ import annotations

from .network import Network, Node, flatten

EVERY = None
"""The part of what is read every cycle (outside every part)."""

UNREAD = object()
"""The place of a register that nothing reads."""


def place(net: Network) -> dict[int, object]:
    """id(node) → its part, or UNREAD, for the nodes that are not computed at the top;
    every other node is computed every cycle."""
    readers: dict[int, set] = {}  # id(node) → the parts reading it (EVERY among them)

    def read(node: Node, part: object) -> None:
        readers.setdefault(id(node), set()).add(part)

    for linked in net.machines:
        for sig, part in linked.placed_reads():
            read(net.node_of(sig), part)
    for n in flatten(net.cells.values()):
        read(n, EVERY)
    for n in net.nodes:  # first: a previous or an integrator comes before what it reads
        if n.kind == "state":
            for a in n.args:
                read(a, EVERY)
    out: dict[int, object] = {}
    for n in reversed(net.nodes):  # every reader comes before what it reads
        parts = readers.get(id(n), set())
        movable = (n.kind == "op" and n.op != "call") or (n.kind == "state" and n.op == "register")
        here = EVERY
        if movable and len(parts) == 1 and EVERY not in parts:
            here = out[id(n)] = next(iter(parts))
        elif movable and not parts and n.kind == "state":
            out[id(n)] = UNREAD
        for a in n.args:
            read(a, here)
    return out

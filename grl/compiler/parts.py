"""Where each node is computed: every cycle, only inside one arm of a signal `if`, only
inside one part of an element's code (a plan state), or not at all.

A node is computed inside a part when everything that reads it reads it there: then
it is computed in the cycles that part runs, and only then. Its value is not used in
the other cycles, so a failure there would fail nothing that SPEC §7 computes. Two
kinds of part:

- an **arm** of a signal `if` whose test is a scalar (`Arm`): the step function has an
  `if` statement there, and what only one arm reads is computed inside it. Arms nest;
  a node read in both arms of one `if`, or in two arms of different ones, is computed
  in the innermost part holding both readers.
- a part an element names (`Linked.placed_reads`): a plan state.

What SPEC needs every cycle stays at the top: every named signal (a host may read it
with `rt.value`, so only unnamed signals move), every state element but a register
(they advance every cycle) and what they read, and a lifted procedure or a
`vector-reduce`'s (a Scheme or Python procedure: called every cycle). A register that
only one part reads is read where it is used (`__st[j]`: the committed state is never
written during a cycle), and one that nothing reads is not loaded at all: the next
state is a copy of the committed one (`__nx = __st[:]`), so a register that is not
written keeps its value unread.
"""

from __future__ import annotations

from .network import UNFOLDABLE, GroupNode, Network, Node, flatten

EVERY = None
"""The part of what is read every cycle (outside every part)."""

UNREAD = object()
"""The place of a register that nothing reads."""

MAX_ARM_DEPTH = 50
"""Arms nest at most this deep: an `if` inside an arm this deep is computed there as an
expression, not an `if` statement of its own, so a long chain of choices (a
`behavior-or` of a thousand behaviors) stays within Python's limit of 100 levels of
indentation."""


class Arm:
    """One arm of a signal `if` (its `branch`, 1 or 2, is the argument it computes)."""

    __slots__ = ("mux", "branch", "parent", "depth")

    def __init__(self, mux: Node, branch: int, parent: Arm | None) -> None:
        self.mux = mux
        self.branch = branch
        self.parent = parent  # the arm holding the `if`, or EVERY
        self.depth: int = 1 if parent is None else parent.depth + 1


def _common(a: object, b: object) -> object:
    """The innermost part holding both `a` and `b`."""
    if a is b:
        return a
    if not (isinstance(a, Arm) and isinstance(b, Arm)):
        return EVERY
    while a.depth > b.depth:
        a = _up(a)
    while b.depth > a.depth:
        b = _up(b)
    while a is not b:
        if a.parent is None:  # two outermost arms (of the same depth: b's is None too)
            return EVERY
        a, b = a.parent, _up(b)
    return a


def _up(arm: Arm) -> Arm:
    assert arm.parent is not None  # an arm deeper than another one is inside an arm
    return arm.parent


def has_arms(net: Network) -> bool:
    """Whether `net` has a signal `if` with a scalar test and an arm that may hold a
    line: an unnamed computation (a named one is computed every cycle)."""
    roots = None
    for n in net.nodes:
        if n.op == "if" and len(n.args) == 3 and not n.args[0].shape:
            for a in n.args[1:]:
                if a.kind == "op" and a.op not in UNFOLDABLE:
                    if roots is None:
                        roots = {id(x) for x in flatten(net.cells.values())}
                    if id(a) not in roots:
                        return True
    return False


def place(net: Network) -> tuple[dict[int, object], dict[int, tuple[Arm, Arm]]]:
    """id(node) → its part, or UNREAD, for the nodes not computed at the top (every
    other node is computed every cycle); and id(mux) → its two arms."""
    readers: dict[int, object] = {}  # id(node) → the innermost part holding its readers

    def read(node: Node | GroupNode, part: object) -> None:
        k = id(node)
        if k in readers:
            readers[k] = _common(readers[k], part)
        else:
            readers[k] = part

    for linked in net.machines:
        for sig, part in linked.placed_reads():
            read(net.node_of(sig), part)
    for n in flatten(net.cells.values()):
        readers[id(n)] = EVERY
    for n in net.nodes:  # first: a previous or an integrator comes before what it reads
        if n.kind == "state":
            for a in n.args:
                readers[id(a)] = EVERY
    out: dict[int, object] = {}
    arms: dict[int, tuple[Arm, Arm]] = {}
    for n in reversed(net.nodes):  # every reader comes before what it reads
        kind = n.kind
        here = readers.get(id(n), UNREAD)  # (missing: nothing reads it)
        if here is not EVERY:
            if kind == "op" and here is not UNREAD and n.op not in UNFOLDABLE:
                out[id(n)] = here
            elif kind == "state" and n.op == "register":
                out[id(n)] = here  # (UNREAD when nothing reads it)
                continue
            else:
                here = EVERY
        if kind != "op":
            continue
        args = n.args
        if (
            n.op == "if"
            and len(args) == 3
            and not args[0].shape
            and not _element_part(here)
            and not (isinstance(here, Arm) and here.depth >= MAX_ARM_DEPTH)
        ):
            assert here is EVERY or isinstance(here, Arm)  # not an element's part
            pair = arms[id(n)] = (Arm(n, 1, here), Arm(n, 2, here))
            read(args[0], here)
            read(args[1], pair[0])
            read(args[2], pair[1])
            continue
        for a in args:
            read(a, here)
    return out, arms


def _element_part(part: object) -> bool:
    """Whether `part` is an element's (its code is the element's, not an `if` block)."""
    return part is not EVERY and not isinstance(part, Arm)

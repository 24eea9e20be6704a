"""The linked network: its nodes (`Node`, a scalar or vector value; `GroupNode`, a
group's fields), the `Network` the linker builds of them, and the facts about values
that the linker, the generator and the runtime share (`value_type`, `holds_floats`)."""

from __future__ import annotations

from collections.abc import Callable

from grl.signals.machine import Linked
from grl.signals.signal import GroupType
from grl.source import Span

UNFOLDABLE = {"call", "vector-reduce"}
"""Operators never computed at link time (they may have side effects)."""

DELAYED = {"previous", "integrator", "register"}
"""State elements whose value this cycle is only their committed state."""


class Node:
    """A scalar- or vector-valued node of the linked network."""

    __slots__ = (
        "kind",
        "op",
        "args",
        "value",
        "fn",
        "label",
        "span",
        "vtype",
        "shape",
        "index",
        "state",
        "key",
        "order",
        "certain",
    )

    def __init__(
        self,
        kind: str,
        label: str,
        span: Span | None,
        op: str = "",
        args: list | None = None,
        value: object = None,
        fn: object = None,
    ) -> None:
        self.kind = kind  # const, input, clock, op, state
        self.op = op  # the operator, state kind, or clock name
        self.args: list[Node] = args or []
        self.value = value  # const: the value; state: the initial value
        self.fn = fn
        self.label = label
        self.span = span
        self.vtype = "any"
        self.shape: tuple = ()
        self.index = -1  # input: its slot in the input list
        self.key: tuple | None = None  # state: its identity across relinks
        self.order = -1
        # what the node certainly holds at run time (of each element, for a vector):
        # "float", "int", "bool", "symbol", or None when that is not known (certain.py)
        self.certain: str | None = None


class GroupNode:
    """A group, linked: its type and one node (or group) per field."""

    __slots__ = ("gtype", "parts")

    def __init__(self, gtype: GroupType, parts: list) -> None:
        self.gtype = gtype
        self.parts = parts


class Network:
    """The linked network: nodes in evaluation order, and what each cell resolved to."""

    def __init__(self) -> None:
        self.nodes: list[Node] = []
        self.inputs: list[Node] = []
        self.cells: dict[str, Node | GroupNode] = {}
        self.roles: dict[str, str] = {}
        self.spans: dict[str, Span | None] = {}
        self.machines: list[Linked] = []  # the state-machine elements, by family
        self.extra_roots: list[Node] = []  # what the elements' code reads
        self.node_of: Callable[[object], Node | GroupNode] = _unlinked  # set by the linker


def _unlinked(sig: object) -> Node | GroupNode:
    raise AssertionError("the network is not linked yet")


def scalar(node: Node | GroupNode) -> Node:
    """`node`, which its use says is a scalar or vector node (not a group)."""
    assert isinstance(node, Node), node
    return node


def holds_floats(n: Node) -> bool:
    """Whether node `n` certainly holds floats: an input with an inexact default (an
    input takes its default's exactness), or a region of such a vector."""
    while n.kind == "op" and n.op in ("vector-region", "vector-region-circular") and n.args:
        n = n.args[0]
    if n.kind != "input":
        return False
    return type(n.value) is float or getattr(getattr(n.value, "dtype", None), "kind", "") == "f"


def value_type(v: object) -> tuple[str, tuple]:
    import numpy as np

    if isinstance(v, np.ndarray):
        kind = "bool" if v.dtype == bool else "number"
        return kind, tuple(v.shape)
    if type(v) is bool or isinstance(v, np.bool_):
        return "bool", ()
    if isinstance(v, (int, float, np.integer, np.floating)):
        return "number", ()
    return ("symbol" if type(v).__name__ == "Symbol" else "any"), ()


def flatten(items) -> list[Node]:
    """The nodes of `items`, groups opened into their fields, in order."""
    out = []
    stack = list(items)[::-1]
    while stack:
        x = stack.pop()
        if isinstance(x, GroupNode):
            stack.extend(x.parts[::-1])
        else:
            out.append(x)
    return out


def in_order(roots: list[Node], keep: Callable[[Node], bool]) -> list[Node]:
    """The nodes under `roots` that `keep` accepts, each after what it reads (the walk
    does not go past a node `keep` refuses)."""
    out: list[Node] = []
    done: set[int] = set()
    for root in roots:
        stack = [(root, False)]
        while stack:
            n, ready = stack.pop()
            if id(n) in done or not keep(n):
                continue
            if ready:
                done.add(id(n))
                out.append(n)
                continue
            stack.append((n, True))
            stack.extend((a, False) for a in n.args if id(a) not in done)
    return out

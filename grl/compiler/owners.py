"""The linker of a running program: it remembers which definition made each node
(`owner`, `owned`) and which definitions' nodes others read directly (`shared`), so
that a later redefinition can be relinked on its own (incremental.py, elements.py)."""

from __future__ import annotations

from grl.reader.printer import write_string
from grl.signals.signal import Cell, Signal
from grl.signals.table import SignalTable
from grl.source import Span

from . import link as _link
from .change import Fallback
from .network import GroupNode, Network, Node, flatten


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
                        raise Fallback(f"{n.label} was removed by a redefinition")
                    owner = self.owner.get(id(n))
                    if owner is not None and owner != self.context[-1][0]:
                        self.shared.add(owner)
                        self.crossed.add(id(n))
            return hit
        out = super().resolve(sig)
        if isinstance(sig, Signal):
            self.recent.append(id(sig))
        # a group's fields are its definition's too: a later definition reading one
        # (`(rt-vector-rotation base)`) reads base's node, it does not take it over
        for n in [out] if isinstance(out, Node) else flatten([out]):
            if id(n) not in self.owner and n.kind != "clock":
                name = self.context[-1][0]
                self.owner[id(n)] = name
                self.owned.setdefault(name, []).append(n)
                self.keep.append(n)  # its id stays its own while `owner` names it
        return out

    def constant(self, value: object, span: Span | None) -> Node:
        # the label is the value as Scheme writes it: the same few constants recur
        key = (type(value), repr(value)) if type(value) in (int, float) else None
        if key is None:
            return super().constant(value, span)
        label = self.labels.get(key)
        if label is None:
            label = self.labels[key] = write_string(value)
        return Node("const", label, span, value=value)

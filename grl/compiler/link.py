"""Linking: from the signal table's cells to a flat, ordered, checked network.

`link(table, clocks)` resolves every cell to its definition, flattens groups into
their components (group arithmetic becomes one node per field), turns constants
into constant nodes, infers each node's type and shape, rejects undefined signals,
type and shape clashes and combinational loops, and orders the nodes so that each
comes after everything it reads in the same cycle.

`previous`, `integrator` and registers expose only their committed value, so their
inputs are resolved after them: that is what lets a feedback loop pass through them.
"""

from __future__ import annotations

from grl.errors import CycleError, GrlError, LinkError
from grl.reader.printer import write_string
from grl.signals.lifting import runtime_value
from grl.signals.machine import (
    Linking,
    Running,
    StateMachine,
    machine_of,
    machines,
)
from grl.signals.signal import (
    Cell,
    Clock,
    Computed,
    Constant,
    Deferred,
    Field,
    Group,
    Input,
    Signal,
    StateElement,
    article,
)
from grl.signals.table import SignalTable
from grl.source import Span

from . import certain
from .network import (
    DELAYED,
    UNFOLDABLE,
    GroupNode,
    Network,
    Node,
    flatten,
    holds_floats,
    value_type,
)
from .typecheck import LinkTyping, check_state_input, typecheck, zero_like

# generate.py, incremental.py and runtime.py still name these by link (the network's
# home is network.py)
__all__ = [
    "Linker",
    "link",
    "DELAYED",
    "GroupNode",
    "Network",
    "Node",
    "holds_floats",
    "value_type",
]


def _where(span: Span | None) -> str:
    return f" (at {span})" if span is not None else ""


class Linker:
    def __init__(self, table: SignalTable, clocks: dict) -> None:
        self.table = table
        self.clocks = clocks
        self.memo: dict[int, Node | GroupNode] = {}
        self.keep: list = []  # signals memoized by id: keep them alive while linking
        self.resolving: list[Cell] = []
        # (name, span) of the definitions being resolved: unnamed nodes are
        # labelled and located by the definition they were built in
        self.context: list[tuple[str, Span | None]] = [("program", None)]
        self.pending: list[tuple[Node, tuple, tuple]] = []
        self.net = Network()
        self.inputs_by_name: dict[str, Node] = {}
        self.typed: dict[int, Node] = {}  # nodes typed before order(), by type_now
        self.building = LinkTyping(self, building=True)  # what a Deferred's build asks

    def link(self) -> Network:
        for name, cell in self.table.cells.items():
            if cell.definition is None:
                raise LinkError(f"{name} is declared but never defined", cell.defined_at)
        for name, cell in self.table.cells.items():
            try:
                self.net.cells[name] = self.resolve(cell)
                self.resolve_pending()
            except LinkError as e:  # which definition failed (grl check goes on past it)
                e.definition = e.definition or name
                raise
            self.net.roles[name] = cell.role
            self.net.spans[name] = cell.defined_at
        self.link_machines()
        self.order()
        certain.infer(self.net.nodes)
        typing = LinkTyping(self)
        for linked in self.net.machines:
            linked.check(typing)
        return self.net

    def resolve_pending(self) -> None:
        """Resolve the inputs of delayed state elements (deferred to allow feedback)."""
        while self.pending:
            node, inputs, context = self.pending.pop()
            self.context.append(context)  # the definition the element was built in
            try:
                node.args = [self.scalar(self.resolve(x), node) for x in inputs]
            finally:
                self.context.pop()

    def link_machines(self) -> None:
        """The state-machine elements (actions, plans): each family links its own,
        and every signal their code reads is resolved (computed each cycle)."""
        elements = machines(self.table)
        families: dict = {}  # family → its elements by name, in definition order
        for name, m in elements.items():
            families.setdefault(m.family, {})[name] = m
        linking = Linking(self.table, elements, self.table.changed())
        for family, members in families.items():
            linked = family(members, linking)
            self.net.machines.append(linked)
            for sig, owner in linked.reads:
                self.context.append(owner)  # unnamed signals are labelled by their owner
                try:
                    node = self.resolve(sig)
                finally:
                    self.context.pop()
                if isinstance(node, GroupNode):
                    raise LinkError(
                        f"a plan tests or passes {article(node.gtype.name)}, which is a "
                        "group: use one of its fields",
                        getattr(sig, "span", None) or owner[1],
                    )
                self.net.extra_roots.append(node)
                self.resolve_pending()
        self.net.node_of = lambda sig: (
            self.memo[id(sig)]
            if isinstance(sig, Signal)
            else self.constant(runtime_value(sig), None)
        )
        typing = LinkTyping(self)
        for linked in self.net.machines:
            linked.type_registers(typing)

    def type_like(self, reg: Node, init: Node) -> None:
        """A plan's let variable: its register starts as a zero of its initializer's
        type and shape, so what reads it is typed as what it will hold."""
        done: set[int] = set()
        stack = [(init, False)]
        on: set[int] = set()
        while stack:
            n, ready = stack.pop()
            if id(n) in done:
                continue
            if ready:
                self.typecheck(n)
                done.add(id(n))
                on.discard(id(n))
                continue
            if id(n) in on:
                return  # a combinational loop: order() reports it
            on.add(id(n))
            stack.append((n, True))
            if not (n.kind == "state" and n.op in DELAYED):
                stack.extend((a, False) for a in n.args if id(a) not in done)
        reg.value = zero_like(init, reg.value)

    def type_now(self, node: Node) -> bool:
        """Type `node` and what it reads this cycle before the network is ordered (a
        Deferred's build asks). A register's type is fixed only once the elements are
        linked (a let variable takes its initializer's), so where one is read the
        types are provisional: the register counts as "any" of its initial value's
        shape, nothing is remembered, and an error is left for order() to report
        (False: the type is not known)."""
        typed = self.typed
        if id(node) in typed:
            return True
        post: list[Node] = []
        seen: set[int] = set()
        stack = [(node, False)]
        final = True
        while stack:
            n, ready = stack.pop()
            if ready:
                post.append(n)
            elif id(n) not in seen and id(n) not in typed:
                seen.add(id(n))
                if n.kind in ("const", "input", "clock"):
                    post.append(n)  # a leaf
                    continue
                stack.append((n, True))
                if n.kind == "state" and n.op == "register":
                    final = False
                elif not (n.kind == "state" and n.op in DELAYED):
                    stack.extend((a, False) for a in n.args)
        try:
            for n in post:
                self.typecheck(n)
                if not final and n.kind == "state" and n.op == "register":
                    n.vtype = "any"
        except GrlError:
            if final:
                raise
            return False
        if final:
            typed.update((id(n), n) for n in post)
        return True

    # --- resolution --------------------------------------------------------------

    def resolve(self, sig: object) -> Node | GroupNode:
        if not isinstance(sig, Signal):
            return self.constant(runtime_value(sig), None)
        hit = self.memo.get(id(sig))
        if hit is not None:
            return hit
        if isinstance(sig, Cell):
            if sig in self.resolving:
                loop = self.resolving[self.resolving.index(sig) :] + [sig]
                raise CycleError(
                    "combinational loop: "
                    + " -> ".join(c.name for c in loop)
                    + " (put a previous or integrator in the loop)",
                    loop[0].defined_at,
                )
            if sig.definition is None:
                raise LinkError(f"{sig.name} is declared but never defined", sig.defined_at)
            self.resolving.append(sig)
            self.context.append((sig.name, sig.defined_at))
            try:
                out = self.resolve(sig.definition)
            finally:
                self.resolving.pop()
                self.context.pop()
            _name_parts(out, sig.name)
        else:
            out = self.resolve_new(sig)
        self.memo[id(sig)] = out
        self.keep.append(sig)
        return out

    def resolve_new(self, sig: Signal) -> Node | GroupNode:
        where, where_span = self.context[-1]
        label = sig.name or f"({getattr(sig, 'op', sig.kind)} ...) in {where}"
        if sig.span is None:
            sig.span = where_span
        if isinstance(sig, Constant):
            return self.constant(sig.value, sig.span)
        if isinstance(sig, Input):
            node = self.inputs_by_name.get(sig.name)
            if node is None:
                node = Node("input", sig.name, sig.span, value=sig.default)
                node.index = len(self.net.inputs)
                self.net.inputs.append(node)
                self.inputs_by_name[sig.name] = node
            return node
        if isinstance(sig, Clock):
            return Node("clock", sig.name, None, op=sig.name)
        if isinstance(sig, Group):
            return GroupNode(sig.gtype, [self.resolve(x) for x in sig.inputs])
        if isinstance(sig, Field):
            g = self.resolve(sig.inputs[0])
            if not isinstance(g, GroupNode) or (sig.gtype is not None and g.gtype is not sig.gtype):
                what = g.gtype.name if isinstance(g, GroupNode) else "not a group"
                raise LinkError(
                    f"{sig.gtype.name if sig.gtype else 'group'}-{sig.field}: "
                    f"{self.name_of(sig.inputs[0])} is {what}",
                    sig.span,
                )
            return g.parts[g.gtype.fields.index(sig.field)]
        if isinstance(sig, StateElement):
            node = Node("state", label, sig.span, op=sig.state_kind, value=sig.init)
            node.key = sig.key
            if sig.state_kind in DELAYED:
                self.memo[id(sig)] = node
                self.keep.append(sig)
                self.pending.append((node, sig.inputs, self.context[-1]))
            else:
                node.args = [self.scalar(self.resolve(x), node) for x in sig.inputs]
            return node
        if isinstance(sig, Computed):
            args = [self.resolve(x) for x in sig.inputs]
            return self.computed(sig, args, label)
        if isinstance(sig, StateMachine):  # an element as a signal: whether it runs
            return self.resolve(sig.trigger)
        if isinstance(sig, Running):
            return self.resolve(_trigger_of(sig.inputs[0], sig.span))
        if isinstance(sig, Deferred):
            try:
                built = sig.build(self.building)
            except GrlError as e:
                raise e.located(sig.span) from None
            return self.resolve(built)
        raise LinkError(f"{write_string(sig)} is not a signal", sig.span)

    def computed(self, sig: Computed, args: list, label: str) -> Node | GroupNode:
        groups = [a for a in args if isinstance(a, GroupNode)]
        if sig.op == "if" and isinstance(args[0], Node) and args[0].kind == "const":
            return args[1] if args[0].value is not False else args[2]  # a constant test
        if not groups:
            if args and all(a.kind == "const" for a in args) and sig.op not in UNFOLDABLE:
                return self.fold(sig, args, label)
            return Node("op", label, sig.span, op=sig.op, args=args, fn=sig.fn)
        if sig.op == "if" and len(args) == 3:
            self.check_arms(sig, args)
        gtype = groups[0].gtype
        for g in groups:
            if g.gtype is not gtype:
                raise LinkError(
                    f"{sig.op}: cannot combine {article(gtype.name)} with {article(g.gtype.name)}",
                    sig.span,
                )
        parts = []
        for i in range(len(gtype.fields)):
            sub = [a.parts[i] if isinstance(a, GroupNode) else a for a in args]
            parts.append(self.computed(sig, sub, label))
        return GroupNode(gtype, parts)

    def check_arms(self, sig: Computed, args: list) -> None:
        """A multiplexer chooses between arms of one kind: it never turns a scalar (or a
        vector) into a group, nor one type of group into another (SPEC §5)."""
        test, then, alt = args
        if isinstance(test, GroupNode):
            raise LinkError(
                f"if: the test is a group ({article(test.gtype.name)}), not a signal", sig.span
            )
        groups = (isinstance(then, GroupNode), isinstance(alt, GroupNode))
        if groups == (False, False) or (all(groups) and then.gtype is alt.gtype):
            return
        first = _arm_text("first", sig.inputs[1], then)
        second = _arm_text("second", sig.inputs[2], alt)
        hint = ""
        if any(isinstance(x, Node) and x.kind == "const" and x.value is False for x in (then, alt)):
            hint = (
                " (#f is the value of when, unless, and, or a cond or case without else "
                "where no arm is chosen)"
            )
        raise LinkError(
            f"if: the arms do not agree: {first}, {second}; a signal if, cond or "
            f"case never turns a scalar into a group{hint}",
            sig.span,
        )

    def fold(self, sig: Computed, args: list[Node], label: str) -> Node:
        """A computation over constants, done once at link time."""
        values = [a.value for a in args]
        if sig.op == "if":
            return args[1] if values[0] is not False else args[2]
        fn = getattr(sig.fn, "compute", sig.fn)
        if not callable(fn) or any(hasattr(v, "shape") for v in values):
            return Node("op", label, sig.span, op=sig.op, args=args, fn=sig.fn)
        try:
            return self.constant(runtime_value(fn(*values)), sig.span)
        except GrlError as e:
            raise LinkError(f"{label}: {e.sentence()}", sig.span) from None

    def constant(self, value: object, span: Span | None) -> Node:
        return Node("const", write_string(value), span, value=value)

    def scalar(self, x: Node | GroupNode, user: Node) -> Node:
        if isinstance(x, GroupNode):
            raise LinkError(
                f"{user.op}: groups (here a {x.gtype.name}) cannot be state "
                "element inputs; apply it to each field",
                user.span,
            )
        return x

    def name_of(self, sig: object) -> str:
        return sig.name if isinstance(sig, Signal) and sig.name else write_string(sig)

    # --- types, shapes and order -------------------------------------------------------

    typecheck = staticmethod(typecheck)

    def order(self) -> None:
        """Topological order over this-cycle dependencies; loops are errors."""
        done: set[int] = set()
        active: list[Node] = []
        onstack: set[int] = set()
        out = self.net.nodes

        def deps(n: Node) -> list:
            return [] if n.kind == "state" and n.op in DELAYED else n.args

        def visit(root: Node) -> None:
            stack = [(root, iter(deps(root)))]
            active.append(root)
            onstack.add(id(root))
            while stack:
                n, it = stack[-1]
                child = next(it, None)
                if child is None:
                    stack.pop()
                    active.pop()
                    onstack.discard(id(n))
                    done.add(id(n))
                    if id(n) not in self.typed:  # else typed already, for an arbitration
                        self.typecheck(n)
                    n.order = len(out)
                    out.append(n)
                elif id(child) in onstack:
                    loop = active[active.index(child) :] + [child]
                    raise CycleError(
                        "combinational loop: "
                        + " -> ".join(f"{x.label}{_where(x.span)}" for x in loop)
                        + " (put a previous or integrator in the loop)",
                        child.span,
                    )
                elif id(child) not in done:
                    stack.append((child, iter(deps(child))))
                    active.append(child)
                    onstack.add(id(child))

        roots = [n for n in flatten(self.net.cells.values())] + self.net.extra_roots
        for n in roots:
            if id(n) not in done:
                visit(n)
        # delayed state elements read their inputs at update time: order those too
        i = 0
        while i < len(out):  # (out grows: a delayed input may hold delayed elements)
            n = out[i]
            i += 1
            if n.kind == "state" and n.op in DELAYED:
                for a in n.args:
                    if id(a) not in done:
                        visit(a)
                check_state_input(n)


def _trigger_of(cell: Signal, span: Span | None) -> Signal:
    """`(running? name)`: the trigger register of the element the cell holds."""
    m = machine_of(getattr(cell, "definition", cell))
    if m is None:
        raise LinkError(f"running?: {getattr(cell, 'name', cell)} is not an action or plan", span)
    return m.trigger


def _name_parts(x: Node | GroupNode, name: str) -> None:
    """Label the nodes a definition built after it: `base`, or `base.rotation`."""
    if isinstance(x, GroupNode):
        for field, part in zip(x.gtype.fields, x.parts):
            _name_parts(part, f"{name}.{field}")
    elif x.label.endswith(f") in {name.split('.')[0]}"):
        x.label = name


def _arm_text(which: str, sig: object, x: Node | GroupNode) -> str:
    who = f"the {which} arm" + (f" {sig.name}" if isinstance(sig, Signal) and sig.name else "")
    if isinstance(x, GroupNode):
        return f"{who} is {article(x.gtype.name)}"
    if x.kind == "const":
        return f"{who} is the constant {x.label}"
    return f"{who} is not a group"


def link(table: SignalTable, clocks: dict) -> Network:
    """Link every cell of `table` into an ordered, checked Network."""
    return Linker(table, clocks).link()

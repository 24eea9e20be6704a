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
    Linked,
    Linking,
    Running,
    SignalType,
    StateMachine,
    Typing,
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
    GroupType,
    Input,
    Signal,
    StateElement,
    article,
)
from grl.signals.table import SignalTable
from grl.source import Span

from . import certain, operators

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
        self.node_of = None  # signal → its node (set by the linker)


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
        self.building = _Typing(self, building=True)  # what a Deferred's build asks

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
        typing = _Typing(self)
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
                        f"a plan tests or passes a {node.gtype.name}, which is a "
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
        typing = _Typing(self)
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
        reg.value = _zero_like(init, reg.value)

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
        if fn is None or any(hasattr(v, "shape") for v in values):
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

        roots = [n for n in _flatten(self.net.cells.values())] + self.net.extra_roots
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
                self.check_state_input(n)

    def typecheck(self, n: Node) -> None:
        try:
            if n.kind == "const" or n.kind == "input":
                n.vtype, n.shape = value_type(n.value)
            elif n.kind == "clock":
                n.vtype, n.shape = "number", ()
            elif n.kind == "state":
                if n.op in ("rising-edge", "falling-edge", "toggle"):
                    n.vtype, n.shape = "bool", n.args[0].shape
                elif n.op == "true-time":
                    n.vtype, n.shape = "number", ()
                else:
                    n.vtype, n.shape = value_type(n.value)
                if n.op not in DELAYED:
                    self.check_state_input(n)
            else:
                infos = [
                    operators.ArgInfo(
                        a.vtype,
                        a.shape,
                        a.label,
                        a.value if a.kind == "const" else None,
                        holds_floats(a),
                    )
                    for a in n.args
                ]
                n.vtype, n.shape = operators.infer(n.op, infos)
        except GrlError as e:
            raise e.located(n.span) from None

    def check_state_input(self, n: Node) -> None:
        """A state element's input against its initial value (type and shape)."""
        if n.op == "register" or not n.args:
            return
        x = n.args[0]
        if n.op in ("toggle", "true-time"):
            if x.shape:
                raise LinkError(
                    f"{n.op}: the input {x.label} is a vector; {n.op} takes "
                    "a boolean signal (apply it to each element)",
                    n.span,
                )
            return
        if n.op in ("rising-edge", "falling-edge"):
            return
        if x.shape != n.shape:
            raise LinkError(
                f"{n.op}: the input {x.label} has shape "
                f"{_shape_text(x.shape)} but the initial value "
                f"{write_string(n.value)} has shape {_shape_text(n.shape)}",
                n.span,
            )
        if n.op == "integrator" and x.vtype in ("bool", "symbol"):
            raise LinkError(
                f"integrator: type clash: the input {x.label} is a {x.vtype}, not a number", n.span
            )
        if "any" not in (x.vtype, n.vtype) and x.vtype != n.vtype:
            raise LinkError(
                f"{n.op}: type clash: the input {x.label} is a {x.vtype} but "
                f"the initial value {write_string(n.value)} is a {n.vtype} "
                "(give an initial value of the input's type)",
                n.span,
            )
        if n.op == "latch" and n.args[1].shape and n.args[1].shape != x.shape:
            raise LinkError(
                f"latch: the gate {n.args[1].label} has shape "
                f"{_shape_text(n.args[1].shape)} but the value {x.label} has "
                f"shape {_shape_text(x.shape)}",
                n.span,
            )


class _Typing(Typing):
    """The linker's types, as an element's checks see them (every signal is linked
    and typed), or as a Deferred's build asks (`building`: the signal is resolved and
    typed then and there)."""

    def __init__(self, linker: Linker, building: bool = False) -> None:
        self.linker = linker
        self.building = building

    def type_like(self, register: Signal, init: Signal) -> None:
        memo = self.linker.memo
        self.linker.type_like(memo[id(register)], memo[id(init)])

    def type_of(self, signal: object) -> SignalType:
        linker = self.linker
        if not self.building:
            return _signal_type(linker.memo[id(signal)])
        if not isinstance(signal, Signal):
            try:
                n = linker.constant(runtime_value(signal), None)
            except GrlError:  # not a run-time value: what it is is its user's to say
                return SignalType("any", (), write_string(signal), signal, "a value")
            linker.typecheck(n)
            return _signal_type(n)
        n = linker.resolve(signal)
        if isinstance(n, Node) and not linker.type_now(n):
            return SignalType("any", (), n.label, n.value, "a value")
        return _signal_type(n)


def _signal_type(n: Node | GroupNode) -> SignalType:
    if isinstance(n, GroupNode):
        name = n.gtype.name
        return SignalType("group", (), name, None, article(name), n.gtype)
    return SignalType(n.vtype, n.shape, n.label, n.value, _type_text(n), None, n.kind == "const")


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


def _type_text(n: Node) -> str:
    what = {"number": "number", "bool": "boolean", "symbol": "symbol"}.get(n.vtype, "value")
    return f"a vector of {n.shape[0]} {what}s" if n.shape else f"a {what}"


def _zero_like(n: Node, current: object) -> object:
    """A value of `n`'s type and shape: `current` if it is one."""
    import numpy as np

    from grl.reader.datum import Symbol

    if value_type(current) == (n.vtype, n.shape) or n.vtype == "any":
        return current
    if n.kind == "const":
        return n.value
    if n.vtype == "symbol":
        return Symbol.intern("unset")  # never seen: the let binds it before any read
    if n.shape:
        return np.zeros(n.shape, dtype=bool if n.vtype == "bool" else float)
    return False if n.vtype == "bool" else 0


def _shape_text(shape: tuple) -> str:
    return "scalar" if not shape else f"vector of {shape[0]}"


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


def _flatten(items) -> list[Node]:
    out = []
    stack = list(items)[::-1]
    while stack:
        x = stack.pop()
        if isinstance(x, GroupNode):
            stack.extend(x.parts[::-1])
        else:
            out.append(x)
    return out


def link(table: SignalTable, clocks: dict) -> Network:
    """Link every cell of `table` into an ordered, checked Network."""
    return Linker(table, clocks).link()

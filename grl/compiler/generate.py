"""Code generation: a linked Network → one Python step function (SPEC §7).

    def __grl_step(__in, __st, __t, __dt, __cycle):
        s4 = __in[0]                    # sonar  robot.grl:1:1
        s9 = __st[0]                    # previous  robot.grl:7:3
        s12 = s4[15:15 + 3]             # ...
        ...
        return (s4, s12, ...), [s12, ...]

Inputs are read into locals once; each node is one assignment with its operator
inlined; the next values of state elements come after every signal. The source is
kept (`StepFunction.source`), registered with linecache under a unique file name,
and each line maps back to the node (and source span) it computes. What the code
calls while it runs is in support.py.
"""

from __future__ import annotations

import itertools
import math
import warnings

import numpy as np

from grl.signals.machine import Emission
from grl.source import register_source

from . import folding, operators, support
from .link import DELAYED, GroupNode, Network, Node, holds_floats

_counter = itertools.count(1)


class StateSlot:
    """One slot of the state vector: its key across relinks and initial value."""

    __slots__ = ("key", "init", "label")

    def __init__(self, key: tuple, init: object, label: str) -> None:
        self.key = key
        self.init = init
        self.label = label


class StepFunction:
    """The generated step function with everything needed to run and explain it."""

    def __init__(
        self,
        fn,
        source: str,
        filename: str,
        line_nodes: dict[int, Node],
        slots: list[StateSlot],
        roots: dict[str, object],
        network: Network,
        signal_lines: dict[str, list[int]],
    ) -> None:
        self.fn = fn
        self.source = source
        self.filename = filename
        self.line_nodes = line_nodes
        self.slots = slots
        self.roots = roots  # cell name → index into the values tuple, or (GroupType, [..])
        self.network = network
        self.signal_lines = signal_lines  # signal name → the line numbers computing it

    def lines_of(self, name: str) -> list[str]:
        """The lines of the source that compute the signal `name`, in order."""
        text = self.source.split("\n")
        return [text[i - 1] for i in self.signal_lines.get(name, ())]

    def node_at(self, lineno: int) -> Node | None:
        return self.line_nodes.get(lineno)


def _literal(v: object, ns: dict, name: str) -> str:
    if type(v) is bool or v is None:
        return repr(v)
    if type(v) is int or (type(v) is float and math.isfinite(v)):
        return repr(v)
    ns[name] = v
    return name


def generate(net: Network, source_name: str = "program") -> StepFunction:
    """Generate and compile the step function of `net`."""
    ns = support.namespace()
    code: dict[int, str] = {}  # node id → expression or local name
    lines = ["def __grl_step(__in, __st, __t, __dt, __cycle):"]
    line_nodes: dict[int, Node] = {}
    slots: list[StateSlot] = []
    updates: list[tuple[int | None, str, Node]] = []
    state_slot: dict[int, int] = {}
    signal_lines: dict[str, list[int]] = {}

    def emit(text: str, node: Node, what: str = "") -> None:
        where = f"  # {node.label}{what}" + (f"  {node.span}" if node.span else "")
        lines.append(f"    {text}{where}")
        line_nodes[len(lines)] = node
        _belongs(f"{node.label}{what}", len(lines), signal_lines)

    def slot(node: Node, sub: str, init: object) -> int:
        slots.append(StateSlot((node.key, node.op, sub), init, node.label))
        return len(slots) - 1

    folds = folding.folds(net)
    for n in net.nodes:
        local = f"s{n.order}"
        if n.kind == "const":
            code[id(n)] = _literal(n.value, ns, f"__k{n.order}")
            continue
        if n.kind == "clock":
            code[id(n)] = {"time": "__t", "dt": "__dt", "cycle": "__cycle"}[n.op]
            continue
        if n.kind == "input":
            emit(f"{local} = __in[{n.index}]", n)
        elif n.kind == "state":
            emit(_state_code(n, local, code, slot, state_slot), n)
        else:
            args = [code[id(a)] for a in n.args]
            infos = [_info(a) for a in n.args]
            fn_name = ""
            if n.fn is not None:
                fn_name = f"__f{n.order}"
                fn = getattr(n.fn, "compute", n.fn)
                ns[fn_name] = support.no_rationals(fn) if n.op in ("/", "exact", "expt") else fn
            expr = operators.code(n.op, args, infos, n.shape, fn_name)
            if id(n) in folds:  # a single-use temporary: part of its reader's line
                code[id(n)] = expr
                continue
            emit(f"{local} = {expr}", n)
        code[id(n)] = local
    for n in net.nodes:
        if n.kind == "state":
            for j, text in _state_updates(n, code, state_slot[id(n)]):
                updates.append((j, text, n))
    nx = ["None"] * len(slots)
    for j, text, n in updates:
        if j is None:  # a statement the next values need
            emit(text, n, ": next state")
        else:
            nx[j] = text
    roots: dict[str, object] = {}
    values: list[str] = []

    def root(x, label: str, span) -> object:
        if isinstance(x, GroupNode):
            return (
                x.gtype,
                [root(p, f"{label}.{f}", span) for f, p in zip(x.gtype.fields, x.parts)],
            )
        expr = code[id(x)]
        if x.label != label or x.kind in ("const", "clock"):
            # a constant, a clock or another signal under this name: its own line
            # too, so every named signal has one assignment in the source
            local = f"__v{len(values)}"
            lines.append(f"    {local} = {expr}  # {label}" + (f"  {span}" if span else ""))
            line_nodes[len(lines)] = x
            _belongs(label, len(lines), signal_lines)
            expr = local
        values.append(expr)
        return len(values) - 1

    for name, x in net.cells.items():
        roots[name] = root(x, name, net.spans.get(name))
    nx_code = f"[{', '.join(nx)}]"
    if net.machines:
        lines.append(f"    __nx = {nx_code}")
        _emit_machines(net, lines, line_nodes, code, state_slot, ns)
        nx_code = "__nx"
    lines.append(f"    return ({', '.join(values)}{',' if len(values) == 1 else ''}), {nx_code}")
    source = "\n".join(lines) + "\n"
    filename = f"<grl step {next(_counter)} {source_name}>"
    register_source(filename, source)
    with warnings.catch_warnings():  # `5 is not False`: right, but Python warns
        warnings.simplefilter("ignore", SyntaxWarning)
        exec(compile(source, filename, "exec"), ns)
    return StepFunction(
        ns["__grl_step"], source, filename, line_nodes, slots, roots, net, signal_lines
    )


def _belongs(label: str, lineno: int, signal_lines: dict[str, list[int]]) -> None:
    """Record line `lineno`, commented `label`, under the signals it computes: the one
    it names ("i", "base.rotation", "i: next state" all belong to their base name) and,
    for a sub-expression labelled "(op ...) in name", that name."""
    label = label.split("  ")[0]  # the comment's label ends where its location starts
    names = {label.split(": next state")[0].split(".")[0]}
    at = label.find(") in ")
    while at >= 0:
        names.add(label[at + len(") in ") :])
        at = label.find(") in ", at + 1)
    for name in names:
        signal_lines.setdefault(name, []).append(lineno)


def _emit_machines(
    net: Network, lines: list[str], line_nodes: dict, code: dict, state_slot: dict, ns: dict
) -> None:
    """The code of the network's state-machine elements (actions, plans), each family
    emitting its own through an Emission (grl/signals/machine.py)."""

    def code_of(sig: object) -> str:
        node = net.node_of(sig)
        if id(node) not in code:
            return _literal(node.value, ns, f"__k_plan{len(ns)}")
        return code[id(node)]

    def slot_of(sig: object) -> int:
        return state_slot[id(net.node_of(sig))]

    def thunk_name(fn: object) -> str:
        name = f"__thunk{len(ns)}"
        ns[name] = fn
        return name

    for linked in net.machines:
        emission = Emission(code_of, slot_of, thunk_name)
        current = None  # the part of an element the lines belong to, for errors
        for i, text in enumerate(linked.emit(emission)):
            lines.append(text)
            if i in emission.located:
                where = emission.located[i]
                current = Node("op", *where) if where is not None else None
            if current is not None:
                line_nodes[len(lines)] = current


def _info(n: Node) -> operators.ArgInfo:
    floats = holds_floats(n) or (bool(n.shape) and n.certain == "float")
    const = n.value if n.kind == "const" else None
    return operators.ArgInfo(n.vtype, n.shape, n.label, const, floats, n.certain)


def _state_code(n: Node, local: str, code: dict, slot, state_slot: dict) -> str:
    kind = n.op
    args = [code[id(a)] for a in n.args] if kind not in DELAYED else []
    vec = bool(n.shape)
    if kind == "integrator":
        # a compensated sum (Neumaier): value = sum + compensation, so integrating
        # a constant stays exact (x = 1, dt = 0.01: 0.0, 0.01, 0.02, ... 0.06, ...)
        j = slot(n, "value", n.value)
        slot(n, "compensation", 0)
        state_slot[id(n)] = j
        return f"{local} = __st[{j}] + __st[{j + 1}]"
    if kind in DELAYED:
        j = slot(n, "value", n.value)
        state_slot[id(n)] = j
        return f"{local} = __st[{j}]"
    if kind == "latch":
        j = slot(n, "value", n.value)
        state_slot[id(n)] = j
        if n.args[1].shape:
            gate = operators.truth(args[1], _info(n.args[1]))
            return f"{local} = __np.where({gate}, {args[0]}, __st[{j}])"
        gate = operators.test(args[1], _info(n.args[1]))
        return f"{local} = ({args[0]} if {gate} else __st[{j}])"
    if kind in ("rising-edge", "falling-edge"):
        init = np.zeros(n.shape, dtype=bool) if vec else False
        j = slot(n, "last", init)
        state_slot[id(n)] = j
        b, p = args[0], f"__st[{j}]"
        if vec:
            b = operators.truth(b, _info(n.args[0]))
            if kind == "rising-edge":
                return f"{local} = __np.logical_and({b}, __np.logical_not({p}))"
            return f"{local} = __np.logical_and(__np.logical_not({b}), {p})"
        if kind == "rising-edge":
            return f"{local} = ({b} is not False and {p} is False)"
        return f"{local} = ({b} is False and {p} is not False)"
    if kind == "toggle":
        j = slot(n, "value", n.value)
        slot(n, "last", False)
        state_slot[id(n)] = j
        b = args[0]
        # flips in the cycle of each rising edge of b: value xor rising-edge
        return (
            f"{local} = (__st[{j}] is not False) != ({b} is not False and __st[{j + 1}] is False)"
        )
    if kind == "true-time":
        j = slot(n, "start", None)
        state_slot[id(n)] = j
        b = args[0]
        return (
            f"{local} = (0.0 if {b} is False else (0.0 if __st[{j}] is None else __t - __st[{j}]))"
        )
    raise AssertionError(f"unknown state element {kind}")


def _state_updates(n: Node, code: dict, j: int) -> list[tuple[int | None, str]]:
    kind, local = n.op, code[id(n)]
    if kind == "previous":
        return [(j, code[id(n.args[0])])]
    if kind == "integrator":
        pair = f"__u{j} = __integrate(__st[{j}], __st[{j + 1}], {code[id(n.args[0])]} * __dt)"
        return [(None, pair), (j, f"__u{j}[0]"), (j + 1, f"__u{j}[1]")]
    if kind == "register":
        return [(j, local)]
    if kind == "latch":
        return [(j, local)]
    if kind in ("rising-edge", "falling-edge"):
        b = code[id(n.args[0])]
        if n.shape:
            return [(j, operators.truth(b, _info(n.args[0])))]
        return [(j, f"({b} is not False)")]
    if kind == "toggle":
        return [(j, local), (j + 1, f"({code[id(n.args[0])]} is not False)")]
    if kind == "true-time":
        b = code[id(n.args[0])]
        return [(j, f"(None if {b} is False else (__t if __st[{j}] is None else __st[{j}]))")]
    raise AssertionError(kind)

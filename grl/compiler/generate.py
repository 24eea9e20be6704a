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
and each line maps back to the node (and source span) it computes.
"""

from __future__ import annotations

import itertools
import linecache
import math
import warnings
from fractions import Fraction

import numpy as np

from grl.errors import RunError
from grl.reader.datum import Symbol
from grl.signals.lifting import run_time_result
from grl.signals.machine import Emission

from . import operators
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
    ) -> None:
        self.fn = fn
        self.source = source
        self.filename = filename
        self.line_nodes = line_nodes
        self.slots = slots
        self.roots = roots  # cell name → index into the values tuple, or (GroupType, [..])
        self.network = network

    def node_at(self, lineno: int) -> Node | None:
        return self.line_nodes.get(lineno)


def _literal(v: object, ns: dict, name: str) -> str:
    if type(v) is bool or v is None:
        return repr(v)
    if type(v) is int or (type(v) is float and math.isfinite(v)):
        return repr(v)
    ns[name] = v
    return name


def _vreduce(op, init, v):
    from grl.scheme.procedures import apply_procedure

    acc = init
    for x in v.tolist():
        acc = apply_procedure(op, (acc, x))
    return run_time_result(acc, "vector-reduce's procedure", True)


def _integrate(s, c, y):
    """One step of Neumaier's compensated sum: (s + y, new compensation)."""
    t = s + y
    if isinstance(t, np.ndarray):
        with np.errstate(invalid="ignore"):
            c = c + np.where(np.abs(s) >= np.abs(y), (s - t) + y, (y - t) + s)
        return t, np.where(np.isfinite(c), c, 0.0)
    if not math.isfinite(t):  # an infinite sum has nothing to compensate
        return t, 0.0
    if abs(s) >= abs(y):
        return t, c + ((s - t) + y)
    return t, c + ((y - t) + s)


def _div(a, b):
    """Scalar `/`: an int when two ints divide evenly (no rationals at run time)."""
    if type(a) is int and type(b) is int and b != 0:
        q, r = divmod(a, b)
        return q if r == 0 else a / b
    if b == 0 and (type(a) is float or type(b) is float):
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(np.divide(float(a), float(b)))  # +inf.0, -inf.0, +nan.0
    return a / b


def _inexact_if_any(pick):
    def op(*xs):
        r = pick(xs)
        return float(r) if any(type(x) is float for x in xs) else r

    return op


def _vref(v, i):
    """`(vector-ref v i)` with Scheme's rule: an exact index inside (no negative ones)."""
    if type(i) is int and 0 <= i < len(v):
        return v[i].item()
    raise RunError(_bad_index("vector-ref", "index", i, f"{i}", len(v)))


def _region(v, start, n, least=0):
    """`(vector-region v start n)`: exactly n elements, or an error (`least` 1 for
    vector-min-region, whose region must not be empty)."""
    if type(start) is int and type(n) is int and 0 <= start and least <= n and start + n <= len(v):
        return v[start : start + n]
    if type(n) is int and n < least:
        raise RunError(
            "vector-min-region: an empty region (length 0) has no minimum"
            if n == 0
            else f"the region's length {n} is negative"
        )
    op = "vector-region" if not least else "vector-min-region"
    if type(start) is not int:
        raise RunError(_bad_index(op, "start", start, "", len(v)))
    if type(n) is not int:
        raise RunError(_bad_index(op, "length", n, "", len(v)))
    raise RunError(_bad_index(op, "start", start, f"{start} to {start + n - 1}", len(v)))


def _region_circular(v, start, n):
    """`(vector-region-circular v start n)` with a start signal (n is a checked constant)."""
    if type(start) is int:
        return np.take(v, np.arange(start, start + n), mode="wrap")
    raise RunError(_bad_index("vector-region-circular", "start", start, "", len(v)))


def _bad_index(op: str, what: str, x: object, span: str, size: int) -> str:
    from grl.reader.printer import write_string

    if type(x) is not int:
        return f"{op}: the {what} must be an exact integer, not {write_string(x)}"
    return (
        f"{op}: elements {span} are out of range for a vector of {size}"
        if what != "index"
        else f"{op}: index {x} is out of range for a vector of {size}"
    )


def _no_rationals(fn):
    """`fn`, with an exact rational result made a float (SPEC §5: run-time values)."""

    def op(*xs):
        r = fn(*xs)
        return float(r) if type(r) is Fraction else r

    return op


def _vmap(fn, *args):
    """`fn` applied element-wise over the vector arguments, scalars broadcast."""
    n = next(len(a) for a in args if isinstance(a, np.ndarray))
    cols = [a.tolist() if isinstance(a, np.ndarray) else [a] * n for a in args]
    return np.array([fn(*xs) for xs in zip(*cols)])


def generate(net: Network, source_name: str = "program") -> StepFunction:
    """Generate and compile the step function of `net`."""
    ns: dict = {
        "__np": np,
        "__m": math,
        "__vreduce": _vreduce,
        "__vmap": _vmap,
        "__integrate": _integrate,
        "__div": _div,
        "__min": _inexact_if_any(min),
        "__max": _inexact_if_any(max),
        "__vref": _vref,
        "__region": _region,
        "__regc": _region_circular,
        "Symbol": Symbol,
    }
    code: dict[int, str] = {}  # node id → expression or local name
    lines = ["def __grl_step(__in, __st, __t, __dt, __cycle):"]
    line_nodes: dict[int, Node] = {}
    slots: list[StateSlot] = []
    updates: list[tuple[int | None, str, Node]] = []
    state_slot: dict[int, int] = {}

    def emit(text: str, node: Node, what: str = "") -> None:
        where = f"  # {node.label}{what}" + (f"  {node.span}" if node.span else "")
        lines.append(f"    {text}{where}")
        line_nodes[len(lines)] = node

    def slot(node: Node, sub: str, init: object) -> int:
        slots.append(StateSlot((node.key, node.op, sub), init, node.label))
        return len(slots) - 1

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
                ns[fn_name] = _no_rationals(fn) if n.op in ("/", "exact", "expt") else fn
            emit(f"{local} = {operators.code(n.op, args, infos, n.shape, fn_name)}", n)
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
    linecache.cache[filename] = (len(source), None, source.splitlines(True), filename)
    with warnings.catch_warnings():  # `5 is not False`: right, but Python warns
        warnings.simplefilter("ignore", SyntaxWarning)
        exec(compile(source, filename, "exec"), ns)
    return StepFunction(ns["__grl_step"], source, filename, line_nodes, slots, roots, net)


def _emit_machines(
    net: Network, lines: list[str], line_nodes: dict, code: dict, state_slot: dict, ns: dict
) -> None:
    """The code of the network's state-machine elements (actions, plans), each family
    emitting its own through an Emission (grl/signals/machine.py)."""
    from grl.scheme.procedures import apply_procedure

    ns["__call"] = apply_procedure  # how an element's code runs a Scheme procedure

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
    return operators.ArgInfo(
        n.vtype, n.shape, n.label, n.value if n.kind == "const" else None, holds_floats(n)
    )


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
        return f"{local} = ({args[0]} if {args[1]} is not False else __st[{j}])"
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

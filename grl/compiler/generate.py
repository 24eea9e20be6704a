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
from collections.abc import Callable
from collections.abc import Set as AbstractSet

import numpy as np

from grl.signals.machine import Code, Emission, Linked
from grl.source import Span

from . import certain, folding, operators, parts, support
from .assemble import assemble
from .assembly import Assembly, Block, Line
from .functions import build, global_index
from .layout import StateLayout, StateSlot
from .network import DELAYED, GroupNode, Network, Node, flatten, holds_floats, scalar
from .step import StepFunction

_counter = itertools.count(1)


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
    slots: list[StateSlot] = []
    state_slot: dict[int, int] = {}

    def slot(node: Node, sub: str, init: object) -> int:
        slots.append(StateSlot((node.key, node.op, sub), init, node.label, node.certain))
        return len(slots) - 1

    folds = folding.folds(net)
    placed, arms = placement(net)
    body, local = body_lines(net.nodes, code, ns, slot, state_slot, folds, placed, arms)
    updates = [
        (j, text, n)
        for n in net.nodes
        if n.kind == "state"
        for j, text in _state_updates(n, code, state_slot[id(n)])
    ]
    # what comes after every signal: next state, aliases, elements
    tail = [Line(text, n, f"{n.label}: next state") for j, text, n in updates if j is None]
    nx = ["None"] * len(slots)
    for j, text, _ in updates:
        if j is not None:
            nx[j] = text
    roots, values = _roots(net, code, tail)
    nx_code = f"[{', '.join(nx)}]"
    if net.machines:
        # a copy of the committed state with the state elements' next values written
        # in: a register (written only by elements and the host) keeps its value unread
        tail.append(Line("    __nx = __st[:]", None, None, raw=True))
        for j, text, n in updates:
            if j is not None and n.op != "register":
                tail.append(Line(f"    __nx[{j}] = {text}", n, None, raw=True))
        _emit_machines(net, tail, code, state_slot, ns, placed, local)
        nx_code = "__nx"
    a = Assembly(StateLayout(slots, state_slot))
    a.ns, a.code, a.tail, a.nx = ns, code, tail, nx_code
    assemble(a, body, values, single=False)  # elements' code: group functions
    a.roots_template = roots
    return install(a, net, source_name, None)


def _roots(
    net: Network, code: dict[int, str], tail: list[Line]
) -> tuple[dict[str, object], list[str]]:
    """Each cell's root (an index into the values the step function returns, or a
    group's type with its fields' roots) and the values' expressions; a named signal
    that is not its node's own line gets one in the tail (an alias)."""
    roots: dict[str, object] = {}
    values: list[str] = []

    def root(x: Node | GroupNode, label: str, span: Span | None) -> object:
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
            tail.append(Line(f"{local} = {expr}", x, label, span=span or False))
            expr = local
        values.append(expr)
        return len(values) - 1

    for name, x in net.cells.items():
        roots[name] = root(x, name, net.spans.get(name))
    return roots, values


def placement(net: Network) -> tuple[dict[int, object], dict]:
    """Where each node is computed (parts.py): only worked out where there is a part."""
    if net.machines or parts.has_arms(net):
        return parts.place(net)
    return {}, {}


def body_lines(
    nodes: list[Node],
    code: dict,
    ns: dict,
    slot,
    state_slot: dict,
    folds: set[int],
    placed: dict[int, object],
    arms: dict[int, tuple],
) -> tuple[list[Line], dict[object, list[Line]]]:
    """The lines of `nodes` at the top of the step function, in evaluation order, with
    an `if` statement for a mux whose arm computes what only that arm reads; and the
    lines of each element's part (a plan state), which its code asks for."""
    blocks = _blocks(nodes, folds, placed, arms)
    body: list[Line] = []
    inner: dict[parts.Arm, list[Line]] = {}  # an arm → its lines, until its `if` is written
    local: dict[object, list[Line]] = {}  # a part of an element's code → its lines
    for n in nodes:
        where = placed.get(id(n), parts.EVERY)
        arm = where if isinstance(where, parts.Arm) else None
        indent = arm.depth + 1 if arm is not None else 1
        if id(n) in blocks:
            lines = _block(n, code, arms[id(n)], inner, indent)
        else:
            text = node_code(n, code, ns, slot, state_slot, folds)
            if text is None:
                continue
            if n.kind == "state" and where is not parts.EVERY:
                code[id(n)] = f"__st[{state_slot[id(n)]}]"  # a register: read where used
                continue
            lines = [Line(text, n, n.label, indent=indent)]
        if where is parts.EVERY:
            body += lines
        elif arm is not None:
            inner.setdefault(arm, []).extend(lines)
        else:
            local.setdefault(where, []).extend(lines)
    if inner:
        raise AssertionError("lines placed in an arm no `if` statement holds")
    return body, local


def _blocks(nodes: list[Node], folds: set[int], placed: dict, arms: dict) -> set[int]:
    """The ids of the muxes written as an `if` statement: those with a line in an arm
    (an inner one first). Such a mux has a line of its own: it does not fold."""
    filled: set[int] = set()  # id(arm) of the arms holding a line
    out: set[int] = set()
    for n in nodes:
        pair = arms.get(id(n))
        if pair is not None and (id(pair[0]) in filled or id(pair[1]) in filled):
            out.add(id(n))
            folds.discard(id(n))
        where = placed.get(id(n))
        if isinstance(where, parts.Arm) and n.kind == "op" and id(n) not in folds:
            filled.add(id(where))
    return out


def _block(n: Node, code: dict, pair: tuple, inner: dict, indent: int) -> list[Line]:
    """A mux as an `if` statement: each arm's own lines, then the mux's value."""
    infos = [arg_info(a) for a in n.args]
    test = operators.test(code[id(n.args[0])], infos[0])
    values = operators.arms([code[id(a)] for a in n.args[1:]], infos[1:], n.shape)
    local = f"s{n.order}"
    out = [Line(f"if {test}:", n, n.label, indent=indent)]
    for arm, value in zip(pair, values):
        if arm.branch == 2:
            out.append(Line("else:", n, n.label, indent=indent))
        out += inner.pop(arm, [])
        out.append(Line(f"{local} = {value}", n, n.label, indent=indent + 1))
    code[id(n)] = local
    return out


def install(
    a: Assembly,
    net: Network,
    source_name: str,
    dirty: set[int] | None,
    roots: dict | None = None,
    dirty_groups: set[int] | None = None,
) -> StepFunction:
    filename = f"<grl step {next(_counter)} {source_name}>"
    head = ["def __grl_step(__in, __st, __t, __dt, __cycle):"]
    fn, source, where = build(a, head, filename, dirty, dirty_groups)
    if dirty is None and net.machines:  # what redefining an element reads (elements.py)
        a.root_ids = frozenset(id(n) for n in flatten(net.cells.values()))
        a.layout.keys()  # (made now, while the slots are the program's)
    if roots is None:  # (a redefinition that moved no value passes the old ones)
        index = global_index(a)
        roots = {name: _reindex(r, index) for name, r in a.roots_template.items()}
    return StepFunction(fn, source, filename, where, a.layout.slots, roots, net, a)


def _reindex(r: object, index: list[int]) -> object:
    if isinstance(r, tuple):
        return (r[0], [_reindex(p, index) for p in r[1]])
    assert isinstance(r, int)  # a cell's index into the values tuple
    return index[r]


def node_code(
    n: Node,
    code: dict,
    ns: dict,
    slot: Callable[[Node, str, object], int],
    state_slot: dict,
    folds: AbstractSet[int] = frozenset(),
) -> str | None:
    """The line computing node `n` (None for a constant or a clock: inlined where read);
    sets `code[id(n)]` to what its readers write for it."""
    local = f"s{n.order}"
    if n.kind == "const":
        code[id(n)] = _literal(n.value, ns, f"__k{n.order}")
        return None
    if n.kind == "clock":
        code[id(n)] = {"time": "__t", "dt": "__dt", "cycle": "__cycle"}[n.op]
        return None
    if n.kind == "input":
        text = f"{local} = __in[{n.index}]"
    elif n.kind == "state":
        text = _state_code(n, local, code, slot, state_slot)
    else:
        args = [code[id(a)] for a in n.args]
        infos = [arg_info(a) for a in n.args]
        fn_name = ""
        if n.fn is not None:
            fn_name = f"__f{n.order}"
            fn = getattr(n.fn, "compute", n.fn)
            ns[fn_name] = support.no_rationals(fn) if n.op in ("/", "exact", "expt") else fn
        expr = operators.code(n.op, args, infos, n.shape, fn_name, n.fn)
        if id(n) in folds:  # a single-use temporary: part of its reader's line (folding.py)
            code[id(n)] = expr
            return None
        text = f"{local} = {expr}"
    code[id(n)] = local
    return text


def _emit_machines(
    net: Network,
    out: list[Line],
    code: dict,
    state_slot: dict,
    ns: dict,
    placed: dict[int, object],
    local: dict[object, list[Line]],
) -> None:
    """The code of the network's state-machine elements (actions, plans), each family
    emitting its own through an Emission (grl/signals/machine.py), each element's
    lines a Block of its own (assemble.py); the lines of the signals only one part
    reads (`local`, parts.py) go where that part asks for them."""
    for f, linked in enumerate(net.machines):
        for name in linked.names():
            out += element_code(net, linked, (f, name), code, state_slot, ns, placed, local)
    if local:
        raise AssertionError("lines placed in a part that did not ask for them")


def element_code(
    net: Network,
    linked: Linked,
    key: tuple[int, str],
    code: dict,
    state_slot: dict,
    ns: dict,
    placed: dict[int, object],
    local: dict[object, list[Line]],
) -> list[Line]:
    """The lines of element `key[1]` of `linked`, one Block; a line `Emission.local`
    handed out comes back as a `Code` whose origin is its Line (its errors name its
    signal)."""
    current_part: list = [parts.EVERY]

    def code_of(sig: object) -> str:
        node = scalar(net.node_of(sig))
        if id(node) not in code:
            return _literal(node.value, ns, f"__k_plan{len(ns)}")
        where = placed.get(id(node), parts.EVERY)
        if where is not parts.EVERY and where is not current_part[0]:
            raise AssertionError(f"{node.label} is read where its placed_reads do not say")
        return code[id(node)]

    def local_lines(part: object) -> list[Code]:
        current_part[0] = part
        return [Code(line.text().strip(), line) for line in local.pop(part, ())]

    def slot_of(sig: object) -> int:
        return state_slot[id(net.node_of(sig))]

    def thunk_name(fn: object) -> str:
        name = f"__thunk{len(ns)}"
        ns[name] = fn
        return name

    emission = Emission(code_of, slot_of, thunk_name, local_lines)
    codes = linked.emit_element(key[1], emission)
    block = Block(key, emission.uses)
    out: list[Line] = []
    current = None  # the part of an element the lines belong to, for errors
    for i, (text, origin) in enumerate(codes):
        if i in emission.located:
            where = emission.located[i]
            current = Node("op", *where) if where is not None else None
        if isinstance(origin, Line):  # a signal's line: errors name the signal
            out.append(Line(text, origin.node, origin.label, raw=True, span=origin.span))
        else:
            out.append(Line(text, current, None, raw=True))
        out[-1].block = block
    return out


def arg_info(n: Node) -> operators.ArgInfo:
    floats = holds_floats(n) or (bool(n.shape) and n.certain == "float")
    const = n.value if n.kind == "const" else None
    nan_free = floats and bool(n.shape) and certain.nan_free(n)
    return operators.ArgInfo(n.vtype, n.shape, n.label, const, floats, n.certain, nan_free)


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
            gate = operators.truth(args[1], arg_info(n.args[1]))
            return f"{local} = __np.where({gate}, {args[0]}, __st[{j}])"
        gate = operators.test(args[1], arg_info(n.args[1]))
        return f"{local} = ({args[0]} if {gate} else __st[{j}])"
    if kind in ("rising-edge", "falling-edge"):
        init = np.zeros(n.shape, dtype=bool) if vec else False
        j = slot(n, "last", init)
        state_slot[id(n)] = j
        b, p = args[0], f"__st[{j}]"
        if vec:
            b = operators.truth(b, arg_info(n.args[0]))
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
            return [(j, operators.truth(b, arg_info(n.args[0])))]
        return [(j, f"({b} is not False)")]
    if kind == "toggle":
        return [(j, local), (j + 1, f"({code[id(n.args[0])]} is not False)")]
    if kind == "true-time":
        b = code[id(n.args[0])]
        return [(j, f"(None if {b} is False else (__t if __st[{j}] is None else __st[{j}]))")]
    raise AssertionError(kind)

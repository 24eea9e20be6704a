"""What each linked node certainly holds at run time: the facts the generator uses to
emit plain Python where Scheme's rules would otherwise need a helper call.

`Node.certain` is "float", "int" (an exact integer, never a boolean), "bool",
"symbol", or None when it is not known; for a vector it is the type of its elements
(a float64, int64 or bool array). The facts follow SPEC's contagion rules (an
operation over exact integers is exact, one with any float argument inexact), the
constants, the inputs' defaults (an input with an inexact default always holds a
float: SPEC §10, `check_input`), the clocks (`time` and `dt` are floats, `cycle` an
exact integer) and the state elements' initial values. What a Scheme procedure or a
plan computes is unknown: None, and the generator keeps its general code for it.
"""

from __future__ import annotations

from .network import DELAYED, Node

NUMBERS = ("float", "int")
CONTAGION = {"+", "-", "*", "min", "max", "clamp"}
"""Exact if every argument is, inexact if any is."""
COMPARE = {"<", ">", "<=", ">=", "=", "zero?", "positive?", "negative?"}
ELEMENT = {"vector-max", "vector-min", "vector-ref", "vector-min-region"}
"""A scalar of the type of the vector's elements."""
FLOAT_MATH = {"exp", "sin", "cos", "tan", "atan"}
"""math.* over scalars, numpy over vectors: floats."""
VECTOR_MATH = {"sqrt", "log", "asin", "acos", "floor"}
"""numpy over vectors gives floats; over scalars the primitive keeps Scheme's rules."""


def infer(nodes: list) -> None:
    """Set `certain` on every node of `nodes` (in evaluation order). A delayed state
    element (previous, integrator) is first taken to hold its initial value's type,
    and made unknown when its input does not agree; a loop through such elements
    settles in a few passes (each pass can only make a fact unknown)."""
    delayed = [n for n in nodes if n.kind == "state" and n.op in DELAYED]
    assumed = {id(n): _state(n, None) for n in delayed}
    while True:
        for n in nodes:
            n.certain = assumed[id(n)] if id(n) in assumed else _certain(n)
        changed = False
        for n in delayed:
            c = _state(n, [a.certain for a in n.args])
            if c != n.certain:
                assumed[id(n)], changed = c, True
        if not changed:
            return


def _of_value(v: object) -> str | None:
    import numpy as np

    from grl.reader.datum import Symbol

    if type(v) is bool:
        return "bool"
    if type(v) is int:
        return "int"
    if type(v) is float:
        return "float"
    if type(v) is Symbol:
        return "symbol"
    if isinstance(v, np.ndarray):
        return {"f": "float", "i": "int", "b": "bool"}.get(v.dtype.kind)
    return None


def _join(kinds: list) -> str | None:
    if not kinds or any(k not in NUMBERS for k in kinds):
        return None
    return "float" if "float" in kinds else "int"


def _certain(n) -> str | None:
    kind = n.kind
    if kind == "const":
        return _of_value(n.value)
    if kind == "input":
        c = _of_value(n.value)
        # an exact number given to an inexact input becomes inexact; an inexact one
        # given to an exact input stays inexact: only floats, booleans and symbols
        return c if c != "int" else None
    if kind == "clock":
        return "int" if n.op == "cycle" else "float"
    args = [a.certain for a in n.args]
    if kind == "state":
        return _state(n, args)
    op = n.op
    vec = bool(n.shape) or any(a.shape for a in n.args)
    if op in CONTAGION:
        return _join(args)
    if op in ("abs", "square"):
        return args[0] if args[0] in NUMBERS else None
    if op in ("vector-region", "vector-region-circular"):
        return args[0]
    if op == "/":
        c = _join(args)
        return "float" if c == "float" or (vec and c is not None) else None
    if op in COMPARE:
        return "bool" if _join(args) is not None else None
    if op == "not":
        return "bool"
    if op == "if":
        then, alt = args[1], args[2]
        return then if then == alt else None
    if op in FLOAT_MATH or (vec and op in VECTOR_MATH):
        return "float" if _join(args) is not None else None
    if op == "inexact" and not vec:
        return "float" if _join(args) is not None else None
    if op in ELEMENT:
        return args[0]
    if op in ("vector-arg-max", "vector-arg-min", "vector-length"):
        return "int"
    if op == "vector":
        return "bool" if args and all(a == "bool" for a in args) else _join(args)
    return None


def _state(n: Node, args: list[str | None] | None) -> str | None:
    op, init = n.op, _of_value(n.value)
    if op in ("rising-edge", "falling-edge", "toggle"):
        return "bool"
    if op == "true-time":
        return "float"  # 0.0, or time minus a time
    if op == "register":
        return None  # what a plan writes
    if op == "integrator":
        # value plus compensation: floats once the initial value is one
        ok = args is None or (args and args[0] in NUMBERS)
        return "float" if init == "float" and ok else None
    # previous, latch: the initial value, then what the input held (args None: the
    # first guess, before the input is known). An exact integer is not relied on: a
    # relink keeps a committed value of the same type and shape, which may be a float
    # where the new initial value is exact
    if init in ("float", "bool", "symbol") and (args is None or (args and args[0] == init)):
        return init
    return None


def nan_free(n) -> bool:
    """Whether vector node `n` certainly holds no NaN: an input of floats (a host's NaN
    is refused, SPEC §10) whose default has none, or a region of one."""
    import numpy as np

    while n.kind == "op" and n.op in ("vector-region", "vector-region-circular") and n.args:
        n = n.args[0]
    if n.kind != "input" or _of_value(n.value) != "float" or not n.shape:
        return False
    return not bool(np.isnan(n.value).any())

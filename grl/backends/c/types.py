"""What each value of a program is in C: its kind (`bool`, `int`: int64_t, `real`:
double, or float under `--float`) and shape, worked out over the linked network;
the C identifiers made from GRL names; C literals. A value the back end cannot hold
(a symbol, a value that is a number in some cycles and a boolean in others, a Scheme
procedure called at run time) is refused here with its signal's location."""

from __future__ import annotations

import math
import re
from typing import NamedTuple

import numpy as np

from grl.compiler.network import DELAYED, Network, Node
from grl.errors import LinkError

NUMBER = ("int", "real")


class Refused(LinkError):
    """A construct the C back end does not compile, located at its signal."""


class CType(NamedTuple):
    kind: str  # "bool", "int" or "real"
    shape: tuple = ()

    @property
    def n(self) -> int:
        return self.shape[0] if self.shape else 0

    def scalar(self) -> CType:
        return CType(self.kind)


def refuse(node: Node | None, what: str) -> Refused:
    label = f" ({node.label})" if node is not None and node.label else ""
    return Refused(f"the C back end cannot compile {what}{label}", getattr(node, "span", None))


def of_value(v: object, node: Node | None) -> CType:
    """The C type of a Python value a node starts with or holds."""
    if isinstance(v, np.ndarray) and v.ndim == 1 and len(v) == 0:
        raise refuse(node, "a vector of no elements (C has no empty arrays)")
    if type(v) is bool or isinstance(v, np.bool_):
        return CType("bool")
    if type(v) is int or isinstance(v, np.integer):
        if not -(2**63) <= int(v) < 2**63:
            raise refuse(node, f"the integer {v}, beyond C's 64 bits")
        return CType("int")
    if type(v) is float or isinstance(v, np.floating):
        return CType("real")
    if isinstance(v, np.ndarray) and v.ndim == 1:
        kind = {"b": "bool", "i": "int", "u": "int", "f": "real"}.get(v.dtype.kind)
        if kind is not None:
            return CType(kind, (len(v),))
    what = "a symbol" if type(v).__name__ == "Symbol" else f"the value {v!r}"
    raise refuse(node, f"{what}: C holds booleans, integers, reals and vectors of them")


def join(a: CType, b: CType) -> CType:
    """The type holding either: an integer and a real are a real; a boolean and a number
    mix only as a number (as the generated Python compares #t with 0)."""
    shape = a.shape or b.shape
    if a.kind == b.kind:
        return CType(a.kind, shape)
    return CType("real", shape)


def numeric(args: list[CType], node: Node, op: str) -> CType:
    if any(t.kind == "bool" for t in args):
        raise refuse(node, f"({op} ...) of a boolean")
    shape = next((t.shape for t in args if t.shape), ())
    kind = "int" if args and all(t.kind == "int" for t in args) else "real"
    return CType(kind, shape)


_ARITH = {"+", "-", "*", "abs", "min", "max", "square", "clamp"}
_REAL = {"sqrt", "exp", "log", "sin", "cos", "tan", "asin", "acos", "atan", "inexact", "/"}
_ROUNDING = {"floor", "ceiling", "round", "truncate"}
_TESTS = {"=", "<", ">", "<=", ">=", "zero?", "positive?", "negative?", "not"}
_INTEGER = {"quotient", "remainder", "modulo", "even?", "odd?"}
_ELEMENT = {"vector-max", "vector-min", "vector-ref", "vector-min-region"}
FOLDS = ("+", "*", "min", "max")


def infer(net: Network, visible: set[int], reals: set[int]) -> dict[int, CType]:
    """id(node) → its C type, for every node of `net` (in order: each after its args);
    `visible`: the ids of the nodes a named signal shows; `reals`: the registers that
    start as integers but are written reals (reals, then). A `previous` takes its
    initial value's type (its signal may read it back: a counter), made a real when its
    signal is one."""
    reals = set(reals)
    while True:
        types = _typed(net, visible, reals)
        widen = set()
        for n in net.nodes:
            if n.kind == "state" and n.op == "previous":
                t, arg = types[id(n)], types[id(n.args[0])]
                if (t.kind == "bool") != (arg.kind == "bool"):
                    raise refuse(
                        n, "(previous ...) whose initial value and signal mix booleans and numbers"
                    )
                if t.kind == "int" and arg.kind == "real":
                    widen.add(id(n))
        if not widen:
            return types
        reals |= widen


def _typed(net: Network, visible: set[int], reals: set[int]) -> dict[int, CType]:
    types: dict[int, CType] = {}

    def of(n: Node) -> CType:
        if id(n) not in types:  # a node outside the order: a state element's constant
            delayed = n.kind == "state" and n.op in DELAYED
            t = _infer(n, [] if delayed else [of(a) for a in n.args], visible)
            if t.shape == (0,):  # (vector-region v i 0) as well as (vector)
                raise refuse(n, "a vector of no elements (C has no empty arrays)")
            types[id(n)] = CType("real", t.shape) if id(n) in reals else t
        return types[id(n)]

    for n in net.nodes:
        for a in n.args:
            of(a)
        of(n)
    return types


def _infer(n: Node, args: list[CType], visible: set[int]) -> CType:
    if n.kind in ("const", "input"):
        return of_value(n.value, n)
    if n.kind == "clock":
        return CType("int" if n.op == "cycle" else "real")
    if n.kind == "state":
        return _state(n, args)
    op = n.op
    if op == "call":
        raise refuse(n, "a Scheme procedure called at run time")
    if op in _ARITH:
        return numeric(args, n, op)
    if op in _REAL:
        return CType("real", numeric(args, n, op).shape)
    if op in _ROUNDING:
        return numeric(args, n, op)
    if op in _TESTS:
        if op != "not":
            numeric(args, n, op)
        return CType("bool", next((t.shape for t in args if t.shape), ()))
    if op in _INTEGER:
        t = numeric(args, n, op)
        if t.kind != "int" or t.shape:
            raise refuse(n, f"({op} ...) of a real or a vector (C computes it on integers)")
        return CType("bool") if op.endswith("?") else t
    if op == "expt":
        t = numeric(args, n, op)
        e = n.args[1]
        small = e.kind == "const" and type(e.value) is int and 0 <= e.value <= 64
        if t.kind == "int" and not small:
            t = CType("real", t.shape)
        return t
    if op == "exact":
        t = numeric(args, n, op)
        if t.kind != "int":
            raise refuse(n, "(exact ...) of a real (its result may be a ratio)")
        return t
    if op in ("eq?", "eqv?", "equal?"):
        if args[0].shape or args[1].shape:
            raise refuse(n, f"({op} ...) of a vector")
        return CType("bool")
    if op == "if":
        if args[1].kind == "bool" and args[2].kind == "bool":
            return CType("bool", next((t.shape for t in args if t.shape), ()))
        if "bool" in (args[1].kind, args[2].kind) and id(n) in visible:
            # #t/#f beside a number inside a computation (an arbitration's (if a a 0) > 0)
            # is a number; a named signal that shows either cannot be one C type
            raise refuse(n, "a signal that is a number in some cycles and a boolean in others")
        t = join(args[1], args[2])
        return CType(t.kind, args[0].shape or t.shape)
    if op in _ELEMENT:
        if op == "vector-ref" and args[1].kind != "int":
            raise refuse(n, "(vector-ref ...) with an index that is not an exact integer")
        return args[0].scalar()
    if op in ("vector-length", "vector-arg-max", "vector-arg-min"):
        return CType("int")
    if op in ("vector-region", "vector-region-circular"):
        if args[1].kind != "int":
            raise refuse(n, f"({op} ...) with a start that is not an exact integer")
        return CType(args[0].kind, n.shape)
    if op == "vector":
        if not args:
            raise refuse(n, "a vector of no elements (C has no empty arrays)")
        t = args[0].scalar()
        for a in args[1:]:
            t = join(t, a)
        return CType(t.kind, (len(args),))
    if op == "vector-reduce":
        from grl.compiler.operators import numpy_fold

        if numpy_fold(n.fn) is None:
            raise refuse(n, "(vector-reduce ...) of a procedure other than + * min max")
        return numeric([args[0], args[1].scalar()], n, op)
    raise refuse(n, f"the operator {op}")


def _state(n: Node, args: list[CType]) -> CType:
    op = n.op
    if op in ("rising-edge", "falling-edge", "toggle"):
        if n.shape:
            raise refuse(n, f"({op} ...) of a vector")
        return CType("bool")
    if op == "true-time":
        return CType("real")
    init = of_value(n.value, n) if n.value is not None else None
    if op == "integrator":
        if n.shape:
            raise refuse(n, "(integrator ...) of a vector")
        return CType("real")
    if op in ("register", "previous"):  # its signal's type is checked after (infer)
        assert init is not None
        return CType(init.kind, n.shape)
    # latch: the initial value's type and the signal's
    t = args[0] if init is None else join(init, args[0])
    if t.kind != (init or t).kind and "bool" in (t.kind, args[0].kind, getattr(init, "kind", "")):
        raise refuse(n, f"({op} ...) whose initial value and signal mix booleans and numbers")
    return CType(t.kind, n.shape)


# --- names and literals -----------------------------------------------------------------

_C_WORDS = set(
    "auto break case char const continue default do double else enum extern float for goto "
    "if inline int long register restrict return short signed sizeof static struct switch "
    "typedef union unsigned void volatile while bool true false".split()
)


def identifier(name: str) -> str:
    """A C identifier for a GRL name, the same every time: `blocked?` → `blocked_p`,
    `set-speed!` → `set_speed_x`, `a->b` → `a_to_b`, other characters `_`."""
    text = name.replace("->", "_to_").replace("?", "_p").replace("!", "_x")
    text = re.sub(r"[^A-Za-z0-9_]", "_", text)
    if not text or text[0].isdigit():
        text = "_" + text
    return text + "_" if text in _C_WORDS else text


def unique(names: list[str]) -> list[str]:
    """`names` made distinct: a later repeat gets _2, _3, ..."""
    seen: dict[str, int] = {}
    out = []
    for name in names:
        k = seen.get(name, 0) + 1
        seen[name] = k
        out.append(name if k == 1 else f"{name}_{k}")
    return out


def comment(text: object) -> str:
    """`text` (a GRL name, a file's path) as it may stand in a C comment: no `*/` to end
    it early, no `/*` for -Wcomment to refuse."""
    return str(text).replace("*/", "* /").replace("/*", "/ *")


def literal(v: object, kind: str, single: bool) -> str:
    """The C literal of a scalar constant as type `kind` (`single`: reals are float)."""
    if kind == "bool":
        return "true" if v else "false"
    if kind == "int":
        i = int(v)  # type: ignore[call-overload]
        if i == -(2**63):  # 9223372036854775808 is no int64_t: its negation is not either
            return "INT64_MIN"
        return str(i) if -(2**31) < i < 2**31 else f"INT64_C({i})"
    x = float(v)  # type: ignore[arg-type]
    # NAN and INFINITY are floats in C99: as grl_real, no promotion where reals are double
    if math.isnan(x):
        return "(grl_real)NAN"
    if math.isinf(x):
        return "(grl_real)INFINITY" if x > 0 else "(-(grl_real)INFINITY)"
    text = repr(x)
    if "." not in text and "e" not in text:
        text += ".0"
    return f"{text}f" if single else text

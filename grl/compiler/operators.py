"""Run-time operators: each primitive's result type and shape, and its Python code.

`infer(op, args)` gives (vtype, shape) of a computed node from its arguments'
(vtype is "number", "bool", "symbol" or "any"; shape () for a scalar, (n,) for a
vector) or raises LinkError on a clash. `code(node, args)` gives the Python
expression that computes it from the argument expressions; operators without an
inline form call the primitive's own Python function every cycle.
"""

from __future__ import annotations

from grl.errors import LinkError
from grl.signals.lifting import INT64_MAX, INT64_MIN, MAX_VECTOR_LENGTH, short_integer
from grl.signals.optypes import ARITHMETIC, COMPARISONS, NODE_ARITY, PREDICATES, REDUCERS

MATH = {"sqrt", "exp", "log", "sin", "cos", "tan", "asin", "acos", "atan", "floor"}
"""Inline with numpy over vectors. Over scalars only INLINE_MATH is inline: sqrt, log,
asin, acos and floor keep Scheme's exactness and domain rules ((sqrt 4) is 2, (floor 2.5)
is 2.0, (log 0) is -inf.0), so they call the primitive."""
INLINE_MATH = {"exp", "sin", "cos", "tan", "atan"}
NUMBERS = ("float", "int")
INTEGER_OPS = {"quotient", "remainder", "modulo", "even?", "odd?"}
"""Integers in: a constant such as 0.5 or +nan.0 can be refused when linking."""


class ArgInfo:
    """What the inference needs to know of an argument."""

    __slots__ = ("vtype", "shape", "label", "const", "floats", "certain", "nan_free")

    def __init__(
        self,
        vtype: str,
        shape: tuple,
        label: str,
        const: object = None,
        floats: bool = False,
        certain: str | None = None,
        nan_free: bool = False,
    ) -> None:
        self.vtype = vtype
        self.shape = shape
        self.label = label
        self.const = const
        self.floats = floats  # known to hold floats: float() beats .item()
        self.certain = certain  # what it certainly holds (certain.py), None: unknown
        self.nan_free = nan_free  # a vector of floats that holds no NaN


def arity(op: str) -> tuple[int, int | None]:
    """(fewest, most) arguments of operator `op` as a network node; most None: any."""
    if op in NODE_ARITY:
        return NODE_ARITY[op]
    from grl.scheme.primitives import PRIMITIVES

    prim = PRIMITIVES.get(op)
    return getattr(prim, "arity", (0, None))


def _check_count(op: str, args: list[ArgInfo]) -> None:
    lo, hi = arity(op)
    n = len(args)
    if n < lo or (hi is not None and n > hi):
        want = f"exactly {lo}" if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}"
        raise LinkError(f"{op}: wrong number of arguments: expected {want}, got {n}")


def _number(op: str, a: ArgInfo, what: str = "") -> None:
    if a.vtype in ("bool", "symbol"):
        raise LinkError(f"{op}: type clash: {what}{a.label} is a {a.vtype}, not a number")


def _vector(op: str, v: ArgInfo, nonempty: bool = False) -> None:
    if not v.shape:
        what = "a scalar" if v.vtype != "symbol" else "a symbol"
        raise LinkError(f"{op}: expected a vector signal, but {v.label} is {what}")
    if nonempty and v.shape[0] == 0:
        raise LinkError(f"{op}: {v.label} is an empty vector")


def _index(op: str, a: ArgInfo, what: str) -> None:
    """An index or length: a scalar number, and an exact integer if it is constant."""
    if a.shape:
        raise LinkError(f"{op}: the {what} {a.label} is a vector, not an index")
    _number(op, a, f"the {what} ")
    if a.const is not None and type(a.const) is not int:
        raise LinkError(f"{op}: the {what} must be an exact integer, not {a.label}")
    if a.floats:
        raise LinkError(
            f"{op}: the {what} {a.label} is an inexact number (an input with an "
            f"inexact default); an index is an exact integer: (exact (round "
            f"{a.label}))"
        )


def _check_index(op: str, v: ArgInfo, start: ArgInfo, n: object) -> None:
    """A constant index (and length n) must fall inside the vector."""
    if type(start.const) is not int or (n is not None and type(n) is not int):
        return
    end = start.const + (n or 0) if n else start.const + 1
    if start.const < 0 or end > v.shape[0]:
        what = f"{start.const}" if not n else f"{start.const} to {end - 1}"
        raise LinkError(
            f"{op}: index {what} is out of range for {v.label}, which has {v.shape[0]} elements"
        )


def _check_length(op: str, v: ArgInfo, n: object, label: str) -> None:
    """A constant region length: at least 0 and at most the vector's length (a longer
    circular region would only repeat elements, and could be made huge by a typo)."""
    if type(n) is not int:
        return
    if n < 0:
        raise LinkError(f"{op}: the length must be at least 0, not {label}")
    if n > v.shape[0]:
        raise LinkError(
            f"{op}: the length {label} is longer than {v.label}, which has {v.shape[0]} elements"
        )


def _element(op: str, a: ArgInfo, what: str) -> None:
    """A constant that numpy would have to hold as a vector element."""
    if type(a.const) is int and not INT64_MIN <= a.const <= INT64_MAX:
        raise LinkError(
            f"{op}: the exact integer {short_integer(a.const)} is too large "
            f"{what} (exact integers in vectors have at most 64 bits; write it "
            "inexact, e.g. 1e20)"
        )


def broadcast(op: str, args: list[ArgInfo]) -> tuple:
    shape: tuple = ()
    first = None
    for a in args:
        if a.shape:
            if shape and a.shape != shape:
                raise LinkError(
                    f"{op}: vectors of different lengths: {first.label} has "
                    f"{shape[0]} elements, {a.label} has {a.shape[0]}"
                )
            shape, first = a.shape, first or a
    if shape:
        for a in args:
            _element(op, a, "for vector arithmetic")
    return shape


def infer(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    """(vtype, shape) of `op` applied to `args`; a LinkError for a wrong number or
    kind of arguments (never another exception: this is where user mistakes end)."""
    _check_count(op, args)
    if op in ARITHMETIC or op in COMPARISONS:
        for a in args:
            _number(op, a)
            if op in INTEGER_OPS and type(a.const) is float and not a.const.is_integer():
                raise LinkError(f"{op}: expected an integer, but {a.label} is not one")
        return ("number" if op in ARITHMETIC else "bool"), broadcast(op, args)
    if op in PREDICATES:
        return "bool", broadcast(op, args) if op == "not" else ()
    if op == "if":
        test, then, alt = args
        shape = broadcast("if", [test, then, alt])
        for arm in (then, alt):
            if shape and arm.vtype == "symbol":
                raise LinkError(
                    f"if: the arm {arm.label} is a symbol, but the other arm "
                    "or the test is a vector (vectors hold numbers or booleans)"
                )
        vtype = then.vtype if then.vtype == alt.vtype else "any"
        return vtype, shape
    if op in REDUCERS:
        v = args[-1] if op == "vector-reduce" else args[0]
        _vector(
            op, v, nonempty=op in ("vector-max", "vector-min", "vector-arg-max", "vector-arg-min")
        )
        if op == "vector-ref":
            _index(op, args[1], "index")
            _check_index(op, v, args[1], 0)
        if op == "vector-min-region":
            _index(op, args[1], "start")
            _index(op, args[2], "length")
            if args[2].const == 0 and type(args[2].const) is int:
                raise LinkError(
                    f"vector-min-region: an empty region (length 0) of {v.label} has no minimum"
                )
            _check_length(op, v, args[2].const, args[2].label)
            _check_index(op, v, args[1], args[2].const)
        if op == "vector-reduce" and args[0].shape:
            raise LinkError(
                f"vector-reduce: the initial value {args[0].label} is a vector; "
                "a fold gives a scalar"
            )
        # an element of a vector of booleans is a boolean
        if op in ("vector-ref", "vector-max", "vector-min", "vector-min-region"):
            return v.vtype, ()
        return REDUCERS[op], ()
    if op in ("vector-region", "vector-region-circular"):
        v, start, n = args
        _vector(op, v)
        _index(op, start, "start")
        if type(n.const) is not int or n.shape:
            raise LinkError(f"{op}: the length must be a constant integer >= 0, not {n.label}")
        _check_length(op, v, n.const, n.label)
        if op == "vector-region":
            _check_index(op, v, start, n.const)
        return v.vtype, (n.const,)
    if op == "vector":
        if len(args) > MAX_VECTOR_LENGTH:
            raise LinkError(
                f"vector: {len(args):,} elements are too many for a signal: a vector "
                f"signal holds at most {MAX_VECTOR_LENGTH:,}"
            )
        for a in args:
            if a.shape:
                raise LinkError(f"vector: the element {a.label} is itself a vector")
            if a.vtype == "symbol":
                raise LinkError(
                    f"vector: the element {a.label} is a symbol (vectors hold numbers or booleans)"
                )
            _element(op, a, "for a vector element")
        types = {a.vtype for a in args} - {"any"}
        if len(types) > 1:
            raise LinkError("vector: type clash: the elements mix " + " and ".join(sorted(types)))
        return (types.pop() if types else "number"), (len(args),)
    return "any", ()


def test(expr: str, info: ArgInfo) -> str:
    """A scalar test by Scheme's rule (only #f is false): a plain truth test when the
    test is certainly a boolean."""
    return expr if info.certain == "bool" else f"{expr} is not False"


def _inexact(args: list[str], infos: list[ArgInfo]) -> tuple[list[str], bool]:
    """The arguments of a min, max or clamp over numbers of known exactness, and
    whether its result must be made a float: inexact if any argument is, with exact
    constants written as floats (their comparisons are the same) so no float() is
    needed unless a signal argument is exact."""
    if not any(i.certain == "float" for i in infos):
        return args, False
    out, wrap = [], False
    for a, i in zip(args, infos):
        if i.certain == "int" and type(i.const) is int and abs(i.const) <= 2**53:
            a = repr(float(i.const))
        elif i.certain == "int":
            wrap = True
        out.append(a)
    return out, wrap


def arms(args: list[str], infos: list[ArgInfo], shape: tuple) -> list[str]:
    """The two arms of a choice by a scalar test: a scalar arm of a vector choice is
    made a vector of the choice's shape."""
    return [a if not shape or i.shape else f"__np.full({shape}, {a})" for a, i in zip(args, infos)]


def truth(expr: str, info: ArgInfo) -> str:
    """A vector test as numpy booleans, by Scheme's rule: only #f is false."""
    if info.vtype == "bool":
        return expr
    return f"__np.ones({info.shape}, dtype=bool)"


NUMPY_FOLDS = {"+": "__vsum", "*": "__vprod", "min": "__vmin", "max": "__vmax"}
"""The support function of a vector-reduce whose procedure is one of these primitives
(the procedure object itself, not another procedure of the same name): the same left
fold, computed by numpy (support.py)."""


def numpy_fold(fn: object) -> str | None:
    """The support function computing `(vector-reduce fn init v)`, or None: `fn` is
    then a procedure the fold calls for each element."""
    from grl.scheme.primitives import PRIMITIVES

    for name, support in NUMPY_FOLDS.items():
        if fn is PRIMITIVES.get(name):
            return support
    return None


def code(
    op: str,
    args: list[str],
    infos: list[ArgInfo],
    shape: tuple,
    fn_name: str,
    fn: object = None,
) -> str:
    """The Python expression for `op` applied to argument expressions `args` (`fn`: the
    node's procedure, `fn_name` what the code calls it)."""
    vec = bool(shape) or any(i.shape for i in infos)
    n = len(args)
    if op in ("+", "*") and n >= 1:
        return "(" + f" {op} ".join(args) + ")"
    if op == "-":
        return f"(-{args[0]})" if n == 1 else "(" + " - ".join(args) + ")"
    if op == "/" and n == 2:
        # scalars: exact when it divides evenly, as constant folding is; by a nonzero
        # float constant Python's / is exactly that (a float, no division by zero)
        if vec or (type(infos[1].const) is float and infos[1].const != 0):
            return f"({args[0]} / {args[1]})"
        return f"__div({args[0]}, {args[1]})"
    if op in ("<", ">", "<=", ">=", "=") and n == 2:
        py = "==" if op == "=" else op
        return f"({args[0]} {py} {args[1]})"
    if op in ("<", ">", "<=", ">=", "=") and not vec and n > 2:
        py = "==" if op == "=" else op
        return "(" + f" {py} ".join(args) + ")"
    if op == "not":
        if not vec:
            return f"(not {args[0]})" if infos[0].certain == "bool" else f"({args[0]} is False)"
        if infos[0].vtype == "bool":
            return f"__np.logical_not({args[0]})"
        return f"__np.zeros({shape}, dtype=bool)"  # no number is #f
    if op == "if":
        if infos[0].shape:
            return f"__np.where({truth(args[0], infos[0])}, {args[1]}, {args[2]})"
        then, alt = arms(args[1:], infos[1:], shape)
        return f"({then} if {test(args[0], infos[0])} else {alt})"
    if op in ("min", "max") and n >= 1:
        if vec:
            fn = "__np.minimum" if op == "min" else "__np.maximum"
            out = args[0]
            for a in args[1:]:
                out = f"{fn}({out}, {a})"
            return out
        if n == 1 or not all(i.certain in NUMBERS for i in infos):
            return f"__{op}({', '.join(args)})"  # inexact if any argument is
        args, wrap = _inexact(args, infos)
        if n == 2:  # builtin min's rule: the first unless the second is less
            a, b = args
            out = f"({b} if {b} {'<' if op == 'min' else '>'} {a} else {a})"
        else:
            out = f"{op}({', '.join(args)})"
        return f"float({out})" if wrap else out
    if op == "abs":
        return f"abs({args[0]})"
    if op == "square":
        return f"({args[0]} * {args[0]})"
    if (
        op == "expt"
        and n == 2
        and (vec or (type(infos[1].const) is int and abs(infos[1].const) <= 64))
    ):
        # a signal exponent calls the primitive: it refuses an exact result of
        # millions of digits, which ** would compute for minutes
        return f"({args[0]} ** {args[1]})"
    if op == "clamp":
        if vec:
            return f"__np.clip({args[0]}, {args[1]}, {args[2]})"
        lo, hi = infos[1].const, infos[2].const
        if all(i.certain in NUMBERS for i in infos):
            (x, lo_, hi_), wrap = _inexact(args, infos)
            if type(lo) in (int, float) and type(hi) in (int, float) and lo <= hi:
                out = f"({lo_} if {x} < {lo_} else ({hi_} if {x} > {hi_} else {x}))"
            else:  # (min (max x lo) hi), each with builtin min's rule
                out = f"({hi_} if {hi_} < (__m := ({lo_} if {lo_} > {x} else {x})) else __m)"
            return f"float({out})" if wrap else out
        if type(lo) is float and type(hi) is float:  # float bounds: the result is inexact
            x, lo_, hi_ = args
            return f"float({lo_} if {x} < {lo_} else ({hi_} if {x} > {hi_} else {x}))"
        return f"__min(__max({args[0]}, {args[1]}), {args[2]})"
    if op == "zero?":
        return f"({args[0]} == 0)"
    if op == "positive?":
        return f"({args[0]} > 0)"
    if op == "negative?":
        return f"({args[0]} < 0)"
    if op in MATH and n == 1 and vec:
        return f"__np.{op}({args[0]})"
    if op in INLINE_MATH and n == 1:
        return f"__m.{op}({args[0]})"
    if op == "inexact" and not vec:
        return f"float({args[0]})"
    if op in ("vector-max", "vector-min"):
        # .item() costs ~1 us on a numpy scalar; float() a tenth of that, but is only
        # right when the elements are known to be floats (an int vector stays exact)
        reduce = f"{args[0]}.{op[7:]}()"
        if infos[0].nan_free:
            # Python's min over the elements as floats: a third of numpy's cost on short
            # vectors, and the same number unless it is a zero, whose sign numpy's
            # reduction may choose otherwise: then numpy's answer
            return f"(__x if (__x := {op[7:]}({args[0]}.tolist())) != 0.0 else float({reduce}))"
        return f"float({reduce})" if infos[0].floats else f"{reduce}.item()"
    if op == "vector-arg-max":
        return f"int({args[0]}.argmax())"
    if op == "vector-arg-min":
        return f"int({args[0]}.argmin())"
    if op == "vector-ref":
        if type(infos[1].const) is int:  # a constant index was checked at link time
            return f"{args[0]}.item({args[1]})"
        return f"__vref({args[0]}, {args[1]})"
    if op == "vector-length":
        return str(infos[0].shape[0])
    if op == "vector-region":
        start = infos[1].const
        if type(start) is int:  # constant start and length were checked at link time
            return f"{args[0]}[{start}:{start + infos[2].const}]"
        return f"__region({args[0]}, {args[1]}, {args[2]})"
    if op == "vector-region-circular":
        if type(infos[1].const) is not int:  # a start signal: an exact integer or an error
            return f"__regc({args[0]}, {args[1]}, {args[2]})"
        return f"__np.take({args[0]}, __np.arange({args[1]}, {args[1]} + {args[2]}), mode='wrap')"
    if op == "vector-min-region":
        reduce = f"__region({args[0]}, {args[1]}, {args[2]}, 1).min()"
        return f"float({reduce})" if infos[0].floats else f"{reduce}.item()"
    if op == "vector":
        return f"__np.array([{', '.join(args)}])"
    if op == "vector-reduce":
        fold = numpy_fold(fn)
        if fold is not None:
            return f"{fold}({args[0]}, {args[1]})"
        return f"__vreduce({fn_name}, {args[0]}, {args[1]})"
    if vec and op != "call":
        # element-wise, with Python scalars; the result array gets a plain dtype
        return f"__vmap({fn_name}, {', '.join(args)})"
    return f"{fn_name}({', '.join(args)})"

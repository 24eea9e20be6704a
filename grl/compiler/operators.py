"""Run-time operators: one table entry per operator, the only place one is defined.

An entry (`Operator`) holds everything the compiler knows of its operator:

- `name`: the Scheme primitive it is (a node's `op`);
- `arity`: (fewest, most) inputs of its network node, most None for any; None when
  they are the primitive's own arguments (`arity(op)`);
- `infer(op, args)`: the (vtype, shape) of its node from what is known of its inputs
  (`ArgInfo`: vtype "number", "bool", "symbol" or "any"; shape () for a scalar, (n,)
  for a vector), or a LinkError for a clash (the checks it may share: argtypes.py);
- `code(c)`: the Python expression computing it from its inputs' expressions (`Code`:
  the arguments, what is known of them, the result's shape, the node's procedure), or
  None where it has no inline form: the code then calls the primitive every cycle
  (`Code.call`, element-wise over vectors);
- `compute`: for an operator that is not yet a Scheme primitive, the Python function
  computing it; `add` makes it the Scheme procedure `name` (applied to constants it
  computes at once, applied to a signal it builds one), `remove` takes it away again.
  The primitives of grl.scheme (+, sqrt, vector-ref, ...) have their own.

An operator the table does not hold (any other Scheme primitive applied to a signal)
is computed by calling its primitive, with the primitive's arity and an "any" result.
So adding a run-time operator is one `add(Operator(...))` (docs/architecture.md,
"Adding a run-time operator"). `infer(op, args)` and `code(...)` are what the linker
(typecheck.py) and the generator (generate.py) ask.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

from grl.errors import LinkError
from grl.signals.lifting import MAX_VECTOR_LENGTH

from .argtypes import (
    ArgInfo,
    broadcast,
    check_index,
    check_length,
    element,
    index,
    number,
    vector,
)

__all__ = ["OPERATORS", "ArgInfo", "Code", "Operator", "add", "arity", "code", "infer", "remove"]

NUMBERS = ("float", "int")


class Code(NamedTuple):
    """What an entry's `code` is given: the node's operator, its arguments' expressions
    and what is known of them, the shape of its result, its procedure (`fn`) and the
    name the code calls it by (`fn_name`)."""

    op: str
    args: list[str]
    infos: list[ArgInfo]
    shape: tuple
    fn_name: str
    fn: object

    @property
    def vec(self) -> bool:
        """Whether the result or an argument is a vector."""
        return bool(self.shape) or any(i.shape for i in self.infos)

    def call(self) -> str:
        """The primitive called every cycle: element-wise over vectors, with Python
        scalars (the result array gets a plain dtype)."""
        if self.vec and self.op != "call":
            return f"__vmap({self.fn_name}, {', '.join(self.args)})"
        return f"{self.fn_name}({', '.join(self.args)})"


class Operator(NamedTuple):
    """One run-time operator: its name, node arity, type inference, code and (for one
    that is not a Scheme primitive yet) the Python function computing it."""

    name: str
    arity: tuple[int, int | None] | None
    infer: Callable[[str, list[ArgInfo]], tuple[str, tuple]]
    code: Callable[[Code], str | None] | None = None
    compute: Callable | None = None


_make_code = tuple.__new__

OPERATORS: dict[str, Operator] = {}
"""The run-time operators by name, in the order they were added."""


def add(op: Operator) -> Operator:
    """Add `op` to the table (a name already there is refused); with `compute`, make it
    the Scheme procedure `op.name` of the interpreters made from now on, lifting onto
    signals (a primitive of that name is refused)."""
    from grl.scheme.primitives import PRIMITIVES, runtime_primitive

    if op.name in OPERATORS:
        raise ValueError(f"run-time operator {op.name} is already defined")
    if op.compute is not None:
        if op.name in PRIMITIVES:
            raise ValueError(f"{op.name} is already a Scheme procedure")
        if op.arity is None:
            raise ValueError(f"run-time operator {op.name}: its compute needs an arity")
        lo, hi = op.arity
        # any_type: a signal among the arguments is looked for before `compute` sees them
        runtime_primitive(op.name, lo, hi, any_type=True)(op.compute)
    OPERATORS[op.name] = op
    return op


def remove(name: str) -> None:
    """Take operator `name` out of the table, and its Scheme procedure if `add` made
    it (another primitive is then called every cycle, as any)."""
    from grl.scheme.primitives import PRIMITIVES

    op = OPERATORS.pop(name)
    if op.compute is not None:
        PRIMITIVES.pop(name, None)


def arity(op: str) -> tuple[int, int | None]:
    """(fewest, most) arguments of operator `op` as a network node; most None: any."""
    entry = OPERATORS.get(op)
    if entry is not None and entry.arity is not None:
        return entry.arity
    from grl.scheme.primitives import PRIMITIVES

    prim = PRIMITIVES.get(op)
    return getattr(prim, "arity", (0, None))


def _check_count(op: str, args: list[ArgInfo]) -> None:
    lo, hi = arity(op)
    n = len(args)
    if n < lo or (hi is not None and n > hi):
        want = f"exactly {lo}" if lo == hi else f"at least {lo}" if hi is None else f"{lo} to {hi}"
        raise LinkError(f"{op}: wrong number of arguments: expected {want}, got {n}")


def infer(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    """(vtype, shape) of `op` applied to `args`; a LinkError for a wrong number or
    kind of arguments (never another exception: this is where user mistakes end)."""
    _check_count(op, args)
    entry = OPERATORS.get(op)
    if entry is None:
        return "any", ()
    return entry.infer(op, args)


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
    c = _make_code(Code, (op, args, infos, shape, fn_name, fn))  # (NamedTuple's __new__, faster)
    entry = OPERATORS.get(op)
    out = entry.code(c) if entry is not None and entry.code is not None else None
    return c.call() if out is None else out


# --- what the entries share ------------------------------------------------------------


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


# --- type inference --------------------------------------------------------------------


def numeric(result: str, integers: bool = False) -> Callable:
    """The inference of an element-wise operator over numbers, giving `result`
    ("number" or "bool"); `integers`: a constant such as 0.5 or +nan.0 is refused."""

    def infer_numeric(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
        for a in args:
            number(op, a)
            if integers and type(a.const) is float and not a.const.is_integer():
                raise LinkError(f"{op}: expected an integer, but {a.label} is not one")
        return result, broadcast(op, args)

    return infer_numeric


def _infer_not(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    return "bool", broadcast(op, args)


def _infer_equivalence(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    return "bool", ()


def _infer_any(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    return "any", ()


def _infer_if(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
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


def reducer(result: str | None, nonempty: bool = False, check: Callable | None = None):
    """The inference of an operator giving a scalar of a vector (its first argument):
    `result` the type, None for the type of the vector's elements (an element of a
    vector of booleans is a boolean); `nonempty`: an empty vector is refused; `check`:
    the operator's own checks of its other arguments, given (op, vector, args)."""

    def infer_reducer(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
        v = args[0]
        vector(op, v, nonempty=nonempty)
        if check is not None:
            check(op, v, args)
        return (v.vtype if result is None else result), ()

    return infer_reducer


def _check_ref(op: str, v: ArgInfo, args: list[ArgInfo]) -> None:
    index(op, args[1], "index")
    check_index(op, v, args[1], 0)


def _check_min_region(op: str, v: ArgInfo, args: list[ArgInfo]) -> None:
    index(op, args[1], "start")
    index(op, args[2], "length")
    if args[2].const == 0 and type(args[2].const) is int:
        raise LinkError(
            f"vector-min-region: an empty region (length 0) of {v.label} has no minimum"
        )
    check_length(op, v, args[2].const, args[2].label)
    check_index(op, v, args[1], args[2].const)


def _infer_reduce(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    vector(op, args[-1])  # the node holds (init, vector), its procedure aside
    if args[0].shape:
        raise LinkError(
            f"vector-reduce: the initial value {args[0].label} is a vector; a fold gives a scalar"
        )
    return "any", ()


def _infer_region(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
    v, start, n = args
    vector(op, v)
    index(op, start, "start")
    if type(n.const) is not int or n.shape:
        raise LinkError(f"{op}: the length must be a constant integer >= 0, not {n.label}")
    check_length(op, v, n.const, n.label)
    if op == "vector-region":
        check_index(op, v, start, n.const)
    return v.vtype, (n.const,)


def _infer_vector(op: str, args: list[ArgInfo]) -> tuple[str, tuple]:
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
        element(op, a, "for a vector element")
    types = {a.vtype for a in args} - {"any"}
    if len(types) > 1:
        raise LinkError("vector: type clash: the elements mix " + " and ".join(sorted(types)))
    return (types.pop() if types else "number"), (len(args),)


# --- code ------------------------------------------------------------------------------


def _sum_product(c: Code) -> str | None:
    if not c.args:
        return None
    return "(" + f" {c.op} ".join(c.args) + ")"


def _minus(c: Code) -> str:
    args = c.args
    return f"(-{args[0]})" if len(args) == 1 else "(" + " - ".join(args) + ")"


def _divide(c: Code) -> str | None:
    if len(c.args) != 2:
        return None
    a, b = c.args
    # scalars: exact when it divides evenly, as constant folding is; by a nonzero
    # float constant Python's / is exactly that (a float, no division by zero)
    if c.vec or (type(c.infos[1].const) is float and c.infos[1].const != 0):
        return f"({a} / {b})"
    return f"__div({a}, {b})"


def _compare(c: Code) -> str | None:
    py = "==" if c.op == "=" else c.op
    n = len(c.args)
    if n == 2 or (not c.vec and n > 2):
        return "(" + f" {py} ".join(c.args) + ")"
    return None


def _not(c: Code) -> str:
    (a,), (info,) = c.args, c.infos
    if not c.vec:
        return f"(not {a})" if info.certain == "bool" else f"({a} is False)"
    if info.vtype == "bool":
        return f"__np.logical_not({a})"
    return f"__np.zeros({c.shape}, dtype=bool)"  # no number is #f


def _if(c: Code) -> str:
    args, infos = c.args, c.infos
    if infos[0].shape:
        return f"__np.where({truth(args[0], infos[0])}, {args[1]}, {args[2]})"
    then, alt = arms(args[1:], infos[1:], c.shape)
    return f"({then} if {test(args[0], infos[0])} else {alt})"


def _min_max(c: Code) -> str | None:
    op, args, infos, n = c.op, c.args, c.infos, len(c.args)
    if n == 0:
        return None
    if c.vec:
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


def _expt(c: Code) -> str | None:
    if len(c.args) == 2 and (
        c.vec or (type(c.infos[1].const) is int and abs(c.infos[1].const) <= 64)
    ):
        # a signal exponent calls the primitive: it refuses an exact result of
        # millions of digits, which ** would compute for minutes
        return f"({c.args[0]} ** {c.args[1]})"
    return None


def _clamp(c: Code) -> str:
    args, infos = c.args, c.infos
    if c.vec:
        return f"__np.clip({args[0]}, {args[1]}, {args[2]})"
    lo, hi = infos[1].const, infos[2].const
    if all(i.certain in NUMBERS for i in infos):
        (x, lo_, hi_), wrap = _inexact(args, infos)
        if (
            type(lo) in (int, float)
            and type(hi) in (int, float)
            and isinstance(lo, int | float)  # (what the line above says, for mypy)
            and isinstance(hi, int | float)
            and lo <= hi
        ):
            out = f"({lo_} if {x} < {lo_} else ({hi_} if {x} > {hi_} else {x}))"
        else:  # (min (max x lo) hi), each with builtin min's rule
            out = f"({hi_} if {hi_} < (__m := ({lo_} if {lo_} > {x} else {x})) else __m)"
        return f"float({out})" if wrap else out
    if type(lo) is float and type(hi) is float:  # float bounds: the result is inexact
        x, lo_, hi_ = args
        return f"float({lo_} if {x} < {lo_} else ({hi_} if {x} > {hi_} else {x}))"
    return f"__min(__max({args[0]}, {args[1]}), {args[2]})"


def inline(template: str) -> Callable[[Code], str]:
    """The code of a one-argument operator written the same over scalars and vectors:
    `template` with {0} its argument."""
    return lambda c: template.format(*c.args)


def math(inline_scalar: bool) -> Callable[[Code], str | None]:
    """A function of one number: numpy's over vectors; over scalars Python's math
    module's when `inline_scalar`, else the primitive (sqrt, log, asin, acos and floor
    keep Scheme's exactness and domain rules: (sqrt 4) is 2, (floor 2.5) is 2.0,
    (log 0) is -inf.0)."""

    def math_code(c: Code) -> str | None:
        if len(c.args) != 1:
            return None
        if c.vec:
            return f"__np.{c.op}({c.args[0]})"
        return f"__m.{c.op}({c.args[0]})" if inline_scalar else None

    return math_code


def _inexact_code(c: Code) -> str | None:
    return None if c.vec else f"float({c.args[0]})"


def _extreme(c: Code) -> str:
    (v,), (info,) = c.args, c.infos
    # .item() costs ~1 us on a numpy scalar; float() a tenth of that, but is only
    # right when the elements are known to be floats (an int vector stays exact)
    which = c.op[7:]
    reduce = f"{v}.{which}()"
    if info.nan_free:
        # Python's min over the elements as floats: a third of numpy's cost on short
        # vectors, and the same number unless it is a zero, whose sign numpy's
        # reduction may choose otherwise: then numpy's answer
        return f"(__x if (__x := {which}({v}.tolist())) != 0.0 else float({reduce}))"
    return f"float({reduce})" if info.floats else f"{reduce}.item()"


def _ref(c: Code) -> str:
    v, i = c.args
    if type(c.infos[1].const) is int:  # a constant index was checked at link time
        return f"{v}.item({i})"
    return f"__vref({v}, {i})"


def _region(c: Code) -> str:
    start, length = c.infos[1].const, c.infos[2].const
    if type(start) is int:  # constant start and length were checked at link time
        assert isinstance(length, int)
        return f"{c.args[0]}[{start}:{start + length}]"
    return f"__region({', '.join(c.args)})"


def _region_circular(c: Code) -> str:
    v, start, n = c.args
    if type(c.infos[1].const) is not int:  # a start signal: an exact integer or an error
        return f"__regc({v}, {start}, {n})"
    return f"__np.take({v}, __np.arange({start}, {start} + {n}), mode='wrap')"


def _min_region(c: Code) -> str:
    reduce = f"__region({', '.join(c.args)}, 1).min()"
    return f"float({reduce})" if c.infos[0].floats else f"{reduce}.item()"


def _reduce(c: Code) -> str:
    fold = numpy_fold(c.fn)
    if fold is not None:
        return f"{fold}({c.args[0]}, {c.args[1]})"
    return f"__vreduce({c.fn_name}, {c.args[0]}, {c.args[1]})"


# --- the table -------------------------------------------------------------------------

_numbers = numeric("number")
_integers = numeric("number", integers=True)
_tests = numeric("bool")
for _op in [
    Operator("+", None, _numbers, _sum_product),
    Operator("-", None, _numbers, _minus),
    Operator("*", None, _numbers, _sum_product),
    Operator("/", None, _numbers, _divide),
    Operator("quotient", None, _integers),
    Operator("remainder", None, _integers),
    Operator("modulo", None, _integers),
    Operator("abs", None, _numbers, inline("abs({0})")),
    Operator("min", None, _numbers, _min_max),
    Operator("max", None, _numbers, _min_max),
    Operator("floor", None, _numbers, math(inline_scalar=False)),
    Operator("ceiling", None, _numbers),
    Operator("round", None, _numbers),
    Operator("truncate", None, _numbers),
    Operator("sqrt", None, _numbers, math(inline_scalar=False)),
    Operator("exp", None, _numbers, math(inline_scalar=True)),
    Operator("log", None, _numbers, math(inline_scalar=False)),
    Operator("sin", None, _numbers, math(inline_scalar=True)),
    Operator("cos", None, _numbers, math(inline_scalar=True)),
    Operator("tan", None, _numbers, math(inline_scalar=True)),
    Operator("asin", None, _numbers, math(inline_scalar=False)),
    Operator("acos", None, _numbers, math(inline_scalar=False)),
    Operator("atan", None, _numbers, math(inline_scalar=True)),
    Operator("expt", None, _numbers, _expt),
    Operator("square", None, _numbers, inline("({0} * {0})")),
    Operator("exact", None, _numbers),
    Operator("inexact", None, _numbers, _inexact_code),
    Operator("clamp", None, _numbers, _clamp),
    Operator("=", None, _tests, _compare),
    Operator("<", None, _tests, _compare),
    Operator(">", None, _tests, _compare),
    Operator("<=", None, _tests, _compare),
    Operator(">=", None, _tests, _compare),
    Operator("zero?", None, _tests, inline("({0} == 0)")),
    Operator("positive?", None, _tests, inline("({0} > 0)")),
    Operator("negative?", None, _tests, inline("({0} < 0)")),
    Operator("even?", None, numeric("bool", integers=True)),
    Operator("odd?", None, numeric("bool", integers=True)),
    Operator("not", None, _infer_not, _not),
    Operator("eq?", None, _infer_equivalence),
    Operator("eqv?", None, _infer_equivalence),
    Operator("equal?", None, _infer_equivalence),
    Operator("if", (3, 3), _infer_if, _if),  # a multiplexer: (test, then, else)
    Operator("call", (0, None), _infer_any),  # a lifted Python call
    Operator("vector-max", (1, 1), reducer(None, nonempty=True), _extreme),
    Operator("vector-min", (1, 1), reducer(None, nonempty=True), _extreme),
    Operator(
        "vector-arg-max", (1, 1), reducer("number", nonempty=True), inline("int({0}.argmax())")
    ),
    Operator(
        "vector-arg-min", (1, 1), reducer("number", nonempty=True), inline("int({0}.argmin())")
    ),
    Operator("vector-ref", (2, 2), reducer(None, check=_check_ref), _ref),
    Operator("vector-length", (1, 1), reducer("number"), lambda c: str(c.infos[0].shape[0])),
    Operator("vector-min-region", (3, 3), reducer(None, check=_check_min_region), _min_region),
    Operator("vector-reduce", (2, 2), _infer_reduce, _reduce),  # (init, vector), its fn aside
    Operator("vector-region", (3, 3), _infer_region, _region),
    Operator("vector-region-circular", (3, 3), _infer_region, _region_circular),
    Operator("vector", (0, None), _infer_vector, lambda c: f"__np.array([{', '.join(c.args)}])"),
]:
    add(_op)

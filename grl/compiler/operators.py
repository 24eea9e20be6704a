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
  computes at once, applied to a signal it builds one), `remove` takes it away again
  (`with added(op): ...` both).
  The primitives of grl.scheme (+, sqrt, vector-ref, ...) have their own.

An operator the table does not hold (any other Scheme primitive applied to a signal)
is computed by calling its primitive, with the primitive's arity and an "any" result.
So adding a run-time operator is one `add(Operator(...))` (docs/architecture.md,
"Adding a run-time operator"). `infer(op, args)` and `code(...)` are what the linker
(typecheck.py) and the generator (generate.py) ask.

The table and its look-ups are operator_table.py's and the vector operators' entries
vector_operators.py's; this module holds the scalar operators' entries, adds every
entry in order, and is what the compiler and a host import.
"""

from __future__ import annotations

from collections.abc import Callable

from grl.errors import LinkError

from .argtypes import ArgInfo, broadcast
from .operator_table import (
    NUMBERS,
    OPERATORS,
    Code,
    Operator,
    add,
    added,
    arity,
    arms,
    code,
    infer,
    inline,
    numeric,
    reducer,
    remove,
    test,
    truth,
)
from .vector_operators import NUMPY_FOLDS, VECTOR_OPERATORS, numpy_fold

__all__ = [
    "NUMPY_FOLDS",
    "OPERATORS",
    "ArgInfo",
    "Code",
    "Operator",
    "add",
    "added",
    "arity",
    "arms",
    "code",
    "infer",
    "inline",
    "math",
    "numeric",
    "numpy_fold",
    "reducer",
    "remove",
    "test",
    "truth",
]

# --- what the scalar entries share -----------------------------------------------------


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


# --- type inference --------------------------------------------------------------------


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
        # millions of digits, which ** would compute for minutes; a negative constant
        # base is parenthesized (-2 ** 2 is -(2 ** 2) in Python)
        base = c.args[0]
        return f"({f'({base})' if base.startswith('-') else base} ** {c.args[1]})"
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
    *VECTOR_OPERATORS,
]:
    add(_op)

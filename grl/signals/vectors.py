"""Vector operations of SPEC §5 at compile time: on signals they build signals, on
Scheme vectors they compute at once. The run-time code for each is in
grl/compiler/operators.py.

Applied to a signal, an operation checks here what it can without the signal's
definition (the number of arguments, constant indices and lengths), so the error points
at the call; the linker checks the rest (that the signal is a vector, that a constant
index falls inside it) when the definitions are known.
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from typing import Any

from grl.scheme import Interpreter
from grl.scheme.primitives import PRIMITIVES, RuntimeValue, fail, wrong_type
from grl.scheme.procedures import apply_procedure, check_python_arity, is_procedure
from grl.signals.lifting import as_signal
from grl.signals.signal import Computed

VECTOR_ARITY = {
    "vector-max": (1, 1),
    "vector-min": (1, 1),
    "vector-arg-max": (1, 1),
    "vector-arg-min": (1, 1),
    "vector-ref": (2, 2),
    "vector-length": (1, 1),
    "vector-region": (3, 3),
    "vector-region-circular": (3, 3),
    "vector-min-region": (3, 3),
    "vector-reduce": (3, 3),
    "vector": (0, None),
}
"""(fewest, most) arguments of each vector operation as Scheme calls it. (What the
compiler knows of each as a run-time operator is its entry in operators.py's table.)"""


def _elements(name: str, v: object, nonempty: bool = True) -> list[Any]:
    """A Scheme vector whose elements an extreme can compare: all real numbers, or
    all booleans (as at run time, the extreme of booleans is a boolean)."""
    if type(v) is not list or (nonempty and not v):
        raise wrong_type(name, "a non-empty vector" if nonempty else "a vector", v, 1)
    bools = [type(x) is bool for x in v]
    if not (all(bools) or not any(bools) and all(isinstance(x, numbers.Real) for x in v)):
        raise wrong_type(name, "a vector of numbers or of booleans", v, 1)
    return v


def _integer(name: str, x: object, what: str, position: int) -> int:
    if type(x) is not int:
        raise wrong_type(name, f"an exact integer {what}", x, position)
    return x


def _region(name: str, v: object, start: object, n: object) -> list[Any]:
    """`(vector-region[-circular] v start n)` on a Scheme vector, checked first: a
    region is never longer than its vector (a typo could otherwise ask for 10^8)."""
    if type(v) is not list:
        raise wrong_type(name, "a vector", v, 1)
    start = _integer(name, start, "start", 2)
    n = _integer(name, n, "length", 3)
    if n < 0 or n > len(v):
        raise fail(f"{name}: the length {n} is not between 0 and the vector's length {len(v)}")
    if name == "vector-region-circular":
        return [v[(start + i) % len(v)] for i in range(n)]
    if start < 0 or start + n > len(v):
        raise fail(
            f"{name}: elements {start} to {start + n - 1} are out of range for a vector of {len(v)}"
        )
    return v[start : start + n]


def _min_region(v: object, start: object, n: object) -> object:
    region = _region("vector-min-region", v, start, n)
    if not region:
        raise fail("vector-min-region: an empty region (length 0) has no minimum")
    return min(_elements("vector-min-region", region))


def _arg_extreme(v: list[Any], better: Callable[[Any, Any], bool]) -> int:
    best = 0
    for i, x in enumerate(v):
        if better(x, v[best]):
            best = i
    return best


def _reduce(op: object, init: object, v: object) -> object:
    if not is_procedure(op):
        raise wrong_type("vector-reduce", "a procedure", op, 1)
    if type(v) is not list:
        raise wrong_type("vector-reduce", "a vector", v, 3)
    acc = init
    for x in v:
        acc = apply_procedure(op, (acc, x))
    return acc


COMPILE_TIME: dict[str, Callable[..., object]] = {
    "vector-max": lambda v: max(_elements("vector-max", v)),
    "vector-min": lambda v: min(_elements("vector-min", v)),
    "vector-arg-max": lambda v: _arg_extreme(_elements("vector-arg-max", v), lambda a, b: a > b),
    "vector-arg-min": lambda v: _arg_extreme(_elements("vector-arg-min", v), lambda a, b: a < b),
    "vector-region": lambda v, s, n: _region("vector-region", v, s, n),
    "vector-region-circular": lambda v, s, n: _region("vector-region-circular", v, s, n),
    "vector-min-region": _min_region,
}

_INDICES = {
    "vector-ref": ((2, "index"),),
    "vector-region": ((2, "start"), (3, "length")),
    "vector-region-circular": ((2, "start"), (3, "length")),
    "vector-min-region": ((2, "start"), (3, "length")),
}
"""The arguments (1-based position, what) that must be exact integers."""


def _check_constants(name: str, args: tuple[Any, ...]) -> None:
    """What a call with a signal argument can be refused for before linking: a constant
    in the place of the vector that is not one, a constant index that is not an exact
    integer, a negative constant length."""
    v = args[-1] if name == "vector-reduce" else args[0] if args else None
    if name != "vector" and not isinstance(v, RuntimeValue) and type(v) is not list:
        raise wrong_type(name, "a vector", v, 3 if name == "vector-reduce" else 1)
    for position, what in _INDICES.get(name, ()):
        x = args[position - 1]
        if not isinstance(x, RuntimeValue):
            _integer(name, x, what, position)
            if what == "length" and x < 0:
                raise fail(f"{name}: the length must be at least 0, not {x}")


def _lifting(name: str, compute: Callable[..., object]) -> Callable[..., object]:
    def op(*args: object) -> object:
        check_python_arity(op, args)
        if any(isinstance(a, RuntimeValue) for a in args):
            _check_constants(name, args)
            return Computed(name, tuple(as_signal(a) for a in args))
        return compute(*args)

    op.scheme_name = name  # type: ignore[attr-defined]
    op.arity = VECTOR_ARITY[name]  # type: ignore[attr-defined]
    return op


def _vector_reduce(op: object, init: object, v: object) -> object:
    # (vector-reduce op init v): op is a compile-time procedure, called every cycle
    if isinstance(init, RuntimeValue) or isinstance(v, RuntimeValue):
        if not is_procedure(op):
            raise wrong_type("vector-reduce", "a procedure", op, 1)
        _check_constants("vector-reduce", (op, init, v))
        return Computed("vector-reduce", (as_signal(init), as_signal(v)), fn=op)
    return _reduce(op, init, v)


_vector_reduce.scheme_name = "vector-reduce"  # type: ignore[attr-defined]
_vector_reduce.arity = VECTOR_ARITY["vector-reduce"]  # type: ignore[attr-defined]


def install_vector_ops(interp: Interpreter) -> None:
    for name, compute in COMPILE_TIME.items():
        interp.define(name, _lifting(name, compute))
    interp.define("vector-reduce", _vector_reduce)
    for name in ("vector-ref", "vector-length", "vector"):
        interp.define(name, _lifting(name, PRIMITIVES[name]))

"""Vector operations of SPEC §5 at compile time: on signals they build signals, on
Scheme vectors they compute at once. The run-time code for each is in
grl/compiler/operators.py."""

from __future__ import annotations

from grl.scheme import Interpreter
from grl.scheme.primitives import PRIMITIVES, RuntimeValue, wrong_type
from grl.scheme.procedures import apply_procedure
from grl.signals.lifting import as_signal
from grl.signals.signal import Computed


def _numbers(name: str, v: object) -> list:
    if type(v) is not list or not v:
        raise wrong_type(name, "a non-empty vector", v)
    return v


def _region(v: list, start: int, n: int, circular: bool) -> list:
    if circular:
        return [v[(start + i) % len(v)] for i in range(n)]
    return v[start:start + n]


def _arg_extreme(v: list, better) -> int:
    best = 0
    for i, x in enumerate(v):
        if better(x, v[best]):
            best = i
    return best


def _reduce(op: object, init: object, v: list) -> object:
    acc = init
    for x in v:
        acc = apply_procedure(op, (acc, x))
    return acc


COMPILE_TIME = {
    "vector-max": (1, lambda v: max(_numbers("vector-max", v))),
    "vector-min": (1, lambda v: min(_numbers("vector-min", v))),
    "vector-arg-max": (1, lambda v: _arg_extreme(_numbers("vector-arg-max", v),
                                                  lambda a, b: a > b)),
    "vector-arg-min": (1, lambda v: _arg_extreme(_numbers("vector-arg-min", v),
                                                  lambda a, b: a < b)),
    "vector-reduce": (3, _reduce),
    "vector-region": (3, lambda v, s, n: _region(v, s, n, False)),
    "vector-region-circular": (3, lambda v, s, n: _region(v, s, n, True)),
    "vector-min-region": (3, lambda v, s, n: min(_region(v, s, n, False))),
}


def _lifting(name: str, nargs: int | None, compute):
    def op(*args: object) -> object:
        if any(isinstance(a, RuntimeValue) for a in args):
            return Computed(name, tuple(as_signal(a) for a in args))
        return compute(*args)
    op.scheme_name = name
    op.arity = (nargs, nargs) if nargs is not None else (0, None)
    return op


def _vector_reduce(op: object, init: object, v: object) -> object:
    # (vector-reduce op init v): op is a compile-time procedure, called every cycle
    if isinstance(init, RuntimeValue) or isinstance(v, RuntimeValue):
        return Computed("vector-reduce", (as_signal(init), as_signal(v)), fn=op)
    return _reduce(op, init, v)


_vector_reduce.scheme_name = "vector-reduce"
_vector_reduce.arity = (3, 3)


def install_vector_ops(interp: Interpreter) -> None:
    for name, (n, compute) in COMPILE_TIME.items():
        interp.define(name, _lifting(name, n, compute))
    interp.define("vector-reduce", _vector_reduce)
    for name, n in (("vector-ref", 2), ("vector-length", 1), ("vector", None)):
        interp.define(name, _lifting(name, n, PRIMITIVES[name]))

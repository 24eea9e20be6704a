"""Run-time support of generated step functions: the functions the generated code
calls while it runs (`__div`, `__vref`, `__region`, ...), and the namespace the code is
compiled in. The code generator (generate.py) writes the calls; this module holds what
they call, so the generator only generates.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import cast

import numpy as np

from grl.errors import RunError
from grl.reader.datum import Symbol
from grl.scheme.lib.numbers import to_float
from grl.signals.lifting import run_time_result


def namespace() -> dict:
    """A fresh namespace for one step function: the support functions under the names
    the generated code uses (the generator adds its constants and procedures to it)."""
    from grl.scheme.procedures import apply_procedure

    return {
        "__np": np,
        "__m": math,
        "__vreduce": vreduce,
        "__vsum": vsum,
        "__vprod": vprod,
        "__vmin": vmin,
        "__vmax": vmax,
        "__vmap": vmap,
        "__integrate": integrate,
        "__div": div,
        "__min": inexact_if_any(min),
        "__max": inexact_if_any(max),
        "__vref": vref,
        "__region": region,
        "__regc": region_circular,
        "__call": apply_procedure,  # how an element's code runs a Scheme procedure
        "Symbol": Symbol,
    }


def vreduce(op, init, v):
    from grl.scheme.procedures import apply_procedure

    acc = init
    for x in v.tolist():
        acc = apply_procedure(op, (acc, x))
    return run_time_result(acc, "vector-reduce's procedure", True)


# `(vector-reduce op init v)` with op the primitive +, *, min or max: the same left fold
# from `init` as the Scheme procedure gives, to the bit, at numpy's speed. Exact integers
# stay exact; a fold in floats is numpy's `accumulate`, which adds (or multiplies) in
# order as the left fold does, not numpy's pairwise `sum`, whose rounding differs. An
# initial value or vector these do not cover (booleans, a symbol) takes the Scheme fold,
# which gives its own error.


def vsum(init, v):
    """`(vector-reduce + init v)`."""
    if not len(v) or not _numbers(init, v):
        return _scheme_fold("+", init, v)
    if type(init) is int and v.dtype.kind == "i":
        if len(v) > SHORT:
            lo, hi = int(v.min()), int(v.max())
            if max(hi, -lo) * len(v) < 1 << 63:  # no partial sum overflows 64 bits
                return init + int(v.sum())
        return init + sum(v.tolist())
    # 0.0 + x is Scheme's float +: -0.0 becomes 0.0, which only the first term can be
    return _accumulate(np.add, 0.0 + to_float(init), v)


def vprod(init, v):
    """`(vector-reduce * init v)`."""
    if not len(v) or not _numbers(init, v):
        return _scheme_fold("*", init, v)
    if type(init) is int and v.dtype.kind == "i":
        return math.prod(v.tolist(), start=init)
    return _accumulate(np.multiply, to_float(init), v)


def vmin(init, v):
    """`(vector-reduce min init v)`."""
    return _extreme("min", init, v)


def vmax(init, v):
    """`(vector-reduce max init v)`."""
    return _extreme("max", init, v)


def _extreme(name: str, init, v):
    # Scheme's min keeps the first of equal arguments (so the fold keeps `init`, or the
    # first element equal to the extreme), is inexact if either argument is, and is NaN
    # if either is NaN
    if not len(v) or not _numbers(init, v):
        return _scheme_fold(name, init, v)
    m = (v.min() if name == "min" else v.max()).item()
    if type(init) is int and v.dtype.kind == "i":
        return m if (m < init if name == "min" else m > init) else init
    first, m = to_float(init), float(m)
    if first != first or m != m:
        return math.nan
    if not (m < first if name == "min" else m > first):
        return first
    if m == 0.0:  # the first zero of the vector, with its sign
        return float(v[int(np.argmax(v == 0))])
    return m


SHORT = 32
"""Up to this many elements, a fold in Python floats (the same IEEE operations in the same
order) beats numpy's fixed cost per call."""


def _accumulate(ufunc, first: float, v) -> float:
    if len(v) <= SHORT:
        acc = first
        if ufunc is np.add:
            for x in v.tolist():
                acc += x
        else:
            for x in v.tolist():
                acc *= x
        return acc
    out = np.empty(len(v) + 1)
    out[0] = first
    out[1:] = v  # an integer element as Scheme makes it inexact: correctly rounded
    with np.errstate(all="ignore"):  # inf, nan: values, as in the Scheme fold
        ufunc.accumulate(out, out=out)
    return float(out[-1])


def _numbers(init, v) -> bool:
    """Whether the numpy fold covers `init` and `v`: an exact integer or a float, and a
    vector of either."""
    return (type(init) is int or type(init) is float) and v.dtype.kind in "if"


def _scheme_fold(name: str, init, v):
    """The fold of the primitive `name` as Scheme runs it; `init` itself for an empty
    vector."""
    if not len(v):
        return init
    from grl.scheme.primitives import PRIMITIVES, Lifting

    # + * min max: run-time primitives, which carry the operation a signal computes
    return vreduce(cast(Lifting, PRIMITIVES[name]).compute, init, v)


def integrate(s, c, y):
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


def div(a, b):
    """Scalar `/`: an int when two ints divide evenly (no rationals at run time)."""
    if type(a) is int and type(b) is int and b != 0:
        q, r = divmod(a, b)
        return q if r == 0 else a / b
    if b == 0 and (type(a) is float or type(b) is float):
        with np.errstate(divide="ignore", invalid="ignore"):
            return float(np.divide(float(a), float(b)))  # +inf.0, -inf.0, +nan.0
    return a / b


def inexact_if_any(pick):
    def op(*xs):
        r = pick(xs)
        return float(r) if any(type(x) is float for x in xs) else r

    return op


def vref(v, i):
    """`(vector-ref v i)` with Scheme's rule: an exact index inside (no negative ones)."""
    if type(i) is int and 0 <= i < len(v):
        return v[i].item()
    raise RunError(_bad_index("vector-ref", "index", i, f"{i}", len(v)))


def region(v, start, n, least=0):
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


def region_circular(v, start, n):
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


def no_rationals(fn):
    """`fn`, with an exact rational result made a float (SPEC §5: run-time values)."""

    def op(*xs):
        r = fn(*xs)
        return float(r) if type(r) is Fraction else r

    return op


def vmap(fn, *args):
    """`fn` applied element-wise over the vector arguments, scalars broadcast."""
    n = next(len(a) for a in args if isinstance(a, np.ndarray))
    cols = [a.tolist() if isinstance(a, np.ndarray) else [a] * n for a in args]
    return np.array([fn(*xs) for xs in zip(*cols)])

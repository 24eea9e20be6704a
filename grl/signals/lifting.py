"""Lifting: what Scheme code gets back when it applies a primitive to a signal.

Installs the two hooks of the Scheme layer's seam (grl.scheme.primitives.LiftHooks):
`apply` builds a `Computed` signal, `mux` a multiplexer. Also turns any value that
stands where a signal is expected into a signal (`as_signal`).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np

from grl.errors import LinkError, RunError
from grl.reader.datum import UNSPECIFIED, MString, Symbol, is_number
from grl.reader.printer import write_string
from grl.scheme.primitives import PRIMITIVES, LiftHooks
from grl.scheme.procedures import check_python_arity
from grl.signals.signal import Computed, Constant, Signal

INT64_MIN, INT64_MAX = -(1 << 63), (1 << 63) - 1
"""The exact integers an element of an integer vector can hold."""

RUNTIME_VALUE_TYPES = (bool, int, float, Symbol, np.ndarray, np.bool_, np.integer, np.floating)

MAX_VECTOR_LENGTH = 1_000_000
"""The most elements a vector signal holds: far beyond any sensor (a laser scan has a few
thousand), so a bigger one is a mistake, refused where it is defined rather than costing
seconds to convert and every cycle after."""


def runtime_value(x: object, what: str = "signal") -> object:
    """A compile-time constant as a run-time value: vectors become numpy arrays."""
    if type(x) is Fraction:
        return float(x)
    if type(x) is list:
        _check_length(len(x))
        fast = _numbers(x)
        if fast is not None:
            return fast
        items = [runtime_value(e, what) for e in x]
        if items and all(type(e) is bool for e in items):
            return np.array(items, dtype=bool)
        if all(type(e) in (int, float, bool) for e in items):
            floats = any(type(e) is float for e in items)
            for e in items:
                if (
                    type(e) is int
                    and not INT64_MIN <= e <= INT64_MAX
                    and (not floats or not _fits_float(e))
                ):
                    raise LinkError(
                        f"the exact integer {short_integer(e)} is too large for a "
                        "vector element (at most 64 bits; write it inexact, "
                        "e.g. 1e20)"
                    )
            return np.array(items, dtype=float if floats else int)
        raise LinkError(f"a vector signal must hold numbers or booleans, not {write_string(x)}")
    if isinstance(x, RUNTIME_VALUE_TYPES):
        if type(x) is np.ndarray:
            _check_length(x.size)
        return x
    if type(x) is MString:
        raise LinkError(
            f"a string cannot be a run-time value ({write_string(x)}); "
            "signals carry numbers, booleans, symbols and numeric vectors"
        )
    if is_number(x):  # complex: Python's complex or an exact one
        raise LinkError(
            f"{write_string(x)} is a complex number, which cannot be a run-time "
            "value; signals carry real numbers (SPEC §5)"
        )
    raise LinkError(
        f"{write_string(x)} cannot be a run-time value; signals carry numbers, "
        "booleans, symbols and numeric vectors"
    )


def run_time_result(r: object, who: str, scheme: bool) -> object:
    """What a lifted procedure (or a fold's procedure) returned, as a run-time value, or a
    RunError naming `who` and the value: the cycle fails rather than pass on a None, a
    string or a list that the code after it was not built for. `scheme`: `r` is Scheme
    data (a Scheme vector, a Python list, becomes a vector value). Called every cycle
    on those nodes only, so the common answers are checked first."""
    t = type(r)
    if t is float or t is int or t is bool or t is Symbol:
        return r
    if isinstance(r, np.generic) and r.dtype.kind in "biuf":
        return r.item()  # np.bool_(False) is not False: the generated tests need bool
    if type(r) is np.ndarray and r.ndim == 1 and r.dtype.kind in "biuf":
        return r
    if type(r) is Fraction:
        return float(r)
    if type(r) is list and scheme:
        if len(r) > MAX_VECTOR_LENGTH:  # (and not its text: millions of elements)
            raise RunError(
                f"{who} returned a vector of {len(r):,} elements; a vector signal holds "
                f"at most {MAX_VECTOR_LENGTH:,}"
            )
        try:
            return runtime_value(r)
        except LinkError:
            pass
    text = " ".join((write_string(r) if scheme else repr(r)).split())
    if len(text) > 60:
        text = text[:56] + " ..."
    hint = " (a vector is a numpy array)" if t in (list, tuple) and not scheme else ""
    raise RunError(
        f"{who} returned {text}, which is not a run-time value (a real number, a "
        f"boolean, a symbol or a vector of numbers or booleans){hint}"
    )


def _check_length(n: int) -> None:
    if n > MAX_VECTOR_LENGTH:
        raise LinkError(
            f"a vector of {n:,} elements is too long for a signal: a vector signal holds "
            f"at most {MAX_VECTOR_LENGTH:,} elements (far more than any sensor gives)"
        )


def _numbers(x: list[Any]) -> np.ndarray | None:
    """A list of plain numbers or booleans as runtime_value makes it, at numpy's speed
    (a sensor's default of thousands of floats); None for anything else (a Fraction, a
    nested list, an integer beyond 64 bits), which the element by element path takes."""
    kinds = set(map(type, x))
    if kinds == {bool}:
        return np.array(x, dtype=bool)
    if not kinds <= {int, float, bool}:
        return None
    if int in kinds or bool in kinds:
        ints = x if float not in kinds else [e for e in x if type(e) is not float]
        if ints and not (INT64_MIN <= min(ints) and max(ints) <= INT64_MAX):
            return None
    return np.array(x, dtype=float if float in kinds else int)


def _fits_float(n: int) -> bool:
    try:
        float(n)
    except OverflowError:
        return False
    return True


def short_integer(n: int) -> str:
    """An integer as a message shows it: a huge one by its first digits and its size."""
    text = str(n)
    return text if len(text) <= 30 else f"{text[:20]}... ({len(text)} digits)"


def as_signal(x: object) -> Signal:
    """`x` if it is a signal, else a constant signal of it."""
    if isinstance(x, Signal):
        return x
    return Constant(runtime_value(x))


def _apply(name: str, fn: object, args: tuple[Any, ...]) -> Signal:
    # a primitive that lifts before it computes (not, eq?) has not seen its arguments
    # yet: count them here, where the error still points at the call
    prim = PRIMITIVES.get(name)
    if prim is not None:
        check_python_arity(prim, args)
    return Computed(name, tuple(as_signal(a) for a in args), fn=fn)


def _arm(x: object) -> Signal:
    # `when`, `unless`, and a `cond` or `case` without else have no value in the
    # cycles where no arm is chosen: as a signal, that is #f (as in `and`)
    return as_signal(False if x is UNSPECIFIED else x)


def _mux(test: object, then: object, alt: object) -> Signal:
    return Computed("if", (as_signal(test), _arm(then), _arm(alt)))


def install_hooks() -> None:
    """Make lifted primitives and conditionals build signals (idempotent)."""
    LiftHooks.apply = _apply
    LiftHooks.mux = _mux

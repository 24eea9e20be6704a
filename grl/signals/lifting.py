"""Lifting: what Scheme code gets back when it applies a primitive to a signal.

Installs the two hooks of the Scheme layer's seam (grl.scheme.primitives.LiftHooks):
`apply` builds a `Computed` signal, `mux` a multiplexer. Also turns any value that
stands where a signal is expected into a signal (`as_signal`).
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from grl.errors import LinkError
from grl.reader.datum import UNSPECIFIED, MString, Symbol
from grl.reader.printer import write_string
from grl.scheme.primitives import LiftHooks
from grl.signals.signal import Computed, Constant, Signal

RUNTIME_VALUE_TYPES = (bool, int, float, Symbol, np.ndarray, np.bool_, np.integer, np.floating)


def runtime_value(x: object, what: str = "signal") -> object:
    """A compile-time constant as a run-time value: vectors become numpy arrays."""
    if type(x) is Fraction:
        return float(x)
    if type(x) is list:
        items = [runtime_value(e, what) for e in x]
        if items and all(type(e) is bool for e in items):
            return np.array(items, dtype=bool)
        if all(type(e) in (int, float, bool) for e in items):
            return np.array(items, dtype=float if any(type(e) is float for e in items) else int)
        raise LinkError(f"a vector signal must hold numbers or booleans, not "
                        f"{write_string(x)}")
    if isinstance(x, RUNTIME_VALUE_TYPES):
        return x
    if type(x) is MString:
        raise LinkError(f"a string cannot be a run-time value ({write_string(x)}); "
                        "signals carry numbers, booleans, symbols and numeric vectors")
    raise LinkError(f"{write_string(x)} cannot be a run-time value; signals carry numbers, "
                    "booleans, symbols and numeric vectors")


def as_signal(x: object) -> Signal:
    """`x` if it is a signal, else a constant signal of it."""
    if isinstance(x, Signal):
        return x
    return Constant(runtime_value(x))


def _apply(name: str, fn: object, args: tuple) -> Signal:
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

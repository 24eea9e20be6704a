"""The values a host exchanges with a Runtime: inputs checked against their defaults,
outputs read out of a cycle's values, motor commands checked and zeroed, and the checks
of the host calls' own arguments."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any, cast

import numpy as np

from grl.compiler.layout import StateSlot
from grl.compiler.network import value_type
from grl.compiler.step import StepFunction
from grl.errors import InputError
from grl.reader.datum import Symbol
from grl.signals.lifting import MAX_VECTOR_LENGTH
from grl.signals.signal import GroupType, GroupValue


def did_you_mean(name: str, names: Iterable[str]) -> str:
    import difflib

    close = difflib.get_close_matches(name, list(names), n=1)
    return f" (did you mean {close[0]}?)" if close else ""


def positive(what: str, x: object) -> float:
    """A period or rate: a finite number above zero (TypeError/ValueError otherwise)."""
    if type(x) is bool or not isinstance(x, (int, float, np.integer, np.floating)):
        raise TypeError(f"{what} must be a number of seconds or hertz, not {x!r}")
    if not math.isfinite(x) or x <= 0:
        raise ValueError(f"{what} must be a finite number above zero, not {x!r}")
    return float(x)


def count(what: str, n: object) -> int:
    if type(n) is bool or not isinstance(n, (int, np.integer)):
        raise TypeError(f"{what} wants a whole number of cycles, not {n!r}")
    if n < 0:
        raise ValueError(f"{what} wants a number of cycles of at least 0, not {n}")
    return int(n)


def finite(v: object) -> bool:
    if type(v) is float:
        return v - v == 0.0  # NaN and ±inf give NaN
    if isinstance(v, np.ndarray):
        return v.dtype.kind != "f" or bool(np.isfinite(v).all())
    return True


def flat_roots(step: StepFunction, names: set[str]) -> list[tuple[str, int]]:
    """(output name, index into the values tuple) of every part of these outputs."""
    out: list[tuple[str, int]] = []

    def walk(name: str, r: object) -> None:  # r: an index, or (GroupType, its parts' roots)
        if isinstance(r, tuple):
            for p in r[1]:
                walk(name, p)
        else:
            out.append((name, cast(int, r)))

    for name in sorted(names):
        if name in step.roots:
            walk(name, step.roots[name])
    return out


def zero(x: Any) -> object:  # x: a linked node (shape, vtype) or a group of them
    """The zero command of a linked node or group: every number 0.0, every boolean #f."""
    if hasattr(x, "gtype"):
        return GroupValue(x.gtype.name, x.gtype.fields, tuple(zero(p) for p in x.parts))
    if x.shape:
        return np.zeros(x.shape, dtype=bool if x.vtype == "bool" else float)
    return False if x.vtype == "bool" else 0.0


def kept(state: dict[tuple[Any, ...], tuple[Any, Any]], slot: StateSlot) -> object:
    """The value state slot `slot` starts from after a relink: its committed value in
    `state` (key → (value, the initial value it had)) if the element still holds such
    values (SPEC §4), else its initial value."""
    init = slot.init
    if slot.key not in state:
        return init
    v, before = state[slot.key]
    if v is None or init is None:  # true-time's "not in a run of true cycles"
        return v
    if value_type(v) != value_type(init):
        # a value of another type than the initial one (a previous of `(when c x)`
        # holding #f): kept while the element's type is the same and nothing takes it
        # to hold its initial value's type; a changed type or shape starts anew
        return v if slot.certain is None and value_type(before) == value_type(init) else init
    # an inexact initial value keeps the value inexact, as an input's default does: the
    # generated code relies on a float state element holding floats (certain.py)
    if type(init) is float and type(v) is int:
        try:
            return float(v)
        except OverflowError:
            return init
    if isinstance(init, np.ndarray) and init.dtype.kind == "f" and v.dtype.kind != "f":
        return v.astype(init.dtype)
    return v


def root_value(r: Any, values: tuple[Any, ...]) -> object:  # r as in flat_roots
    if isinstance(r, tuple):
        gtype: GroupType = r[0]
        # a host reads its command, a group, every cycle: its parts without a call each
        parts = [
            root_value(p, values)
            if type(p) is not int
            else (v.copy() if isinstance(v := values[p], np.ndarray) else v)
            for p in r[1]
        ]
        return GroupValue(gtype.name, gtype.fields, tuple(parts))
    v = values[r]
    # the host gets its own copy of a vector: the same array may be the program's state
    return v.copy() if isinstance(v, np.ndarray) else v


def _widens(given: np.dtype[Any], wanted: np.dtype[Any]) -> bool:
    """A float array of `given` dtype becomes one of `wanted` with nothing lost, as the
    general path's np.result_type makes it (float16 or float32 into float64)."""
    return given.kind == "f" and wanted.kind == "f" and given.itemsize < wanted.itemsize


def _as_run_time(name: str, value: Any, want_type: str, want_shape: tuple[Any, ...]) -> Any:
    """A host's value as the runtime holds it: a list or tuple a numpy vector (not of
    booleans and numbers mixed), an array the program's own copy (a 0-d one its
    scalar), a string for a symbol input the symbol."""
    if isinstance(value, (list, tuple)):
        if len(value) > MAX_VECTOR_LENGTH:  # longer than any input: not looked through
            raise InputError(
                f"input {name} wants {shape_words(want_shape)}, got a list of {len(value):,}"
            )
        bools = [type(e) is bool or isinstance(e, np.bool_) for e in value]
        if any(bools) and not all(bools):
            raise InputError(f"input {name}: a vector cannot mix booleans and numbers: {value!r}")
        value = np.asarray(value)
    elif isinstance(value, np.ndarray):
        value = value.copy()  # the host may reuse its array: the program keeps its own
        if value.ndim == 0:  # a numpy scalar in an array's clothing
            value = value[()]
    elif want_type == "symbol" and type(value) is str:
        value = Symbol.intern(value)  # a host names a symbol with a string
    if isinstance(value, np.ndarray) and value.dtype.kind not in "biuf":
        raise InputError(f"input {name}: a vector must hold numbers or booleans, got {value!r}")
    return value


_FLOAT_SCALARS = (np.float64, np.float32, np.float16)


def check_input(name: str, value: Any, default: Any) -> object:
    kind = type(value)
    if kind is float and type(default) in (float, int):
        if value != value:  # the common case first: a reading for a number
            raise InputError(f"input {name}: NaN is not a reading (±inf is)")
        return value
    if kind is np.ndarray and type(default) is np.ndarray and value.shape == default.shape:
        # a vector reading: tested before the rarer scalar kinds
        own = None  # the host may reuse its array: the program keeps its own copy
        dtype, want = value.dtype, default.dtype
        if dtype is want or dtype == want:  # a sensor's vector, the common case
            own = value.copy()
        elif _widens(dtype, want):  # float32 readings into a float64 input
            own = value.astype(want)  # what the general path makes of it too
        if own is not None:
            if own.dtype.kind == "f" and _holds_nan(own):
                raise _nan_error(name, own)
            return own
    if kind in _FLOAT_SCALARS and type(default) in (float, int):
        # a numpy scalar, as a host reads it out of an array (a pose from a state
        # vector): the Python float the general path's .item() makes of it
        value = float(value)
        if value != value:
            raise InputError(f"input {name}: NaN is not a reading (±inf is)")
        return value
    if kind is bool and type(default) is bool:
        return value
    if kind is np.bool_ and type(default) is bool:
        return bool(value)
    if (
        (kind is list or kind is tuple)
        and type(default) is np.ndarray
        and default.dtype == np.float64
        and len(value) == len(default)
        and default.ndim == 1
        and all(type(e) is float for e in value)
    ):  # a host's list of readings (Python floats): as np.asarray would make it
        value = np.array(value, dtype=np.float64)
        if _holds_nan(value):
            raise _nan_error(name, value)
        return value
    want_type, want_shape = value_type(default)
    value = _as_run_time(name, value, want_type, want_shape)
    got_type, got_shape = value_type(value)
    if got_shape != want_shape:
        raise InputError(
            f"input {name} wants {shape_words(want_shape)}, got {shape_words(got_shape)}"
        )
    if want_type != "any" and got_type != want_type:
        got = got_type if got_type != "any" else f"Python {type(value).__name__}"
        raise InputError(f"input {name} wants a {want_type}, got a {got}: {value!r}")
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, np.ndarray):
        if want_type == "number" and value.dtype != default.dtype:
            value = value.astype(np.result_type(value.dtype, default.dtype))
        if value.dtype.kind == "f" and _holds_nan(value):
            raise _nan_error(name, value)
        return value
    if type(default) is float and type(value) is int:  # the default's exactness (SPEC §10)
        try:
            value = float(value)
        except OverflowError:
            raise InputError(
                f"input {name}: an integer of {len(str(abs(value)))} digits is "
                f"too large for a float"
            ) from None
    if type(value) is float and value != value:
        raise InputError(f"input {name}: NaN is not a reading (±inf is)")
    return value


def _holds_nan(v: np.ndarray) -> bool:
    if v.ndim == 1 and v.size <= 64:  # a short vector: Python's sum is cheaper than numpy
        total = sum(v.tolist())  # NaN if an element is, or if +inf and -inf both are
        if total == total:
            return False
    return bool(np.isnan(v).any())


def _nan_error(name: str, v: np.ndarray) -> InputError:
    at = int(np.flatnonzero(np.isnan(v))[0])
    return InputError(f"input {name}: NaN is not a reading (element {at}); ±inf is")


def shape_words(shape: tuple[Any, ...]) -> str:
    if not shape:
        return "a scalar"
    if len(shape) == 1:
        return f"a vector of {shape[0]}"
    return f"a {'×'.join(map(str, shape))} array"

"""The points a picture marks on the map (waypoints, goals), and the units of the traces
beneath it: what a program declares, what `--mark` adds, checked before a run.

A program declares them as plain Scheme globals, which every host but the picture
ignores (docs/simulator.md, "What a program declares for its picture"):

    (define plot-marks '((waypoints waypoints-x waypoints-y) (goal goal)))
    (define plot-units '((bearing rad) (distance-to-goal mm)))

A mark is a label and either two signals (X and Y: numbers, or vectors of one length,
a point per element) or one xy-vector signal; its points are the signals' last values.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np

from grl import GroupValue, Runtime
from grl.errors import GrlError
from grl.reader import MString, Symbol, list_to_python, write_string

MARKS = "plot-marks"
UNITS = "plot-units"


def declared_marks(rt: Runtime) -> dict[str, tuple[str, ...]]:
    """The program's `plot-marks`: label → the signals of its points (one or two)."""
    out = {}
    for entry in _entries(rt, MARKS, "(LABEL X Y) or (LABEL XY)"):
        words = _words(entry)
        if words is None or len(words) not in (2, 3):
            raise GrlError(
                f"{MARKS}: each entry is (LABEL X Y) or (LABEL XY), symbols, "
                f"not {write_string(entry)}"
            )
        out[words[0]] = tuple(words[1:])
    return out


def declared_units(rt: Runtime) -> dict[str, str]:
    """The program's `plot-units`: a signal's name (or one line of it, `base.rotation`)
    → its unit as the axis shows it (`mm`, `rad/s`)."""
    out = {}
    for entry in _entries(rt, UNITS, "(NAME UNIT)"):
        words = _words(entry)
        if words is None or len(words) != 2:
            raise GrlError(
                f"{UNITS}: each entry is (NAME UNIT), a symbol and a unit, "
                f"not {write_string(entry)}"
            )
        out[words[0]] = words[1]
    return out


def given_marks(specs: Sequence[str]) -> dict[str, tuple[str, ...]]:
    """`--mark X:Y` and `--mark XY`, each labelled with its own text."""
    return {m: tuple(m.split(":", 1)) if ":" in m else (m,) for m in specs}


NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?")
"""A coordinate written as a number (`--mark 1000:2500`): never a signal's name, which
Scheme reads as a symbol, not a number."""


def _number(text: str) -> float | None:
    return float(text) if NUMBER.fullmatch(text) else None


def check_marks(rt: Runtime, marks: dict[str, tuple[str, ...]]) -> None:
    """Every signal a mark names exists (before a run, not after it); an X:Y pair may
    give either coordinate as a number instead."""
    names = set(rt.names())
    for label, signals in marks.items():
        for name in signals:
            if name not in names and not (len(signals) == 2 and _number(name) is not None):
                raise GrlError(f"mark {label}: no signal named {name}")


def mark_points(rt: Runtime, label: str, signals: tuple[str, ...]) -> list[tuple[float, float]]:
    """The points of one mark, from its signals' last values."""
    try:
        if len(signals) == 2:
            values = [rt.value(n) if _number(n) is None else _number(n) for n in signals]
            xs, ys = (np.atleast_1d(np.asarray(v, dtype=float)) for v in values)
            if _number(signals[0]) is not None:  # a number beside a vector: each point's x
                xs = np.full(ys.shape, xs[0])
            if _number(signals[1]) is not None:
                ys = np.full(xs.shape, ys[0])
            if xs.shape != ys.shape:
                raise GrlError(f"mark {label}: {xs.shape[0]} x values, {ys.shape[0]} y values")
            return list(zip(xs.tolist(), ys.tolist()))
        v = rt.value(signals[0])
    except (TypeError, ValueError):
        raise GrlError(f"mark {label}: its signals must hold numbers") from None
    if isinstance(v, GroupValue) and v.fields == ("x", "y"):
        return [(_real(v["x"], label), _real(v["y"], label))]
    raise GrlError(f"mark {label}: name an xy-vector signal, or two signals as X:Y")


def _entries(rt: Runtime, name: str, shape: str) -> list:
    if not rt.is_bound(name):
        return []
    value = rt.lookup(name)
    entries = list_to_python(value)
    if entries is None:
        raise GrlError(f"{name} must be a list of entries {shape}, not {write_string(value)}")
    return entries


def _words(entry: object) -> list[str] | None:
    """An entry's items as text (symbols, or strings for a unit like "°"), or None."""
    items = list_to_python(entry)
    if not items or not all(isinstance(x, (Symbol, MString)) for x in items):
        return None
    return [x.name if isinstance(x, Symbol) else str(x) for x in items]


def _real(v: object, label: str) -> float:
    if type(v) is bool or not isinstance(v, (int, float, np.integer, np.floating)):
        raise GrlError(f"mark {label}: its signals must hold numbers")
    return float(v)

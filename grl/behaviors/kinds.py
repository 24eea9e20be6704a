"""What a signal will be once linked, read from its structure: a group of some type,
a scalar or a vector of known length, a boolean or a number.

Arbitration is built at link time (a `Deferred`), when every cell has its current
definition, so the structure is the program as it will run. The answers are
conservative: `None` where the structure does not tell (a lifted Python call, a
`previous` whose initial value is not its type); the linker's own checks still run
on everything. Used to name the behaviors in a clash of motor vectors, to find the
leading activation of `behavior-+`, and to pick the cheapest code for an activation.
"""

from __future__ import annotations

import numbers
import threading
from contextlib import contextmanager

from grl.errors import CycleError, GrlError
from grl.signals.optypes import ARITHMETIC, COMPARISONS, NODE_ARITY, PREDICATES, REDUCERS
from grl.signals.signal import (
    Cell,
    Clock,
    Computed,
    Constant,
    Deferred,
    Field,
    Group,
    GroupType,
    Input,
    Signal,
    StateElement,
    article,
)

_BOOL_OPS = COMPARISONS | PREDICATES
_NUMBER_OPS = ARITHMETIC | (set(REDUCERS) - {"vector-ref", "vector-reduce"})
_SCALAR_OPS = set(REDUCERS) | (PREDICATES - {"not"})


class Kind:
    """`gtype` for a group; else `shape` (() scalar, (n,) vector) and `vtype`
    ("bool", "number", "symbol"), each None when unknown."""

    __slots__ = ("gtype", "shape", "vtype")

    def __init__(
        self, gtype: GroupType | None = None, shape: tuple | None = None, vtype: str | None = None
    ) -> None:
        self.gtype = gtype
        self.shape = shape
        self.vtype = vtype

    def describe(self) -> str:
        if self.gtype is not None:
            return article(self.gtype.name)
        if self.shape:
            return f"a vector of {self.shape[0]}"
        if self.vtype == "symbol":
            return "a symbol"
        return "a scalar"

    def clashes(self, other: Kind) -> bool:
        """True when the two certainly cannot be the same kind of motor vector."""
        if (self.gtype is None) != (other.gtype is None):
            return self.known() and other.known()
        if self.gtype is not None:
            return self.gtype is not other.gtype
        if self.shape is not None and other.shape is not None and self.shape != other.shape:
            return True
        symbols = (self.vtype == "symbol", other.vtype == "symbol")
        return None not in (self.vtype, other.vtype) and symbols[0] != symbols[1]

    def known(self) -> bool:
        return self.gtype is not None or self.shape is not None


UNKNOWN = Kind()


MAX_NESTING = 40
"""How deeply kind_of and group_of may call each other through arbitrations that are
built while they are read (an accumulator's arbitration is built anew each time): past
it the structure is a combinational loop, reported as a CycleError naming what was
being built."""


def kind_of(x: object) -> Kind:
    """The kind `x` will have when linked (UNKNOWN where its structure does not say)."""
    with _nested() as deep:
        return UNKNOWN if deep else _Reader().kind(x)


def group_of(x: object) -> Group | None:
    """The `Group` that `x` stands for (through cells, fields and deferred signals)."""
    with _nested() as deep:
        return None if deep else _Reader().group(x)


@contextmanager
def _nested():
    depth = getattr(_building, "depth", 0)
    if depth >= MAX_NESTING:
        spans = [s for s in getattr(_building, "spans", []) if s is not None]
        raise CycleError(
            "combinational loop: an arbitration reads its own result (put a previous or "
            "integrator in the loop)",
            spans[0] if spans else None,
        )
    _building.depth = depth + 1
    try:
        yield False
    finally:
        _building.depth = depth


class _Reader:
    def __init__(self) -> None:
        self.visiting: set[int] = set()

    def group(self, x: object) -> Group | None:
        for _ in range(1000):  # a chain of cells; a loop is the linker's to report
            if isinstance(x, Group):
                return x
            if isinstance(x, Cell):
                x = x.definition
            elif isinstance(x, Field):
                g = self.group(x.inputs[0])
                if g is None or x.field not in g.gtype.fields:
                    return None
                x = g.component(x.field)
            elif isinstance(x, Deferred):
                x = _build(x)  # its errors are the program's: the linker would raise them
            else:
                return None
        return None

    def kind(self, x: object) -> Kind:
        if not isinstance(x, Signal):
            return _value_kind(x)
        if id(x) in self.visiting:
            return UNKNOWN
        self.visiting.add(id(x))
        try:
            return self._kind(x)
        finally:
            self.visiting.discard(id(x))

    def _kind(self, x: Signal) -> Kind:
        if isinstance(x, Constant):
            return _value_kind(x.value)
        if isinstance(x, Input):
            return _value_kind(x.default)
        if isinstance(x, Clock):
            return Kind(None, (), "number")
        if isinstance(x, (Group, Cell, Field, Deferred)):
            g = self.group(x)
            if g is not None:
                return Kind(g.gtype)
            if isinstance(x, Cell):
                return self.kind(x.definition) if x.definition is not None else UNKNOWN
            if isinstance(x, Field):
                return UNKNOWN
            if isinstance(x, Deferred):
                try:
                    return self.kind(_build(x))
                except GrlError:
                    return UNKNOWN
            return UNKNOWN
        if isinstance(x, StateElement):
            return self._state_kind(x)
        if isinstance(x, Computed):
            return self._computed_kind(x)
        return UNKNOWN

    def _state_kind(self, x: StateElement) -> Kind:
        if x.state_kind in ("rising-edge", "falling-edge", "toggle"):
            return Kind(None, self.kind(x.inputs[0]).shape, "bool")
        if x.state_kind == "true-time":
            return Kind(None, (), "number")
        if x.state_kind == "integrator":
            return Kind(None, _value_kind(x.init).shape, "number")
        init = _value_kind(x.init)
        if x.state_kind in ("previous", "latch"):
            # the value passed through, and init before it: known if they agree
            vtype = self.kind(x.inputs[0]).vtype
            return Kind(None, init.shape, vtype if vtype == init.vtype else None)
        return Kind(None, init.shape, None)

    def _computed_kind(self, x: Computed) -> Kind:
        args = [self.kind(a) for a in x.inputs]
        lo, hi = NODE_ARITY.get(x.op, (0, None))
        if len(args) < lo or (hi is not None and len(args) > hi):
            return UNKNOWN  # a wrong number of arguments: the linker's to report
        groups = [a.gtype for a in args if a.gtype is not None]
        if groups:
            return Kind(groups[0])
        if x.op == "if":
            then, alt = args[1], args[2]
            shape = then.shape if then.shape == alt.shape else None
            vtype = then.vtype if then.vtype == alt.vtype else None
            return Kind(None, shape, vtype)
        vtype = "bool" if x.op in _BOOL_OPS else "number" if x.op in _NUMBER_OPS else None
        if x.op == "vector-ref":
            return Kind(None, (), args[0].vtype)
        if x.op in _SCALAR_OPS:
            return Kind(None, (), vtype)
        if x.op in ("vector-region", "vector-region-circular"):
            n = x.inputs[2]
            known = isinstance(n, Constant) and type(n.value) is int
            return Kind(None, (n.value,) if known else None, args[0].vtype)
        if x.op == "vector":
            return Kind(None, (len(args),), args[0].vtype if args else "number")
        if x.op == "call":
            return UNKNOWN
        shape: tuple | None = ()
        for a in args:
            if a.shape is None:
                shape = None
                break
            if a.shape:
                shape = a.shape
        return Kind(None, shape, vtype)


_building = threading.local()


def _build(x: Deferred) -> object:
    """`x.build()`, or None when `x` is already being built further up: an arbitration
    that reads itself (a behavior whose activation is the output it drives) is a
    combinational loop, which the linker reports, not a reason to recurse forever."""
    building = getattr(_building, "ids", None)
    if building is None:
        building = _building.ids = set()
        _building.spans = []
    if id(x) in building:
        return None
    building.add(id(x))
    _building.spans.append(x.span)
    try:
        return x.build()
    finally:
        building.discard(id(x))
        _building.spans.pop()


def _value_kind(v: object) -> Kind:
    import numpy as np

    if isinstance(v, np.ndarray):
        return Kind(None, tuple(v.shape), "bool" if v.dtype == bool else "number")
    if type(v) is list:
        return Kind(None, (len(v),), None)
    if type(v) is bool or isinstance(v, np.bool_):
        return Kind(None, (), "bool")
    if isinstance(v, (numbers.Real, np.integer, np.floating)):
        return Kind(None, (), "number")
    if type(v).__name__ == "Symbol":
        return Kind(None, (), "symbol")
    return UNKNOWN

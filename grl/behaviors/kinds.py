"""What a signal is to arbitration, in the words of its messages: a behavior's motor
vector is a group of some type, a scalar, a vector of n, or a symbol.

The linker is the one home of types and shapes: an arbitration is built at link
time (a `Deferred`), and its build asks the linker's `Typing` (grl/signals/machine.py)
what a signal is; this module only turns the answer into a `Kind` that can say
whether two motor vectors clash and how to name each. "any" is the linker's "not
known" (a lifted Python call, a register before the elements are linked): such a
kind clashes with nothing.
"""

from __future__ import annotations

from grl.signals.machine import Typing
from grl.signals.signal import GroupType, article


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


def kind_of(typing: Typing, x: object) -> Kind:
    """The kind the linker gives `x` (UNKNOWN where it does not know it yet)."""
    t = typing.type_of(x)
    if t.gtype is not None:
        return Kind(t.gtype)
    if t.vtype == "any":
        return Kind(None, t.shape) if t.shape else UNKNOWN
    return Kind(None, t.shape, t.vtype)

"""What the type inference of a run-time operator knows of its arguments (`ArgInfo`),
and the checks the operators' entries share (operators.py): a number, a vector, an index,
a region, a vector element, two vectors of one length. Each raises a LinkError that
names the operator and the argument."""

from __future__ import annotations

from grl.errors import LinkError
from grl.signals.lifting import INT64_MAX, INT64_MIN, short_integer


class ArgInfo:
    """What the inference needs to know of an argument."""

    __slots__ = ("vtype", "shape", "label", "const", "floats", "certain", "nan_free")

    def __init__(
        self,
        vtype: str,
        shape: tuple,
        label: str,
        const: object = None,
        floats: bool = False,
        certain: str | None = None,
        nan_free: bool = False,
    ) -> None:
        self.vtype = vtype
        self.shape = shape
        self.label = label
        self.const = const
        self.floats = floats  # known to hold floats: float() beats .item()
        self.certain = certain  # what it certainly holds (certain.py), None: unknown
        self.nan_free = nan_free  # a vector of floats that holds no NaN


def number(op: str, a: ArgInfo, what: str = "") -> None:
    if a.vtype in ("bool", "symbol"):
        raise LinkError(f"{op}: type clash: {what}{a.label} is a {a.vtype}, not a number")


def vector(op: str, v: ArgInfo, nonempty: bool = False) -> None:
    if not v.shape:
        what = "a scalar" if v.vtype != "symbol" else "a symbol"
        raise LinkError(f"{op}: expected a vector signal, but {v.label} is {what}")
    if nonempty and v.shape[0] == 0:
        raise LinkError(f"{op}: {v.label} is an empty vector")


def index(op: str, a: ArgInfo, what: str) -> None:
    """An index or length: a scalar number, and an exact integer if it is constant."""
    if a.shape:
        raise LinkError(f"{op}: the {what} {a.label} is a vector, not an index")
    number(op, a, f"the {what} ")
    if a.const is not None and type(a.const) is not int:
        raise LinkError(f"{op}: the {what} must be an exact integer, not {a.label}")
    if a.floats:
        raise LinkError(
            f"{op}: the {what} {a.label} is an inexact number (an input with an "
            f"inexact default); an index is an exact integer: (exact (round "
            f"{a.label}))"
        )


def check_index(op: str, v: ArgInfo, start: ArgInfo, n: object) -> None:
    """A constant index (and length n) must fall inside the vector."""
    if type(start.const) is not int or (n is not None and type(n) is not int):
        return
    end = start.const + (n or 0) if n else start.const + 1
    if start.const < 0 or end > v.shape[0]:
        what = f"{start.const}" if not n else f"{start.const} to {end - 1}"
        raise LinkError(
            f"{op}: index {what} is out of range for {v.label}, which has {v.shape[0]} elements"
        )


def check_length(op: str, v: ArgInfo, n: object, label: str) -> None:
    """A constant region length: at least 0 and at most the vector's length (a longer
    circular region would only repeat elements, and could be made huge by a typo)."""
    if type(n) is not int:
        return
    if n < 0:
        raise LinkError(f"{op}: the length must be at least 0, not {label}")
    if n > v.shape[0]:
        raise LinkError(
            f"{op}: the length {label} is longer than {v.label}, which has {v.shape[0]} elements"
        )


def element(op: str, a: ArgInfo, what: str) -> None:
    """A constant that numpy would have to hold as a vector element."""
    if type(a.const) is int and not INT64_MIN <= a.const <= INT64_MAX:
        raise LinkError(
            f"{op}: the exact integer {short_integer(a.const)} is too large "
            f"{what} (exact integers in vectors have at most 64 bits; write it "
            "inexact, e.g. 1e20)"
        )


def broadcast(op: str, args: list[ArgInfo]) -> tuple:
    shape: tuple = ()
    first: ArgInfo | None = None
    for a in args:
        if a.shape:
            if shape and a.shape != shape:
                assert first is not None  # it gave the shape
                raise LinkError(
                    f"{op}: vectors of different lengths: {first.label} has "
                    f"{shape[0]} elements, {a.label} has {a.shape[0]}"
                )
            shape, first = a.shape, first or a
    if shape:
        for a in args:
            element(op, a, "for vector arithmetic")
    return shape

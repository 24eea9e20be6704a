"""Bridge conversions: one table entry per way a message becomes an input's value, the
only place a conversion is defined.

An entry (`Conversion`) holds everything about its conversion (a profile's `convert =
"NAME"`; `field`, a field as it is, when a profile says none):

- `name` and `describe`, one line on what it reads and gives (docs/bridge.md's table);
- `reads`: the message type it reads (the input's own `type` when `whole`, else the
  type of the field its `field` names); None: a field holding a value (a number,
  boolean, string or array of numbers, `FIELD_KINDS` below);
- `whole`: it reads the whole message, so the profile leaves out `field`;
- `numeric`: whether `scale`, `offset`, `min` and `max` apply (None: when the field is
  a number or numbers); `reading`, what the input reads otherwise, for that error
  (`a heading`; by default the field's kind);
- `fits(kind, leaf)`: None when an input of `kind` (a signal's (vtype, shape): `("number",
  ())`, `("number", (16,))`, `("bool", ())`, ...) can hold what it gives, else what it
  gives (`"a number"`), for the error that says they differ;
- `reader(m, kind, default)`: the function of one input (its `InputMap` `m`, the
  program's `default`) from each message (`whole`) or field value to the input's value;
  it may keep state between messages (distance keeps the last point). It raises
  GrlError for a message that cannot become a value (the bridge keeps the previous
  value), `NoReading` for one with no valid reading (a failed sensor).

profile.py checks a profile against an entry and convert.py binds it to a program, so
adding a conversion is one `add(Conversion(...))` (docs/architecture.md, "Adding a
bridge conversion"); `remove(name)` and `with added(conversion): ...` take it out again.

`FIELD_KINDS` is the other table here: what each kind of message field carries, both
ways (an input's value read from it, an output's value written to it). It follows the
ROS 2 message types, so it does not grow with a host.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from grl.errors import GrlError
from grl.reader import display_string
from grl.table import Table

from .messages import DTYPES, Leaf

if TYPE_CHECKING:
    from .profile import InputMap

TAU = 2 * math.pi

Kind = tuple[str, tuple[int, ...]]
"""A signal's value type: ("number" | "bool" | "symbol" | "any", shape)."""

Read = Callable[[object], object]


class NoReading(GrlError):
    """A message with no valid reading in it: a failed sensor, not a value."""


class Conversion(NamedTuple):
    """One conversion: what it reads, whether it is a number, and its reader."""

    name: str
    describe: str
    reads: str | None
    fits: Callable[[Kind, Leaf], str | None]
    reader: Callable[[InputMap, Kind, object], Read]
    whole: bool = False
    numeric: bool | None = True
    reading: str = ""


def _adding(conversion: Conversion) -> None:
    if conversion.whole and conversion.reads is None:
        raise ValueError(f"conversion {conversion.name}: a whole message needs its type")


TABLE = Table[Conversion]("conversion", on_add=_adding)
"""The conversions (grl/table.py): `add(conversion)` refuses a name already there, and a
`whole` one without the type it reads; `remove(name)`; `with added(conversion): ...`."""

CONVERSIONS: dict[str, Conversion] = TABLE.entries
"""The conversions by name, in the order they were added."""

add = TABLE.add
remove = TABLE.remove
added = TABLE.added


def say(kind: Kind) -> str:
    """A value type in words: 'a vector of 16 numbers', 'a boolean'."""
    what, shape = kind
    if shape:
        return f"a vector of {shape[0]} {'booleans' if what == 'bool' else 'numbers'}"
    return {"number": "a number", "bool": "a boolean", "symbol": "a symbol"}.get(what, "a value")


def a_number(kind: Kind, leaf: Leaf) -> str | None:
    """`fits` of a conversion that gives one number."""
    return None if kind == ("number", ()) else "a number"


def bounded(m: InputMap, v):
    """A number or numbers read for `m`: NaN is no reading, then kept within min, max."""
    if np.any(np.isnan(v)):
        raise NoReading(f"{'.'.join(m.path)} is not a number (NaN)")
    if m.low is not None or m.high is not None:
        v = np.clip(v, m.low, m.high)
    return v


# --- the kinds of field ------------------------------------------------------------------


class FieldKind(NamedTuple):
    """What one kind of message field (a `Leaf.kind`) carries: `holds(leaf, kind)`, None
    when an input of `kind` can hold its value, else what it gives (as `Conversion.fits`);
    `carries(leaf, kind)`, whether it takes an output of `kind`;
    `read(raw, m, kind, integer)`, an input's value from the field's (`integer`: the
    input's default is an exact integer); `write(v, leaf, scale, name)`, the field's value
    for an output's; `zero`, whether a zero command fills it."""

    holds: Callable[[Leaf, Kind], str | None]
    carries: Callable[[Leaf, Kind], bool]
    read: Callable[[Any, InputMap, Kind, bool], object]
    write: Callable[[Any, Leaf, float, str], object]
    zero: bool = True


def _read_number(raw: Any, m: InputMap, kind: Kind, integer: bool) -> object:
    if integer and m.leaf.integer and m.scale == 1.0 and m.offset == 0.0:
        return int(raw)
    return float(bounded(m, np.float64(raw) * m.scale + m.offset))


def _read_numbers(raw: Any, m: InputMap, kind: Kind, integer: bool) -> object:
    v = np.asarray(raw, dtype=float)
    if v.shape != kind[1]:
        raise GrlError(f"{'.'.join(m.path)} has {v.size} values, {m.name} holds {kind[1][0]}")
    return bounded(m, v * m.scale + m.offset)


def _write_number(v: object, leaf: Leaf, scale: float, name: str) -> object:
    if type(v) is bool or not isinstance(v, (int, float, np.integer, np.floating)):
        raise GrlError(f"{name} is {display_string(v)}, not a number for a {leaf.base} field")
    if leaf.base.startswith("float"):
        return float(v) * scale
    return _integer(float(v) * scale, leaf, name)


def _write_numbers(v: object, leaf: Leaf, scale: float, name: str) -> object:
    arr = np.asarray(v, dtype=float) * scale
    if leaf.base.startswith("float"):
        return arr.astype(DTYPES[leaf.base])
    return np.array([_integer(x, leaf, name) for x in arr], dtype=DTYPES[leaf.base])


def _integer(x: float, leaf: Leaf, name: str) -> int:
    info = np.iinfo(DTYPES[leaf.base])
    if not math.isfinite(x) or not info.min <= round(x) <= info.max:
        raise GrlError(f"{name} is {x:g}, which a {leaf.base} field cannot hold")
    return int(round(x))


def _a_vector(leaf: Leaf, kind: Kind) -> bool:
    what, shape = kind
    return what == "number" and len(shape) == 1 and leaf.length in (None, shape[0])


def _scalar(want: Kind) -> Callable[[Leaf, Kind], str | None]:
    return lambda leaf, kind: None if kind == want else say(want)


def _holds_vector(leaf: Leaf, kind: Kind) -> str | None:
    if _a_vector(leaf, kind):  # an array of its length, or a sequence of any
        return None
    return f"a vector of {leaf.length or 'any number of'} numbers"


FIELD_KINDS: dict[str, FieldKind] = {
    "number": FieldKind(
        _scalar(("number", ())),
        lambda leaf, kind: kind == ("number", ()),
        _read_number,
        _write_number,
    ),
    "bool": FieldKind(
        _scalar(("bool", ())),
        lambda leaf, kind: kind == ("bool", ()),
        lambda raw, m, kind, integer: bool(raw),
        lambda v, leaf, scale, name: bool(v),
    ),
    # a string field gives a symbol, and takes any scalar as GRL writes it
    "string": FieldKind(
        _scalar(("symbol", ())),
        lambda leaf, kind: not kind[1],
        lambda raw, m, kind, integer: str(raw),
        lambda v, leaf, scale, name: display_string(v),
        zero=False,  # no robot moves by a string: a zero command leaves it out
    ),
    "numbers": FieldKind(
        _holds_vector,
        _a_vector,
        _read_numbers,
        _write_numbers,
    ),
}
"""Each kind of field that carries a value, by `Leaf.kind` (a nested message or a
sequence of messages carries none)."""


# --- the conversions grl has ------------------------------------------------------------


def _field_fits(kind: Kind, leaf: Leaf) -> str | None:
    return FIELD_KINDS[leaf.kind].holds(leaf, kind)


def _field_reader(m: InputMap, kind: Kind, default: object) -> Read:
    field = FIELD_KINDS[m.leaf.kind]
    integer = kind == ("number", ()) and type(default) is int
    return lambda raw: field.read(raw, m, kind, integer)


def _sectors_fit(kind: Kind, leaf: Leaf) -> str | None:
    what, shape = kind
    ok = what == "number" and len(shape) == 1 and shape[0] > 0
    return None if ok else "a vector of numbers (one per sector)"


def _sectors_reader(m: InputMap, kind: Kind, default: object) -> Read:
    n = kind[1][0]
    cache: list = [None, None]  # (angle_min, increment, beams) -> the sector of each beam

    def read(scan) -> np.ndarray:
        ranges = np.asarray(scan.ranges, dtype=float)
        key = (float(scan.angle_min), float(scan.angle_increment), ranges.size)
        if cache[0] != key:
            if not (math.isfinite(key[0]) and math.isfinite(key[1])):
                raise GrlError("the scan's angle_min or angle_increment is not finite")
            angles = key[0] + key[1] * np.arange(ranges.size)
            # each beam in the sector whose axis (k * 2pi/n, counter-clockwise) is nearest
            cache[:] = key, np.floor(np.mod(angles, TAU) / (TAU / n) + 0.5).astype(int) % n
        return _nearest(m, n, scan, ranges, cache[1])

    return read


def _nearest(m: InputMap, n: int, scan, ranges: np.ndarray, sector: np.ndarray) -> np.ndarray:
    """The nearest valid range of each of the n sectors (REP 117's infinities)."""
    low = float(scan.range_min) if math.isfinite(scan.range_min) else 0.0
    high = float(scan.range_max) if math.isfinite(scan.range_max) else math.inf
    valid = ~np.isnan(ranges) & (np.isinf(ranges) | ((ranges >= low) & (ranges <= high)))
    if not valid.any():  # nothing seen at all is a failed sensor, not a wall at the rim
        raise NoReading(
            "the scan has no ranges"
            if ranges.size == 0
            else f"none of the scan's {ranges.size} ranges is valid"
        )
    top = m.high if m.high is not None else math.inf
    with np.errstate(invalid="ignore"):
        v = ranges * m.scale + m.offset
    v = np.where(ranges == math.inf, top, np.where(ranges == -math.inf, 0.0, v))
    if m.low is not None or m.high is not None:
        v = np.where(np.isinf(ranges), v, np.clip(v, m.low, m.high))
    out = np.full(n, math.inf)
    np.minimum.at(out, sector[valid], v[valid])
    # a sector with no valid reading in a scan that has some: an obstacle at the rim
    out[np.bincount(sector[valid], minlength=n) == 0] = 0.0
    return out


def _yaw_reader(m: InputMap, kind: Kind, default: object) -> Read:
    return _yaw


def _yaw(q) -> float:
    x, y, z, w = (float(q.x), float(q.y), float(q.z), float(q.w))
    if not all(map(math.isfinite, (x, y, z, w))) or x == y == z == w == 0.0:
        raise NoReading("the orientation is not a rotation (a NaN, inf or zero quaternion)")
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)) % TAU
    return 0.0 if yaw >= TAU else yaw  # -1e-17 % 2pi rounds to 2pi


def _distance_reader(m: InputMap, kind: Kind, default: object) -> Read:
    last: list[float] = []  # the last point
    total = [0.0]

    def read(point) -> float:
        x, y = float(point.x), float(point.y)
        if not (math.isfinite(x) and math.isfinite(y)):
            raise NoReading("the position is not finite")
        if last:
            total[0] += math.hypot(x - last[0], y - last[1]) * m.scale
        last[:] = x, y
        return total[0] + m.offset

    return read


add(
    Conversion(
        "field",
        "the field `field` names (a number, boolean, string or array of numbers) as it is: "
        "a number times scale plus offset, within min and max",
        None,
        _field_fits,
        _field_reader,
        numeric=None,
    )
)
add(
    Conversion(
        "sectors",
        "a sensor_msgs/msg/LaserScan as a vector: the nearest valid range in each of as many "
        "sectors as the vector holds, centred on the sonar axes",
        "sensor_msgs/msg/LaserScan",
        _sectors_fit,
        _sectors_reader,
        whole=True,
    )
)
add(
    Conversion(
        "yaw",
        "a geometry_msgs/msg/Quaternion as the heading, radians in [0, 2pi)",
        "geometry_msgs/msg/Quaternion",
        a_number,
        _yaw_reader,
        numeric=False,
        reading="a heading",
    )
)
add(
    Conversion(
        "distance",
        "a geometry_msgs/msg/Point as the distance driven: the length of the path its x, y trace",
        "geometry_msgs/msg/Point",
        a_number,
        _distance_reader,
    )
)

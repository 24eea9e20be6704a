"""The kinds of channel: one entry per kind in CHANNELS, the only place a kind is defined.

An entry (`ChannelKind`) holds everything about its kind:

- `make(topic, spec, context)`: its foxglove channel in a foxglove Context (`spec`: what
  the channel was opened with, a value channel's JSON schema; None for most kinds);
- `encode(payload)`: the message of one payload (bytes, or a foxglove message object);
- `bytes`: its messages are bytes (the recording's writer logs them through the SDK's
  raw log, skipping the checks of Channel.log; writer.py);
- `of_spec(spec)`: instead of `encode`, for a kind whose messages depend on the spec
  the channel was opened with: the `encode` of one such channel (the value kind's).

A payload is plain data gathered in the control loop (numbers, arrays, the value of a
signal); making the message from it (JSON text, a foxglove protobuf) is done here,
by the live server in the loop's process for the channels a viewer subscribed, and by
the recording's writer process for the file (grl/observe/writer.py), so that encoding
a cycle never costs the control loop more than gathering it. observer.py and
writer.py look a kind up here, so adding a kind is `add(ChannelKind(...))`
(docs/observe.md, "Adding a channel kind").

  kind     payload                                     message
  value    (cycle, time, value as Runtime.sampler reads it)   JSON {"cycle","time","value"}
  plans    (cycle, time, [(name, is_plan, running, state)])   JSON {"cycle","time","plans"}
  plan     (cycle, time, running, state, state_id)     JSON {"cycle","time","running",...}
  arbitration  (cycle, time, winner, position)         JSON {"cycle","time","winner",...}
  log      (time, level, text)                         foxglove.Log
  pose     (time, x, y, heading)                       foxglove.PoseInFrame
  scan     (time, x, y, heading, ranges as float64 bytes, + offset)  foxglove.LaserScan
  scene    (time, id, lines, cylinders)                foxglove.SceneUpdate

Lengths arrive in millimetres and leave in metres, in the frame "world".

A recording sends each cycle's values and plans as one record (CYCLE, log time, cycle,
time, what Runtime.sampler read: the values in the order of the last "values" record,
then the plans' states; the plans' rows, or None when they have not changed), so the
loop pays for one tuple a cycle, not one a channel. When a live server is serving too,
the record has a seventh item when a viewer took any of them: the messages sent, one
per value and then /grl/plans' (None for each no viewer took), which the writer writes
as they are; likewise a channel's own message is (-id, log time, message) instead of
(id, log time, payload) when the viewer's message, of a kind of bytes, was made for it.
"""

from __future__ import annotations

import json
import math
import struct
from collections.abc import Callable
from typing import Any, NamedTuple

import numpy as np

from grl.table import Table

from . import protobuf
from .values import value_encoder

FRAME = "world"
_FRAME = FRAME.encode()
CYCLE = 0  # the head of a cycle's record (a channel's own messages start with its id)


class ChannelKind(NamedTuple):
    """One kind of channel: its name, its foxglove channel, and its messages."""

    name: str
    make: Callable[[str, Any, Any], object]  # (topic, the kind's own spec, a foxglove Context)
    encode: Callable[[tuple], object] | None
    bytes: bool
    of_spec: Callable[[Any], Callable[[tuple], object]] | None = None


_ENCODE: dict[str, Callable[[tuple], object]] = {}  # each kind's `encode`: the live server's
# look-up for every message it sends, one dict access (faster than the entry's attribute)


def _adding(kind: ChannelKind) -> None:
    if (kind.encode is None) == (kind.of_spec is None):
        raise ValueError(f"channel kind {kind.name}: give one of encode and of_spec")
    if kind.encode is not None:
        _ENCODE[kind.name] = kind.encode


def _removed(kind: ChannelKind) -> None:
    _ENCODE.pop(kind.name, None)


TABLE = Table[ChannelKind]("channel kind", on_add=_adding, on_remove=_removed)
"""The channel kinds (grl/table.py): `add(kind)` refuses a name already there, and a kind
without exactly one of encode and of_spec; `remove(name)`; `with added(kind): ...`."""

CHANNELS: dict[str, ChannelKind] = TABLE.entries
"""The channel kinds by name, in the order they were added."""

add = TABLE.add
remove = TABLE.remove
added = TABLE.added


def kind_of(name: str) -> ChannelKind:
    try:
        return CHANNELS[name]
    except KeyError:
        raise ValueError(f"no channel kind {name!r}") from None


def make_channel(kind: str, topic: str, spec: object, context):
    """A channel of this kind in a foxglove context (`spec`: a value channel's schema)."""
    return kind_of(kind).make(topic, spec, context)


def encode(kind: str, payload: tuple) -> object:
    """The message of one payload (a value channel's: `encoder`, which knows its schema)."""
    try:
        make = _ENCODE[kind]
    except KeyError:
        kind_of(kind)
        raise ValueError(
            f"a {kind} channel's messages need its spec: encoder({kind!r}, spec)"
        ) from None
    return make(payload)


def encoder(kind: str, spec: object) -> Callable[[tuple], object]:
    """The message maker of one channel of this kind (a value channel's from its schema)."""
    entry = kind_of(kind)
    if entry.of_spec is not None:
        return entry.of_spec(spec)
    assert entry.encode is not None  # add() takes an entry with one of them
    return entry.encode


def opened(kind: str) -> str | ChannelKind:
    """What an "open" record of a recording names its kind by: the name of a kind grl
    defines; the entry of one added (or replaced) since, which the writer process puts in
    its own table (so its functions must be importable there by name: docs/observe.md)."""
    entry = kind_of(kind)
    return kind if BUILT_IN.get(kind) is entry else entry


def adopt(entry: ChannelKind) -> str:
    """The writer's side of `opened`: the host's entry, in this process's table too."""
    if CHANNELS.get(entry.name) != entry:
        if entry.name in CHANNELS:
            remove(entry.name)
        add(entry)
    return entry.name


# --- the kinds grl defines ---------------------------------------------------------


def _value_channel(topic: str, spec: dict, context: Any) -> object:
    import foxglove

    return foxglove.Channel(
        topic, schema=spec, context=context, metadata={"signal": topic.rsplit("/", 1)[-1]}
    )


def _value_encoder(spec: dict) -> Callable[[tuple], bytes]:
    make = value_encoder(spec)
    return lambda payload: make(*payload)


def _plans_channel(topic: str, spec: object, context):
    import foxglove

    return foxglove.Channel(topic, schema=PLANS_SCHEMA, context=context)


def _plans(payload: tuple) -> bytes:
    cycle, t, rows = payload
    return plans_message(cycle, t, plans_body(rows))


def _object_schema(title: str, **properties: dict) -> dict:
    return {
        "type": "object",
        "title": title,
        "properties": {"cycle": {"type": "integer"}, "time": {"type": "number"}, **properties},
    }


PLAN_SCHEMA = _object_schema(
    "grl.plan",
    running={"type": "boolean"},
    state={"type": "string"},
    state_id={"type": "integer"},  # the state's number, in the order the run first met it
)
ARBITRATION_SCHEMA = _object_schema(
    "grl.arbitration",
    winner={"type": "string"},  # "" when no behavior is active, or a blend
    position={"type": "integer"},  # the winner's among the behaviors, from 0; -1: none
)


def _schema_channel(schema: dict) -> Callable[[str, object, object], object]:
    """A JSON channel of one fixed schema."""

    def make(topic: str, spec: object, context: Any) -> object:
        import foxglove

        return foxglove.Channel(topic, schema=schema, context=context)

    return make


def _plan(payload: tuple) -> bytes:
    cycle, t, running, state, state_id = payload
    return (
        f'{{"cycle":{cycle},"time":{round(t, 9)!r},"running":{"true" if running else "false"},'
        f'"state":{json.dumps(state)},"state_id":{state_id}}}'
    ).encode()


def _arbitration(payload: tuple) -> bytes:
    cycle, t, winner, position = payload
    return (
        f'{{"cycle":{cycle},"time":{round(t, 9)!r},"winner":{json.dumps(winner)},'
        f'"position":{position}}}'
    ).encode()


def _protobuf_channel(message: str) -> Callable[[str, object, object], object]:
    """A channel of bytes of a foxglove message that protobuf.py encodes."""

    def make(topic: str, spec: object, context):
        import foxglove
        from foxglove import messages as m

        schema = getattr(m, message).get_schema()
        return foxglove.Channel(topic, schema=schema, message_encoding="protobuf", context=context)

    return make


def _pose_message(payload: tuple) -> bytes:
    t, x, y, heading = payload
    return protobuf.pose_in_frame(_FRAME, t, x / 1000, y / 1000, heading)


def _scan(payload: tuple) -> bytes:
    t, x, y, heading, ranges, offset = payload  # float64 bytes in mm (cheap to send)
    n = len(ranges) // 8
    end = 2 * math.pi * (n - 1) / max(n, 1)
    return protobuf.laser_scan(_FRAME, t, x / 1000, y / 1000, heading, end, _metres(ranges, offset))


_FEW = 64  # ranges up to this many are done in Python: numpy's cost per call is more
_PACKS: dict[int, struct.Struct] = {}


def _metres(ranges: bytes, offset: float) -> bytes:
    """Little-endian float64 ranges in mm, plus `offset`, in metres: a sonar's few by
    struct, a lidar's many by numpy, each range `(r + offset) / 1000` either way."""
    n = len(ranges) // 8
    if n > _FEW:
        metres = np.frombuffer(ranges, "<f8") + offset
        metres /= 1000
        return metres.tobytes()
    pack = _PACKS.get(n)
    if pack is None:
        pack = _PACKS[n] = struct.Struct(f"<{n}d")
    return pack.pack(*[(r + offset) / 1000 for r in pack.unpack(ranges)])


def _log_channel(topic: str, spec: object, context):
    from foxglove.channels import LogChannel

    return LogChannel(topic, context=context)


def _log(payload: tuple):
    from foxglove import messages as m

    t, level, text = payload
    level = {"info": m.LogLevel.Info, "warning": m.LogLevel.Warning, "error": m.LogLevel.Error}[
        level
    ]
    return m.Log(timestamp=_stamp(t), level=level, message=text, name="grl")


def _scene_channel(topic: str, spec: object, context):
    from foxglove.channels import SceneUpdateChannel

    return SceneUpdateChannel(topic, context=context)


def _scene(payload: tuple):
    from foxglove import messages as m

    t, entity, lines, cylinders = payload
    return m.SceneUpdate(
        entities=[
            m.SceneEntity(
                timestamp=_stamp(t),
                frame_id=FRAME,
                id=entity,
                lines=[_line(*line) for line in lines],
                cylinders=[_cylinder(*c) for c in cylinders],
            )
        ]
    )


add(ChannelKind("value", _value_channel, None, True, _value_encoder))
add(ChannelKind("plans", _plans_channel, _plans, True))
add(ChannelKind("plan", _schema_channel(PLAN_SCHEMA), _plan, True))
add(ChannelKind("arbitration", _schema_channel(ARBITRATION_SCHEMA), _arbitration, True))
add(ChannelKind("log", _log_channel, _log, False))
add(ChannelKind("pose", _protobuf_channel("PoseInFrame"), _pose_message, True))
add(ChannelKind("scan", _protobuf_channel("LaserScan"), _scan, True))
add(ChannelKind("scene", _scene_channel, _scene, False))
BUILT_IN = dict(CHANNELS)
"""The kinds grl defines: a recording's writer process knows them already."""


def plans_body(rows: list) -> str:
    """The /grl/plans rows as JSON (a recording makes it again only when they change)."""
    return ",".join(
        f'{{"name":{json.dumps(n)},"kind":"{"plan" if p else "action"}",'
        f'"running":{"true" if r else "false"},"state":{json.dumps(s)}}}'
        for n, p, r, s in rows
    )


def plans_message(cycle: int, t: float, body: str) -> bytes:
    return f'{{"cycle":{cycle},"time":{round(t, 9)!r},"plans":[{body}]}}'.encode()


_VALUE = len(b'"value":')


def plans_after(head: bytes, body: bytes) -> bytes:
    """plans_message's bytes from the head of the cycle's value messages
    (values.message_head) and the body as bytes: a recording's writer makes the
    cycle's head once for all its messages."""
    return head[:-_VALUE] + b'"plans":[' + body + b"]}"


PLANS_SCHEMA = {
    "type": "object",
    "title": "grl.plans",
    "properties": {
        "cycle": {"type": "integer"},
        "time": {"type": "number"},
        "plans": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "name": {"type": "string"},
                    "kind": {"type": "string", "enum": ["plan", "action"]},
                    "running": {"type": "boolean"},
                    "state": {"type": "string"},
                },
            },
        },
    },
}


def _line(strip: bool, points: list, thickness: float, rgba: tuple):
    from foxglove import messages as m

    return m.LinePrimitive(
        type=m.LinePrimitiveLineType.LineStrip if strip else m.LinePrimitiveLineType.LineList,
        thickness=thickness,
        pose=_pose(0.0, 0.0, 0.0),
        points=[m.Point3(x=x / 1000, y=y / 1000, z=0.01) for x, y in points],
        color=m.Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3]),
    )


def _cylinder(x: float, y: float, r: float):
    from foxglove import messages as m

    return m.CylinderPrimitive(
        pose=_pose(x, y, 0.0, z=0.15),
        size=m.Vector3(x=2 * r / 1000, y=2 * r / 1000, z=0.3),
        bottom_scale=1.0,
        top_scale=1.0,
        color=m.Color(r=0.55, g=0.55, b=0.6, a=1.0),
    )


def _pose(x: float, y: float, heading: float, z: float = 0.0):
    from foxglove import messages as m

    return m.Pose(
        position=m.Vector3(x=x / 1000, y=y / 1000, z=z),
        orientation=m.Quaternion(x=0.0, y=0.0, z=math.sin(heading / 2), w=math.cos(heading / 2)),
    )


def _stamp(t: float):
    from foxglove.messages import Timestamp

    sec = math.floor(t)
    return Timestamp(sec=sec, nsec=min(round((t - sec) * 1e9), 999_999_999))

"""The kinds of channel and how each turns a cycle's payload into a message.

A payload is plain data gathered in the control loop (numbers, arrays, the value of a
signal); making the message from it (JSON text, a foxglove protobuf) is done here,
by the live server in the loop's process for the channels a viewer subscribed, and by
the recording's writer process for the file (grl/observe/writer.py), so that encoding
a cycle never costs the control loop more than gathering it.

  kind     payload                                     message
  value    (cycle, time, value as Runtime.sampler reads it)   JSON {"cycle","time","value"}
  plans    (cycle, time, [(name, is_plan, running, state)])   JSON {"cycle","time","plans"}
  log      (time, level, text)                         foxglove.Log
  pose     (time, x, y, heading)                       foxglove.PoseInFrame
  scan     (time, x, y, heading, ranges as float64 bytes, + offset)  foxglove.LaserScan
  scene    (time, id, lines, cylinders)                foxglove.SceneUpdate

Lengths arrive in millimetres and leave in metres, in the frame "world".

A recording sends each cycle's values and plans as one record (CYCLE, log time, cycle,
time, what Runtime.sampler read: the values in the order of the last "values" record,
then the plans' states; the plans' rows, or None when they have not changed), so the
loop pays for one tuple a cycle, not one a channel.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable

import numpy as np

from . import protobuf
from .values import value_encoder

FRAME = "world"
_FRAME = FRAME.encode()
CYCLE = 0  # the head of a cycle's record (a channel's own messages start with its id)


def make_channel(kind: str, topic: str, spec: object, context):
    """A channel of this kind in a foxglove context (`spec`: a value channel's schema)."""
    import foxglove
    from foxglove import channels
    from foxglove import messages as m

    if kind == "value":
        return foxglove.Channel(
            topic, schema=spec, context=context, metadata={"signal": topic.rsplit("/", 1)[-1]}
        )
    if kind == "plans":
        return foxglove.Channel(topic, schema=PLANS_SCHEMA, context=context)
    if kind in ("pose", "scan"):  # encoded here (protobuf.py): a channel of bytes
        message = m.PoseInFrame if kind == "pose" else m.LaserScan
        return foxglove.Channel(
            topic, schema=message.get_schema(), message_encoding="protobuf", context=context
        )
    cls = {"log": channels.LogChannel, "scene": channels.SceneUpdateChannel}[kind]
    return cls(topic, context=context)


def encode(kind: str, payload: tuple) -> object:
    """The message of one payload (a value channel's: `encoder`, which knows its schema)."""
    if kind == "pose":
        t, x, y, heading = payload
        return protobuf.pose_in_frame(_FRAME, t, x / 1000, y / 1000, heading)
    if kind == "scan":
        t, x, y, heading, ranges, offset = payload  # float64 bytes in mm (cheap to send)
        n = len(ranges) // 8
        metres = np.frombuffer(ranges) + offset
        metres /= 1000
        end = 2 * math.pi * (n - 1) / max(n, 1)
        return protobuf.laser_scan(_FRAME, t, x / 1000, y / 1000, heading, end, metres.tobytes())
    if kind == "plans":
        cycle, t, rows = payload
        return plans_message(cycle, t, plans_body(rows))
    from foxglove import messages as m

    if kind == "log":
        t, level, text = payload
        level = {"info": m.LogLevel.Info, "warning": m.LogLevel.Warning, "error": m.LogLevel.Error}[
            level
        ]
        return m.Log(timestamp=_stamp(t), level=level, message=text, name="grl")
    if kind == "scene":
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
    raise ValueError(f"no channel kind {kind!r}")


def encoder(kind: str, spec: object) -> Callable[[tuple], object]:
    """The message maker of one kind of channel (a value channel's from its schema)."""
    if kind == "value":
        make = value_encoder(spec)
        return lambda payload: make(*payload)
    return lambda payload: encode(kind, payload)


def plans_body(rows: list) -> str:
    """The /grl/plans rows as JSON (a recording makes it again only when they change)."""
    return ",".join(
        f'{{"name":{json.dumps(n)},"kind":"{"plan" if p else "action"}",'
        f'"running":{"true" if r else "false"},"state":{json.dumps(s)}}}'
        for n, p, r, s in rows
    )


def plans_message(cycle: int, t: float, body: str) -> bytes:
    return f'{{"cycle":{cycle},"time":{round(t, 9)!r},"plans":[{body}]}}'.encode()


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

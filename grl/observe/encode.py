"""The kinds of channel and how each turns a cycle's payload into a message.

A payload is plain data gathered in the control loop (numbers, arrays, the value of a
signal); making the message from it (JSON text, a foxglove protobuf) is done here,
by the live server in the loop's process for the channels a viewer subscribed, and by
the recording's writer process for the file (grl/observe/writer.py), so that encoding
a cycle never costs the control loop more than gathering it.

  kind     payload                                     message
  value    (cycle, time, value)                        JSON {"cycle","time","value"}
  plans    (cycle, time, [(name, is_plan, running, state)])   JSON {"cycle","time","plans"}
  log      (time, level, text)                         foxglove.Log
  pose     (time, x, y, heading)                       foxglove.PoseInFrame
  scan     (time, x, y, heading, ranges as float64 bytes)  foxglove.LaserScan
  scene    (time, id, lines, cylinders)                foxglove.SceneUpdate

Lengths arrive in millimetres and leave in metres, in the frame "world".
"""

from __future__ import annotations

import json
import math

import numpy as np

from .values import to_json

FRAME = "world"


def make_channel(kind: str, topic: str, spec: object, context):
    """A channel of this kind in a foxglove context (`spec`: a value channel's schema)."""
    import foxglove
    from foxglove import channels

    if kind == "value":
        return foxglove.Channel(
            topic, schema=spec, context=context, metadata={"signal": topic.rsplit("/", 1)[-1]}
        )
    if kind == "plans":
        return foxglove.Channel(topic, schema=PLANS_SCHEMA, context=context)
    cls = {
        "log": channels.LogChannel,
        "pose": channels.PoseInFrameChannel,
        "scan": channels.LaserScanChannel,
        "scene": channels.SceneUpdateChannel,
    }[kind]
    return cls(topic, context=context)


def encode(kind: str, payload: tuple) -> object:
    """The message of one payload."""
    if kind == "value":
        cycle, t, v = payload
        return f'{{"cycle":{cycle},"time":{round(t, 9)!r},"value":{to_json(v)}}}'.encode()
    if kind == "plans":
        cycle, t, rows = payload
        body = ",".join(
            f'{{"name":{json.dumps(n)},"kind":"{"plan" if p else "action"}",'
            f'"running":{"true" if r else "false"},"state":{json.dumps(s)}}}'
            for n, p, r, s in rows
        )
        return f'{{"cycle":{cycle},"time":{round(t, 9)!r},"plans":[{body}]}}'.encode()
    from foxglove import messages as m

    if kind == "log":
        t, level, text = payload
        level = {"info": m.LogLevel.Info, "warning": m.LogLevel.Warning, "error": m.LogLevel.Error}[
            level
        ]
        return m.Log(timestamp=_stamp(t), level=level, message=text, name="grl")
    if kind == "pose":
        t, x, y, heading = payload
        return m.PoseInFrame(timestamp=_stamp(t), frame_id=FRAME, pose=_pose(x, y, heading))
    if kind == "scan":
        t, x, y, heading, ranges = payload  # ranges: float64 bytes (cheap to send)
        ranges = (np.frombuffer(ranges) / 1000).tolist()
        n = len(ranges)
        return m.LaserScan(
            timestamp=_stamp(t),
            frame_id=FRAME,
            pose=_pose(x, y, heading),
            start_angle=0.0,
            end_angle=2 * math.pi * (n - 1) / max(n, 1),
            ranges=ranges,
        )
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

"""`grl robot --foxglove --record` and `grl bridge --record`, on loopback: the served
robot seen live by a Foxglove protocol client and both sides' MCAP files read back with
`mcap` (not grl's code)."""

from __future__ import annotations

import json
import re
import struct
import time

import pytest
from bridge_helpers import endpoint
from protobuf_helpers import fields

pytest.importorskip("foxglove", reason="the observe extra: pip install 'grl[observe]'")
pytest.importorskip("mcap", reason="the observe extra: pip install 'grl[observe]'")
websockets = pytest.importorskip("websockets", reason="the test extra: pip install 'grl[test]'")
from websockets.sync.client import connect  # noqa: E402

pytestmark = pytest.mark.slow  # processes and loopback sockets


def read_mcap(path) -> tuple[dict, dict, dict]:
    """{topic: schema name}, {topic: [(log_time, data)]}, {metadata name: dict}."""
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        schemas = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
        messages: dict[str, list] = {}
        for _, channel, message in reader.iter_messages(log_time_order=True):
            messages.setdefault(channel.topic, []).append((message.log_time, message.data))
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return schemas, messages, metadata


def position(pose_in_frame: bytes) -> tuple[float, float]:
    """x, y of a foxglove.PoseInFrame (pose 3, position 1, x 1, y 2), in metres."""
    p = fields(fields(fields(pose_in_frame)[3])[1])
    return p.get(1, 0.0), p.get(2, 0.0)


def foxglove_url(robot, timeout: float = 20.0) -> str:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        m = re.search(r"foxglove: (ws://127\.0\.0\.1:\d+)", robot.stderr)
        if m:
            return m.group(1)
        time.sleep(0.05)
    raise AssertionError(f"no foxglove line: {robot.stderr!r}")


def test_the_served_robot_is_watched_live_and_both_sides_record(grl, tmp_path):
    ep = endpoint()
    robot_file, bridge_file = tmp_path / "robot.mcap", tmp_path / "bridge.mcap"
    robot = grl(
        "robot",
        "--world",
        "corridor",
        "--listen",
        ep,
        "--seconds",
        "60",
        "--record",
        str(robot_file),
        "--foxglove",
        "127.0.0.1:0",
    )
    robot.wait_for("robot:")
    with connect(foxglove_url(robot), subprotocols=["foxglove.sdk.v1"], open_timeout=30) as ws:
        assert json.loads(ws.recv(timeout=30))["op"] == "serverInfo"
        chans: dict[str, dict] = {}
        wanted = {"/grl/world", "/grl/pose", "/grl/sonar", "/grl/path"}
        while not wanted <= chans.keys():
            msg = json.loads(ws.recv(timeout=30))
            if msg["op"] == "advertise":
                chans.update({c["topic"]: c for c in msg["channels"]})
        assert chans["/grl/sonar"]["schemaName"] == "foxglove.LaserScan"
        assert not any(t.startswith("/grl/outputs/") for t in chans)  # no program runs here
        subs = {1: "/grl/pose", 2: "/grl/world"}
        ws.send(
            json.dumps(
                {
                    "op": "subscribe",
                    "subscriptions": [
                        {"id": i, "channelId": chans[t]["id"]} for i, t in subs.items()
                    ],
                }
            )
        )
        got: dict[str, list] = {"/grl/pose": [], "/grl/world": []}
        while len(got["/grl/pose"]) < 5 or not got["/grl/world"]:
            frame = ws.recv(timeout=30)
            if isinstance(frame, bytes) and frame[0] == 1:
                sub, log_time = struct.unpack_from("<IQ", frame, 1)
                got[subs[sub]].append((log_time, frame[13:]))
    from grl.sim import load_world

    x, y = load_world("corridor").start[:2]  # in mm; no command yet: it stands there
    assert position(got["/grl/pose"][-1][1]) == pytest.approx((x / 1000, y / 1000))
    times = [t for t, _ in got["/grl/pose"]]
    assert times == sorted(times)  # the first may come twice: the latched one, resent

    bridge = grl(
        "bridge",
        "examples/wall-follow.grl",
        "--robot",
        "turtlebot",
        "--connect",
        ep,
        "--seconds",
        "4",
        "--record",
        str(bridge_file),
    )
    assert bridge.finish(timeout=60) == 0, bridge.stderr
    assert robot.finish(interrupt=True) == 0, robot.stderr
    assert "Traceback" not in robot.stderr + bridge.stderr

    schemas, messages, metadata = read_mcap(robot_file)
    assert schemas["/grl/pose"] == "foxglove.PoseInFrame"
    assert schemas["/grl/sonar"] == "foxglove.LaserScan"
    assert len(messages["/grl/world"]) == 1  # latched: once
    poses = messages["/grl/pose"]
    assert len(poses) > 40 and len(messages["/grl/sonar"]) == len(poses)
    times = [t for t, _ in poses]
    assert times == sorted(times)
    assert position(poses[-1][1])[0] > position(poses[0][1])[0] + 0.2  # the bridge drove it
    scan = fields(messages["/grl/sonar"][-1][1])
    assert len(scan[6]) == 360 * 8  # the 360 beams it serves, as float64
    assert metadata["grl"]["host"] == "grl robot, world corridor"
    assert metadata["grl.end"]["cycles"] == str(len(poses))

    schemas, messages, metadata = read_mcap(bridge_file)
    sonar = [json.loads(d) for _, d in messages["/grl/inputs/sonar"]]
    base = [json.loads(d) for _, d in messages["/grl/outputs/base"]]
    assert [m["cycle"] for m in sonar] == list(range(len(sonar))) and len(sonar) > 40
    assert [m["cycle"] for m in base] == [m["cycle"] for m in sonar]
    assert all(len(m["value"]) == 16 for m in sonar)
    assert any(m["value"]["translation"] > 0 for m in base)
    times = [t for t, _ in messages["/grl/outputs/base"]]
    assert times == sorted(times)
    assert metadata["grl"]["host"] == "grl bridge, robot turtlebot"

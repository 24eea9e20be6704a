"""The channel kinds (grl/observe/encode.py's CHANNELS) take a kind added from outside.

docs/observe.md ("Adding a channel kind") adds a battery channel as one entry, in a module
of its own (`battery.py`), and a host that records it. The tests here take both blocks
from the page as they stand: the module is written to a folder, the host runs in it, and
the recording (made by the writer process, which imports the module by name) holds the
messages the entry makes; a live viewer gets the same; the table is left as it was.
"""

from __future__ import annotations

import contextlib
import json
import re
import struct
import sys
from pathlib import Path

import pytest
from observe_helpers import read_mcap, values

from grl import Runtime
from grl.observe import Observer
from grl.observe import encode as channels
from grl.observe.observer import Topic

DOCS = Path(__file__).resolve().parent.parent.parent / "docs" / "observe.md"
BUILT_IN = ["value", "plans", "plan", "arbitration", "log", "pose", "scan", "scene"]


def _blocks() -> tuple[str, str]:
    """The section's two Python blocks: the module battery.py and its host."""
    text = DOCS.read_text(encoding="utf-8")
    section = text.split("### Adding a channel kind", 1)[1]
    module, host = re.findall(r"```python\n(.*?)```", section, re.S)[:2]
    return module, host


@pytest.fixture
def battery_folder(tmp_path, monkeypatch):
    """A folder holding the docs' battery.py, as the current folder and on sys.path."""
    module, _ = _blocks()
    (tmp_path / "battery.py").write_text(module, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop("battery", None)
    yield tmp_path
    sys.modules.pop("battery", None)


def test_grl_defines_its_kinds_in_the_table():
    assert list(channels.CHANNELS) == BUILT_IN
    assert channels.BUILT_IN == channels.CHANNELS
    assert [k for k in BUILT_IN if channels.CHANNELS[k].bytes] == [
        "value",
        "plans",
        "plan",
        "arbitration",
        "pose",
        "scan",
    ]


def test_a_kind_is_added_once_and_removed():
    def make(topic, spec, context):
        return None

    toy = channels.ChannelKind("toy", make, lambda payload: repr(payload).encode(), True)
    with channels.added(toy):
        assert channels.encode("toy", (1, 2)) == b"(1, 2)"
        assert channels.encoder("toy", None)((3,)) == b"(3,)"
        assert channels.opened("toy") is toy  # sent whole to the writer: not built in
        assert channels.opened("pose") == "pose"
        with pytest.raises(ValueError, match="channel kind toy is already defined"):
            channels.add(toy._replace(encode=repr))
        with pytest.raises(ValueError, match="channel kind pose is already defined"):
            channels.add(toy._replace(name="pose"))
    assert list(channels.CHANNELS) == BUILT_IN
    with pytest.raises(ValueError, match="no channel kind 'toy'"):
        channels.encode("toy", (1, 2))


def test_a_kind_grl_defines_replaced_by_a_host_goes_to_the_writer_as_its_entry():
    def make(topic, spec, context):
        return None

    saved = dict(channels.CHANNELS)
    pose = saved["pose"]
    mine = pose._replace(encode=repr)
    channels.remove("pose")
    try:
        with channels.added(mine):
            assert channels.opened("pose") is mine
            # the writer's side: its table takes the host's entry in place of its own
            assert channels.adopt(mine) == "pose" and channels.CHANNELS["pose"] is mine
            assert channels.encode("pose", (1,)) == "(1,)"
    finally:  # the table as it was, in its order
        for name in list(channels.CHANNELS):
            channels.remove(name)
        for kind in saved.values():
            channels.add(kind)
    assert list(channels.CHANNELS) == BUILT_IN and channels.opened("pose") == "pose"
    toy = channels.ChannelKind("toy", make, repr, True)
    try:
        assert channels.adopt(toy) == "toy" and channels.adopt(toy) == "toy"
        other = toy._replace(encode=str)
        channels.adopt(other)
        assert channels.CHANNELS["toy"] is other and channels.encode("toy", (1,)) == "(1,)"
    finally:
        channels.remove("toy")


def test_a_kind_gives_encode_or_of_spec_not_both():
    def make(topic, spec, context):
        return None

    with pytest.raises(ValueError, match="toy: give one of encode and of_spec"):
        channels.add(channels.ChannelKind("toy", make, None, True))
    with pytest.raises(ValueError, match="toy: give one of encode and of_spec"):
        channels.add(channels.ChannelKind("toy", make, repr, True, lambda spec: repr))
    assert "toy" not in channels.CHANNELS
    with pytest.raises(ValueError, match="a value channel's messages need its spec"):
        channels.encode("value", (0, 0.0, 1.0))


@pytest.mark.slow  # the recording's writer is a process
def test_a_topic_of_a_kind_not_in_the_table_is_refused(tmp_path):
    rt = Runtime(dt=0.05)
    obs = Observer(rt, record=str(tmp_path / "run.mcap"))
    with pytest.raises(ValueError, match="no channel kind 'battery'"):
        Topic(obs, "battery", "/robot/battery")
    obs.close()


@pytest.mark.slow  # the recording's writer is a process
def test_the_docs_battery_channel_is_recorded_by_the_writer_process(battery_folder):
    _, host = _blocks()
    exec(compile(host, "docs/observe.md", "exec"), {"__name__": "host"})
    assert "battery" not in channels.CHANNELS  # `with added(...)` put the table back
    rec = read_mcap(battery_folder / "battery.mcap")
    name, encoding, schema, message_encoding = rec["channels"]["/robot/battery"]
    assert (name, encoding, message_encoding) == ("robot.battery", "jsonschema", "json")
    import battery

    assert json.loads(schema) == battery.SCHEMA
    got = values(rec, "/robot/battery")
    assert got[0] == {"time": 0.0, "volts": 12.6, "charging": False}  # as the page says
    assert [m["volts"] for m in got] == [12.6, 12.5, 12.4]
    assert [m["charging"] for m in got] == [False, False, False]
    # each message at the time the host gave, which is the cycle's: the base's too
    times = [t for t, _ in rec["messages"]["/robot/battery"]]
    assert times == [t for t, _ in rec["messages"]["/grl/outputs/base"]]
    assert [round(m["time"] * 1e9) for m in got] == times
    assert [m["value"]["translation"] for m in values(rec, "/grl/outputs/base")] == [100.0] * 3


@pytest.mark.slow  # a server on a loopback port
def test_the_docs_battery_channel_is_served_live(battery_folder):
    websockets = pytest.importorskip("websockets", reason="the test extra")
    import battery
    from battery import BATTERY
    from websockets.sync.client import connect

    rt = Runtime(dt=0.05)
    rt.eval("(define-output base (rt-vector 0.0 100.0))")
    with channels.added(BATTERY), contextlib.ExitStack() as stack:
        obs = Observer(rt, serve=("127.0.0.1", 0))
        stack.callback(obs.close)
        topic = Topic(obs, "battery", "/robot/battery")
        ws = stack.enter_context(
            connect(obs.server.url, subprotocols=["foxglove.sdk.v1"], open_timeout=30)
        )
        assert json.loads(ws.recv(timeout=30))["op"] == "serverInfo"
        chans: dict[str, dict] = {}
        while "/robot/battery" not in chans:
            msg = json.loads(ws.recv(timeout=30))
            if msg["op"] == "advertise":
                chans.update({c["topic"]: c for c in msg["channels"]})
        chan = chans["/robot/battery"]
        assert (chan["schemaName"], chan["encoding"]) == ("robot.battery", "json")
        assert json.loads(chan["schema"]) == battery.SCHEMA
        sub = {"id": 1, "channelId": chan["id"]}
        ws.send(json.dumps({"op": "subscribe", "subscriptions": [sub]}))
        got: list[tuple[int, dict]] = []
        for k in range(200):  # until the subscription is in: each cycle's message after it
            rt.step()
            obs.publish()
            topic.log((rt.time, 12.0 + k / 100, True), round(rt.time * 1e9))
            try:
                while True:
                    frame = ws.recv(timeout=0.05)
                    if isinstance(frame, bytes) and frame[0] == 1:
                        _, log_time = struct.unpack_from("<IQ", frame, 1)
                        got.append((log_time, json.loads(frame[13:])))
            except TimeoutError:
                pass
            except websockets.ConnectionClosed:
                break
            if len(got) >= 5:
                break
    assert len(got) >= 5
    for log_time, m in got:
        assert m["charging"] is True and round(m["time"] * 1e9) == log_time
        assert m["volts"] == round(12.0 + round(m["time"] / 0.05) / 100, 2)
    assert "battery" not in channels.CHANNELS

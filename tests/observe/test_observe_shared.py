"""Recording and serving at once: a message a viewer got goes to the file as it was made,
and the file is the one the same run makes without a viewer (docs/observe.md)."""

from __future__ import annotations

import json
import struct
import threading

import pytest
from observe_helpers import EXAMPLES, read_mcap

websockets = pytest.importorskip("websockets", reason="the test extra: pip install 'grl[test]'")
from websockets.sync.client import connect  # noqa: E402

from grl import Runtime  # noqa: E402
from grl.observe import Observer, watch_simulation  # noqa: E402
from grl.sim import Simulation, load_world  # noqa: E402

pytestmark = pytest.mark.slow  # a server on a loopback port, a writer process

CYCLES = 400


class Viewer(threading.Thread):
    """A client that subscribes to every channel the server advertises and counts, per
    topic, the messages it gets until the server stops."""

    def __init__(self, url: str) -> None:
        super().__init__(daemon=True)
        self.url = url
        self.got: dict[str, int] = {}
        self.topics: dict[int, str] = {}

    def run(self) -> None:
        with connect(self.url, subprotocols=["foxglove.sdk.v1"], open_timeout=30) as ws:
            try:
                while True:
                    frame = ws.recv(timeout=60)
                    if isinstance(frame, bytes):
                        if frame[0] == 1:  # a message: its subscription, log time, data
                            (sub,) = struct.unpack_from("<I", frame, 1)
                            topic = self.topics[sub]
                            self.got[topic] = self.got.get(topic, 0) + 1
                        continue
                    msg = json.loads(frame)
                    if msg["op"] == "advertise":
                        subs = []
                        for c in msg["channels"]:
                            sub = len(self.topics) + 1
                            self.topics[sub] = c["topic"]
                            subs.append({"id": sub, "channelId": c["id"]})
                        ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
            except websockets.ConnectionClosed:
                pass  # the run ended and the server stopped


def run(program: str, world: str, path, serve: bool) -> dict[str, int] | None:
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / program))
    sim = Simulation(rt, load_world(world))
    obs = Observer(
        rt,
        record=str(path),
        serve=("127.0.0.1", 0) if serve else None,
        watch=["go-to"] if program == "patrol.grl" else [],
        program=str(EXAMPLES / program),
    )
    watch_simulation(obs, sim)
    viewer = None
    if serve:
        assert obs.server is not None
        sim.step()
        obs.publish()  # the value channels are opened at the first cycle
        viewer = Viewer(obs.server.url)
        viewer.start()
        obs.wait_for_viewer()
    for _ in range(CYCLES if viewer is None else CYCLES - 1):
        sim.step()
        obs.publish()
    obs.close()
    if viewer is not None:
        viewer.join(timeout=60)
        return viewer.got
    return None


@pytest.mark.parametrize(
    "program, world", [("patrol.grl", "arena"), ("wall-follow.grl", "corridor")]
)
def test_a_recording_made_while_a_viewer_watches_is_the_one_made_without(tmp_path, program, world):
    got = run(program, world, tmp_path / "served.mcap", serve=True)
    run(program, world, tmp_path / "alone.mcap", serve=False)
    served, alone = read_mcap(tmp_path / "served.mcap"), read_mcap(tmp_path / "alone.mcap")
    assert served["channels"] == alone["channels"]
    assert served["messages"].keys() == alone["messages"].keys()
    for topic, messages in alone["messages"].items():
        assert served["messages"][topic] == messages, topic
    # the viewer got every cycle's values, pose and sonar: those messages were made in the
    # host (the writer would have made its own otherwise, which the file does not show)
    assert got is not None
    for topic in ["/grl/outputs/base", "/grl/plans", "/grl/pose", "/grl/sonar"]:
        assert got.get(topic, 0) >= CYCLES - 50, (topic, got)
    assert len(alone["messages"]["/grl/outputs/base"]) == CYCLES

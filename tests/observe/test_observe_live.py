"""`grl sim --foxglove`: a WebSocket client speaking the Foxglove protocol on loopback.

The protocol (foxglove.sdk.v1): the server sends a JSON `serverInfo`, then `advertise`
with its channels; the client sends `subscribe`; each message comes as a binary frame
(opcode 1, subscription id u32, log time u64, the payload), all little-endian.
"""

from __future__ import annotations

import json
import re
import socket
import struct
import subprocess
import sys

import pytest
from observe_helpers import EXAMPLES

websockets = pytest.importorskip("websockets", reason="the test extra: pip install 'grl[test]'")
from websockets.sync.client import connect  # noqa: E402

from grl import Runtime  # noqa: E402
from grl.sim import Simulation, load_world  # noqa: E402

CYCLES = 300


def start_sim(*args: str) -> tuple[subprocess.Popen, str]:
    """grl sim with a live view on a free loopback port: the process and its URL."""
    p = subprocess.Popen(
        [sys.executable, "-m", "grl", "sim", *args, "--foxglove", "127.0.0.1:0", "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    line = p.stderr.readline()
    m = re.search(r"foxglove: (ws://127\.0\.0\.1:\d+)", line)
    if m is None:
        p.kill()
        raise AssertionError(f"no foxglove line: {line!r} {p.communicate(timeout=30)}")
    return p, m.group(1)


def channels_of(ws, wanted: set[str]) -> dict[str, dict]:
    """serverInfo first, then advertise messages until every wanted topic is there."""
    info = json.loads(ws.recv(timeout=30))
    assert info["op"] == "serverInfo" and info["name"] == "grl"
    found: dict[str, dict] = {}
    while not wanted <= found.keys():
        msg = json.loads(ws.recv(timeout=30))
        if msg["op"] == "advertise":
            found.update({c["topic"]: c for c in msg["channels"]})
    return found


def subscribe(ws, chans: dict, topics: list[str]) -> dict[int, str]:
    subs = {i + 1: t for i, t in enumerate(topics)}
    ws.send(
        json.dumps(
            {
                "op": "subscribe",
                "subscriptions": [{"id": i, "channelId": chans[t]["id"]} for i, t in subs.items()],
            }
        )
    )
    return subs


def test_a_viewer_gets_the_channels_and_the_values_the_runtime_computed():
    p, url = start_sim(
        str(EXAMPLES / "wall-follow.grl"),
        "--world",
        "corridor",
        "--cycles",
        str(CYCLES),
        "--watch",
        "front,right",
    )
    try:
        with connect(url, subprotocols=["foxglove.sdk.v1"], open_timeout=30) as ws:
            assert ws.subprotocol == "foxglove.sdk.v1"
            topics = [
                "/grl/signals/front",
                "/grl/signals/right",
                "/grl/outputs/base",
                "/grl/inputs/sonar",
                "/grl/plans",
                "/grl/log",
                "/grl/pose",
                "/grl/sonar",
                "/grl/world",
                "/grl/path",
            ]
            chans = channels_of(ws, set(topics))
            front = chans["/grl/signals/front"]
            assert front["encoding"] == "json" and front["schemaEncoding"] == "jsonschema"
            assert json.loads(front["schema"])["properties"]["value"] == {"type": "number"}
            assert chans["/grl/pose"]["schemaName"] == "foxglove.PoseInFrame"
            subs = subscribe(ws, chans, ["/grl/signals/front", "/grl/outputs/base", "/grl/world"])
            got: dict[str, list] = {t: [] for t in subs.values()}
            try:
                while True:
                    frame = ws.recv(timeout=60)
                    if isinstance(frame, bytes) and frame[0] == 1:
                        sub, log_time = struct.unpack_from("<IQ", frame, 1)
                        got[subs[sub]].append((log_time, frame[13:]))
            except websockets.ConnectionClosed:
                pass  # the run ended and the server stopped
        assert p.wait(timeout=60) == 0, p.stderr.read()
    finally:
        p.kill()
    # the same program on the same robot, here through the public API
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / "wall-follow.grl"))
    sim = Simulation(rt, load_world("corridor"))
    trace = rt.trace(["front", "base"])
    sim.run(CYCLES)
    fronts = [json.loads(d) for _, d in got["/grl/signals/front"]]
    assert [m["cycle"] for m in fronts] == list(range(CYCLES))  # every cycle, in order
    assert [m["value"] for m in fronts] == trace.column("front")
    assert [t for t, _ in got["/grl/signals/front"]] == [
        round(k * 0.05 * 1e9) for k in range(CYCLES)
    ]
    bases = [json.loads(d)["value"] for _, d in got["/grl/outputs/base"]]
    assert bases == [
        {"rotation": b["rotation"], "translation": b["translation"]} for b in trace.column("base")
    ]
    assert len(got["/grl/world"]) >= 1  # latched: sent to a viewer that subscribed late


def test_the_older_subprotocol_alone_is_refused():
    p, url = start_sim(str(EXAMPLES / "patrol.grl"), "--cycles", "10")
    try:
        with pytest.raises(websockets.InvalidHandshake):
            with connect(url, subprotocols=["foxglove.websocket.v1"], open_timeout=30) as ws:
                ws.recv(timeout=10)
    finally:
        p.kill()
        p.wait(timeout=30)


def test_a_viewer_that_never_reads_costs_messages_not_cycles():
    """It subscribes to everything and reads nothing more (the client's queue holds one
    message, so it stops taking data off its socket): the run still ends with every
    cycle run, while megabytes of messages are left unread."""
    cycles = 8000
    p, url = start_sim(
        str(EXAMPLES / "wall-follow.grl"),
        "--world",
        "corridor",
        "--cycles",
        str(cycles),
        "--watch",
        "front,right",
    )
    try:
        with connect(url, subprotocols=["foxglove.sdk.v1"], open_timeout=30, max_queue=1) as ws:
            ws.socket.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
            chans = channels_of(ws, {"/grl/inputs/sonar", "/grl/sonar", "/grl/pose"})
            subscribe(ws, chans, sorted(chans))
            out, err = p.communicate(timeout=240)  # bounded: a stalled loop fails here
        assert p.returncode == 0, err
        assert out.splitlines()[0] == f"simulated {cycles} cycles (400.00 s) in world corridor"
    finally:
        p.kill()

"""The live view with several viewers (issue 23): no viewer gets one cycle twice, a viewer
of a quiet channel gets its last message once, and `grl sim --foxglove` ends on time
after a heavy session: 20 viewers, one that never reads, and a client subscribing and
unsubscribing without end. Everything on 127.0.0.1, on free ports, bounded."""

from __future__ import annotations

import contextlib
import json
import re
import struct
import subprocess
import sys
import threading
import time

import pytest
from observe_helpers import EXAMPLES

websockets = pytest.importorskip("websockets", reason="the test extra: pip install 'grl[test]'")
from websockets.sync.client import connect  # noqa: E402

from grl import Runtime  # noqa: E402
from grl.observe import Observer  # noqa: E402

pytestmark = pytest.mark.slow

PROTOCOL = ["foxglove.sdk.v1"]


class Viewer:
    """A Foxglove client: its channels, its subscriptions, what arrived on each."""

    def __init__(self, url: str, topics: set[str]) -> None:
        self._stack = contextlib.ExitStack()
        self.ws = self._stack.enter_context(connect(url, subprotocols=PROTOCOL, open_timeout=30))
        info = json.loads(self.ws.recv(timeout=30))
        assert info["op"] == "serverInfo"
        self.channels: dict[str, int] = {}
        while not topics <= self.channels.keys():
            msg = json.loads(self.ws.recv(timeout=30))
            if msg["op"] == "advertise":
                self.channels.update({c["topic"]: c["id"] for c in msg["channels"]})
        self.subs: dict[int, str] = {}
        self.got: dict[str, list[tuple[int, bytes]]] = {}

    def subscribe(self, *topics: str) -> None:
        subs = {len(self.subs) + i + 1: t for i, t in enumerate(topics)}
        self.subs.update(subs)
        for t in topics:
            self.got.setdefault(t, [])
        ask = [{"id": i, "channelId": self.channels[t]} for i, t in subs.items()]
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": ask}))

    def read(self, seconds: float) -> None:
        """Take what arrives for `seconds` (or until the server closes)."""
        end = time.monotonic() + seconds
        while (left := end - time.monotonic()) > 0:
            try:
                frame = self.ws.recv(timeout=left)
            except TimeoutError:
                return
            except websockets.ConnectionClosed:
                return
            if isinstance(frame, bytes) and frame[0] == 1:
                sub, log_time = struct.unpack_from("<IQ", frame, 1)
                self.got[self.subs[sub]].append((log_time, frame[13:]))

    def cycles(self, topic: str) -> list[int]:
        return [json.loads(data)["cycle"] for _, data in self.got[topic]]

    def close(self) -> None:
        self._stack.close()


@pytest.fixture
def served():
    """An Observer serving a small program on a free loopback port, its cycles run by
    the test; every viewer made is closed, and the observer."""
    rt = Runtime(dt=0.05)
    rt.eval("(define-signal count cycle)\n(define-output base (rt-vector 0.0 (* 10 cycle)))")
    obs = Observer(rt, serve=("127.0.0.1", 0), watch=["count"])
    viewers: list[Viewer] = []

    def viewer(*topics: str) -> Viewer:
        v = Viewer(obs.server.url, set(topics))
        viewers.append(v)
        v.subscribe(*topics)
        return v

    def cycle(n: int = 1) -> None:
        for _ in range(n):
            with rt.lock:
                rt.step()
                obs.publish()

    yield viewer, cycle
    for v in viewers:
        v.close()
    obs.close()


def test_a_viewer_of_a_quiet_channel_gets_its_last_message_once(served):
    viewer, cycle = served
    cycle(3)  # no viewer yet: cycle 2 is the last, kept
    first = viewer("/grl/signals/count")
    first.read(1.0)  # many looks of the latch: one resend only
    assert first.cycles("/grl/signals/count") == [2]
    cycle(2)
    first.read(0.5)
    assert first.cycles("/grl/signals/count") == [2, 3, 4]


def test_a_viewer_subscribing_beside_another_gives_neither_a_cycle_twice(served):
    viewer, cycle = served
    cycle(2)
    first = viewer("/grl/signals/count", "/grl/outputs/base")
    first.read(0.5)
    second = viewer("/grl/signals/count")  # the first has cycle 1: no resend to both
    second.read(0.5)
    cycle(2)
    first.read(0.5)
    second.read(0.5)
    assert first.cycles("/grl/signals/count") == [1, 2, 3]
    assert first.cycles("/grl/outputs/base") == [1, 2, 3]
    assert second.cycles("/grl/signals/count") == [2, 3]  # from the next cycle on


def test_a_viewer_joining_a_running_program_gets_no_cycle_twice():
    # a real-time run: the latched message and the live one of one cycle used to both
    # arrive, with equal log times, and every subscription resent to every viewer
    p = subprocess.Popen(
        [sys.executable, "-m", "grl", "sim", str(EXAMPLES / "wander.grl"), "--realtime"]
        + ["--seconds", "4", "--foxglove", "127.0.0.1:0", "--quiet", "--watch", "front"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        url = re.search(r"ws://\S+", p.stderr.readline()).group(0)
        topics = ("/grl/signals/front", "/grl/outputs/base", "/grl/pose")
        first = Viewer(url, set(topics))
        first.subscribe(*topics)
        first.read(1.0)
        second = Viewer(url, set(topics))
        for t in topics:  # panel by panel, as Foxglove does
            second.subscribe(t)
            second.read(0.2)
        for v in (first, second):
            v.read(1.0)
            for t in topics:
                times = [log_time for log_time, _ in v.got[t]]
                assert times, t
                assert times == sorted(set(times)), (t, times)  # each cycle once, in order
            cycles = v.cycles("/grl/signals/front")
            assert cycles == list(range(cycles[0], cycles[0] + len(cycles)))
        assert p.wait(timeout=60) == 0
    finally:
        p.kill()
        p.wait(timeout=30)


def test_grl_sim_ends_on_time_after_a_heavy_session():
    p = subprocess.Popen(
        [sys.executable, "-m", "grl", "sim", str(EXAMPLES / "wander.grl"), "--realtime"]
        + ["--seconds", "3", "--foxglove", "127.0.0.1:0", "--quiet"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    stop = threading.Event()
    pairs = [0]
    failures: list[BaseException] = []

    def guarded(work):
        def run():
            try:
                work()
            except websockets.ConnectionClosed:
                pass  # the server stopped: the run is over
            except BaseException as e:  # reported by the test
                failures.append(e)

        return threading.Thread(target=run, daemon=True)

    def reader():
        v = Viewer(url, {"/grl/outputs/base"})
        v.subscribe("/grl/outputs/base")
        while not stop.is_set() and v.ws.close_code is None:
            v.read(0.5)
        times = [t for t, _ in v.got["/grl/outputs/base"]]
        assert times == sorted(set(times))  # never a cycle twice

    def sleeper():  # subscribes to everything and never reads
        v = Viewer(url, {"/grl/outputs/base"})
        v.subscribe(*v.channels)
        stop.wait(60)

    def churn():  # subscribe and unsubscribe, without end, until the server is gone
        v = Viewer(url, {"/grl/outputs/base"})
        channel = v.channels["/grl/outputs/base"]
        while not stop.is_set():
            pairs[0] += 1
            n = pairs[0]
            v.ws.send(
                json.dumps({"op": "subscribe", "subscriptions": [{"id": n, "channelId": channel}]})
            )
            v.ws.send(json.dumps({"op": "unsubscribe", "subscriptionIds": [n]}))

    try:
        url = re.search(r"ws://\S+", p.stderr.readline()).group(0)
        threads = [guarded(reader) for _ in range(20)] + [guarded(sleeper), guarded(churn)]
        for t in threads:
            t.start()
        try:
            out, err = p.communicate(timeout=60)  # a hang is a failure, not a wait
        except subprocess.TimeoutExpired:
            raise AssertionError(
                f"grl sim did not end after {pairs[0]} subscribe/unsubscribe pairs"
            ) from None
        assert p.returncode == 0, err
        assert "simulated 60 cycles (3.00 s) in world arena" in out  # the summary
        assert pairs[0] >= 1000
        stop.set()
        for t in threads:
            t.join(timeout=30)
        assert not failures, failures
    finally:
        stop.set()
        p.kill()
        p.wait(timeout=30)

"""SPEC §10.1 on the bridge's own failures: whatever goes wrong between a cycle and its
publish (a commanders check that raises, Ctrl-C in the middle of a cycle), the robot's
last command is a zero; and a close whose zero cannot be sent still undeclares everything.
An in-process bridge on a transport that keeps what it is given."""

from __future__ import annotations

import pytest
from bridge_helpers import STORE

from grl import GrlError, Runtime
from grl.bridge import Bridge

TWIST = "geometry_msgs/msg/Twist"
DRIVE = "(define-output base (rt-vector 0.5 100.0))"  # 0.5 rad/s, 100 mm/s: no inputs


class Kept:
    """A transport in memory that keeps every message, and fails where a test says."""

    name = "kept"

    def __init__(self) -> None:
        self.sent: dict[str, list[bytes]] = {}
        self.check_fails = False  # publishers_of raises (a middleware's own error)
        self.put_fails = False  # every send raises (the session died under the bridge)
        self.closed = False
        self.undeclared = 0

    def publisher(self, topic, msgtype, qos):
        return _Endpoint(self, topic)

    def subscriber(self, topic, msgtype, qos, callback):
        return _Endpoint(self, topic)

    def publishers_of(self, topic: str) -> list[str]:
        if self.check_fails:
            raise RuntimeError("the graph is gone")
        return []

    def close(self) -> None:
        self.closed = True

    def twists(self) -> list[tuple[float, float]]:
        out = [STORE.deserialize_cdr(b, TWIST) for b in self.sent.get("/cmd_vel", [])]
        return [(t.angular.z, t.linear.x) for t in out]


class _Endpoint:
    def __init__(self, transport: Kept, topic: str) -> None:
        self.transport, self.topic = transport, topic

    def put(self, data: bytes) -> None:
        if self.transport.put_fails:
            raise RuntimeError("session closed")
        self.transport.sent.setdefault(self.topic, []).append(bytes(data))

    def undeclare(self) -> None:
        self.transport.undeclared += 1


def bridge_on(transport: Kept, reports: list[str]) -> Bridge:
    rt = Runtime(dt=0.05)
    rt.eval(DRIVE)
    return Bridge(rt, "turtlebot", transport, report=reports.append)


def test_a_commanders_check_that_fails_leaves_the_robot_a_zero():
    transport, reports = Kept(), []
    bridge = bridge_on(transport, reports)
    try:
        bridge.step()
        assert transport.twists()[-1] == pytest.approx((0.5, 0.1))  # the program drives
        transport.check_fails = True
        with pytest.raises(RuntimeError, match="the graph is gone"):
            bridge.step()
        assert transport.twists()[-1] == (0.0, 0.0)  # not the moving command of before
        assert bridge.commanded["base"] == "zero"
    finally:
        transport.check_fails = False
        bridge.close()


def test_ctrl_c_in_the_middle_of_a_cycle_leaves_the_robot_a_zero():
    transport, reports = Kept(), []
    bridge = bridge_on(transport, reports)
    try:
        bridge.step()
        assert transport.twists()[-1] == pytest.approx((0.5, 0.1))

        def interrupt(value):
            raise KeyboardInterrupt

        bridge.rt.on_output("base", interrupt)  # the host's callback, inside the cycle
        with pytest.raises(KeyboardInterrupt):
            bridge.step()
        assert transport.twists()[-1] == (0.0, 0.0)  # at once, not the holder's later zero
    finally:
        bridge.close()


def test_a_close_whose_zero_cannot_be_sent_still_undeclares_everything():
    transport, reports = Kept(), []
    bridge = bridge_on(transport, reports)
    bridge.step()
    transport.put_fails = True
    bridge.close()  # no traceback: the host still prints its summary
    assert transport.undeclared == 1  # the transport is the host's, left open
    assert reports[-1] == "the bridge could not send its last zero command: session closed"
    bridge.close()  # twice is harmless


TWO_OUTPUTS = """
name = "two"
[outputs.base]
topic = "cmd_vel"
type = "geometry_msgs/msg/Twist"
fields = { rotation = "angular.z", translation = "linear.x" }
scale = { translation = 0.001 }
[outputs.level]
topic = "level"
type = "std_msgs/msg/Int8"
field = "data"
"""


def test_an_output_that_cannot_be_sent_leaves_every_output_a_zero(tmp_path):
    profile = tmp_path / "two.toml"
    profile.write_text(TWO_OUTPUTS)
    rt = Runtime(dt=0.05)
    rt.eval(DRIVE + "(define-output level 1000)")  # more than an Int8 holds
    transport, reports = Kept(), []
    bridge = Bridge(rt, str(profile), transport, report=reports.append)
    try:
        with pytest.raises(GrlError, match="level is 1000, which a int8 field cannot hold"):
            bridge.step()
        # base was published before level failed: the cycle's error zeroes it too
        assert transport.twists()[-1] == (0.0, 0.0)
    finally:
        bridge.close()

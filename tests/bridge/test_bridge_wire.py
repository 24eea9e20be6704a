"""`grl bridge` against a test peer that speaks ROS 2 over Zenoh with zenoh + rosbags only:
the values and units of the turtlebot profile, REP 117 ranges, stale inputs, shutdown,
malformed messages and the fail-safe on a non-finite command or a failed cycle."""

from __future__ import annotations

import math
import signal
import time

import numpy as np
import pytest
from bridge_helpers import (
    STORE,
    TURTLEBOT,
    Feed,
    endpoint,
    float64,
    is_zero,
    laser_scan,
    odometry,
)

pytestmark = pytest.mark.slow  # processes and loopback sockets

TWIST = "geometry_msgs/msg/Twist"
ARRAY = "std_msgs/msg/Float64MultiArray"

ECHO = """
(define-input sonar (make-vector 16 3000.0))
(define-input pose-x 0.0)
(define-input pose-y 0.0)
(define-input heading 0.0)
(define-input odometer 0.0)
(define-output base (rt-vector (* 0.001 pose-x) pose-y))
(define-output echo-sonar sonar)
(define-output echo-pose (vector pose-x pose-y heading odometer))
"""

ECHO_OUTPUTS = """
[outputs.echo-sonar]
topic = "test/sonar"
type = "std_msgs/msg/Float64MultiArray"

[outputs.echo-pose]
topic = "test/pose"
type = "std_msgs/msg/Float64MultiArray"
"""


def scan_ranges() -> list[float]:
    """360 beams, one a degree from -180: each sector shows one rule of REP 117."""
    r = {deg: 2.0 for deg in range(-180, 180)}
    r[0], r[-3], r[5], r[-11] = math.nan, math.nan, 0.9, 0.4  # sector 0: NaN left out
    for d in range(12, 34):
        r[d] = math.nan  # sector 1: no valid reading
    for d in range(34, 57):
        r[d] = math.inf  # sector 2: inf and a 3.1
    r[40] = 3.1
    for d in range(57, 79):
        r[d] = math.inf  # sector 3: nothing in range
    r[90] = -math.inf  # sector 4: too close
    r[100], r[110] = 0.05, 0.3  # sector 5: below range_min
    for d in range(124, 147):
        r[d] = 3.6  # sector 6: above range_max
    r[-175], r[175] = 0.25, 0.26  # sector 8: around +-180
    for d in range(-101, -78):
        r[d] = 0.15  # sector 12: inside the rim
    r[-12] = 1.0  # sector 15
    return [r[d] for d in range(-180, 180)]


def expected_sonar(
    ranges: list[float], range_min: float = 0.12, range_max: float = 3.5
) -> list[float]:
    """The profile's rule, written out: per sector the nearest valid range in mm from
    the rim (scale 1000, offset -200, within 0..3000); +inf is 3000, -inf is 0, NaN and
    ranges outside range_min..range_max are left out; no valid reading reads 0."""
    out = []
    for k in range(16):
        found = []
        for i, r in enumerate(ranges):
            r = float(np.float32(r))  # as the wire carries it
            rel = (-180 + i - 22.5 * k + 180) % 360 - 180
            if not -11.25 <= rel < 11.25 or math.isnan(r):
                continue
            if r == math.inf:
                found.append(3000.0)
            elif r == -math.inf:
                found.append(0.0)
            elif range_min <= r <= range_max:
                found.append(min(max(r * 1000.0 - 200.0, 0.0), 3000.0))
        out.append(min(found) if found else 0.0)
    return out


@pytest.fixture
def echo(tmp_path, grl, peer):
    """A bridge running ECHO on the turtlebot profile (plus the echo outputs), the peer
    it is connected to, and a feed of scans and odometry."""
    program = tmp_path / "echo.grl"
    program.write_text(ECHO)
    profile = tmp_path / "echo.toml"
    profile.write_text(TURTLEBOT.read_text() + ECHO_OUTPUTS)
    ep = endpoint()
    p = peer(listen=ep)
    for key in ("cmd_vel", "test/sonar", "test/pose"):
        p.record(key)
    bridge = grl("bridge", str(program), "--robot", str(profile), "--connect", ep)
    bridge.wait_for("bridge:")
    p.wait("cmd_vel", TWIST, is_zero)  # no input yet: the robot is held still
    feed = Feed(p, laser_scan(scan_ranges()), odometry(1.5, -0.25, -0.5))
    yield bridge, p, feed
    feed.stop()


def driving(twist) -> bool:
    return not is_zero(twist)


def ended_with_zero(p, timeout: float = 10.0) -> list:
    """The twists `p` recorded on cmd_vel, once the last one is a zero command: the
    bridge has ended, so what it sent last is on its way (fails after `timeout`)."""
    deadline = time.monotonic() + timeout
    while True:
        twists = p.messages("cmd_vel", TWIST)
        if twists and is_zero(twists[-1]):
            return twists
        assert time.monotonic() < deadline, f"the last command was not zero: {twists[-3:]}"
        time.sleep(0.02)


def test_values_and_units_are_the_profiles(echo):
    bridge, p, feed = echo
    feed.running.set()
    twist = p.wait("cmd_vel", TWIST, driving)
    # base = (rt-vector (* 0.001 pose-x) pose-y): rad/s as is, mm/s -> m/s
    assert twist.angular.z == pytest.approx(1.5, abs=1e-9)
    assert twist.linear.x == pytest.approx(-0.25, abs=1e-9)
    assert (twist.linear.y, twist.linear.z, twist.angular.x, twist.angular.y) == (0, 0, 0, 0)
    sonar = p.wait("test/sonar", ARRAY, lambda m: m.data.any())
    assert list(sonar.data) == pytest.approx(expected_sonar(scan_ranges()), abs=1e-3)
    pose = p.wait("test/pose", ARRAY, lambda m: m.data.any())
    assert list(pose.data) == pytest.approx([1500.0, -250.0, 2 * math.pi - 0.5, 0.0], abs=1e-6)
    feed.odom = odometry(1.5 + 3.0, -0.25 + 4.0, math.pi / 2)  # 5 m on
    pose = p.wait("test/pose", ARRAY, lambda m: m.data[0] > 4000)
    assert list(pose.data) == pytest.approx([4500.0, 3750.0, math.pi / 2, 5000.0], abs=1e-6)
    assert bridge.finish(interrupt=True) == 0
    assert "Traceback" not in bridge.stderr


def test_a_stale_input_stops_the_robot_until_messages_return(echo):
    bridge, p, feed = echo
    feed.running.set()
    p.wait("cmd_vel", TWIST, driving)
    feed.pause()
    silent_since = feed.last
    # the profile's stale_ms is 500 and a cycle 50 ms: the wait is that bound plus
    # scheduling slack, so a bridge that never stops the robot fails here
    p.wait("cmd_vel", TWIST, is_zero, timeout=0.5 + 0.05 + 1.0)
    assert time.monotonic() - silent_since >= 0.45  # not before the input went stale
    # odom and scan stopped together, but the first to go stale gives the zero command:
    # scan's report may come a cycle later
    bridge.wait_for("scan: no message for 500 ms", stderr=True)
    feed.running.set()
    p.wait("cmd_vel", TWIST, driving)
    assert bridge.finish(interrupt=True) == 0
    assert "scan: no message for 500 ms" in bridge.stderr, bridge.stderr
    assert "scan: messages again" in bridge.stderr


@pytest.mark.parametrize("how", [signal.SIGINT, signal.SIGTERM])
def test_ctrl_c_or_sigterm_leaves_the_robot_with_a_zero_command(echo, how):
    bridge, p, feed = echo
    feed.running.set()
    p.wait("cmd_vel", TWIST, driving)
    bridge.proc.send_signal(how)
    assert bridge.finish() == 0
    feed.stop()
    twists = ended_with_zero(p)
    assert any(driving(t) for t in twists)
    assert "commands sent:" in bridge.stdout
    assert "zero commands:" in bridge.stdout


def test_malformed_messages_are_counted_and_never_used(echo):
    bridge, p, feed = echo
    feed.running.set()
    p.wait("cmd_vel", TWIST, driving)
    good = laser_scan(scan_ranges())
    data = bytes(STORE.serialize_cdr(good, "sensor_msgs/msg/LaserScan"))
    for bad in (b"garbage", b"\x00\x07\x00\x00" + data[4:], data[:-12], b""):
        p.put_raw("scan", bad)
    p.put("odom", odometry(math.nan, 0.0, 0.0), "nav_msgs/msg/Odometry")  # no valid reading
    feed.odom = odometry(2.0, -0.25, -0.5)  # on the same key after it: its mark
    bridge.wait_for("scan: a malformed message, not used", stderr=True)
    p.wait("cmd_vel", TWIST, lambda t: t.angular.z == pytest.approx(2.0, abs=1e-9))
    assert bridge.finish(interrupt=True) == 0
    # the NaN x never arrived: every command turned at pose-x's 1.5 m, then at the 2.0 m
    turns = [t.angular.z for t in p.messages("cmd_vel", TWIST) if driving(t)]
    assert all(
        z == pytest.approx(1.5, abs=1e-9) or z == pytest.approx(2.0, abs=1e-9) for z in turns
    )
    assert "scan: a malformed message, not used" in bridge.stderr
    assert "odom: a malformed message" not in bridge.stderr  # a failed reading, counted
    assert "odom: " in bridge.stdout and " 1 with no valid reading" in bridge.stdout
    assert "4 malformed" in bridge.stdout  # scan's
    assert "Traceback" not in bridge.stderr


SPEED_PROFILE = """
[inputs.speed]
topic = "speed"
type = "std_msgs/msg/Float64"

[inputs.index]
topic = "index"
type = "std_msgs/msg/Int32"

[outputs.base]
topic = "cmd_vel"
type = "geometry_msgs/msg/Twist"
fields = { rotation = "angular.z", translation = "linear.x" }
scale = { translation = 0.001 }
"""

SPEED = """
(define-input speed 1.0)
(define-input index 0)
(define-signal gears (vector 1.0 2.0))
(define-output base (rt-vector 0.0 (* (vector-ref gears index) (/ 100.0 speed))))
"""


@pytest.mark.parametrize(
    "speed, index, error",
    [
        (0.0, 0, "the motor command base is not finite"),  # 100/0 is +inf
        (1.0, 7, "vector-ref: index 7 is out of range"),  # a failed cycle
    ],
)
def test_a_faulty_command_stops_the_run_with_the_robot_at_zero(
    tmp_path, grl, peer, speed, index, error
):
    (tmp_path / "speed.grl").write_text(SPEED)
    (tmp_path / "speed.toml").write_text(SPEED_PROFILE)
    ep = endpoint()
    p = peer(listen=ep)
    p.record("cmd_vel")
    bridge = grl(
        "bridge",
        str(tmp_path / "speed.grl"),
        "--robot",
        str(tmp_path / "speed.toml"),
        "--connect",
        ep,
    )
    bridge.wait_for("bridge:")
    index_msg = STORE.types["std_msgs/msg/Int32"](data=0)
    deadline = time.monotonic() + 15
    while not any(driving(t) for t in p.messages("cmd_vel", TWIST)):
        assert time.monotonic() < deadline, bridge.stderr
        p.put("speed", float64(2.0), "std_msgs/msg/Float64")
        p.put("index", index_msg, "std_msgs/msg/Int32")
        time.sleep(0.05)
    index_msg.data = index
    while bridge.proc.poll() is None and time.monotonic() < deadline:
        p.put("speed", float64(speed), "std_msgs/msg/Float64")
        p.put("index", index_msg, "std_msgs/msg/Int32")
        time.sleep(0.05)
    assert bridge.finish() == 1
    assert error in bridge.stderr
    assert "Traceback" not in bridge.stderr
    twists = ended_with_zero(p)
    assert any(t.linear.x == pytest.approx(0.05) for t in twists)  # 100/2 mm/s
    assert all(math.isfinite(t.linear.x) and math.isfinite(t.angular.z) for t in twists)
    assert "commands sent:" in bridge.stdout


def test_the_end_of_seconds_leaves_a_zero_command(tmp_path, grl, peer):
    (tmp_path / "speed.grl").write_text(SPEED)
    (tmp_path / "speed.toml").write_text(SPEED_PROFILE)
    ep = endpoint()
    p = peer(listen=ep)
    p.record("cmd_vel")
    bridge = grl(
        "bridge",
        str(tmp_path / "speed.grl"),
        "--robot",
        str(tmp_path / "speed.toml"),
        "--connect",
        ep,
        "--seconds",
        "3",
        "--hz",
        "50",
    )
    bridge.wait_for("bridge:")
    index_msg = STORE.types["std_msgs/msg/Int32"](data=1)
    while bridge.proc.poll() is None:
        p.put("speed", float64(4.0), "std_msgs/msg/Float64")
        p.put("index", index_msg, "std_msgs/msg/Int32")
        time.sleep(0.02)
    assert bridge.finish() == 0
    twists = ended_with_zero(p)
    assert any(t.linear.x == pytest.approx(0.05) for t in twists)  # 2 * 100/4 mm/s
    assert "ran " in bridge.stdout and "at 50" in bridge.stdout

"""A failed sensor (SPEC §10.1): a message with no valid reading does not refresh its
input, which goes stale after `stale_ms`: the robot gets zero commands, reported once,
and the program drives again when valid readings return. A peer made of zenoh + rosbags
sends the messages; the Twists the bridge publishes are decoded from the wire."""

from __future__ import annotations

import math

import pytest
from bridge_helpers import STORE, Feed, endpoint, header, is_zero, laser_scan

pytestmark = pytest.mark.slow

TWIST = "geometry_msgs/msg/Twist"

# a command that is never zero while the program drives, whatever the sonar reads, so
# every zero on the wire is the bridge's
CREEP = """
(define-input sonar (make-vector 16 3000.0))
(define-output base (rt-vector 0.5 (+ 100.0 (vector-ref sonar 0))))
"""


def driving(twist) -> bool:
    return not is_zero(twist)


def following(p, count: int = 10) -> list:
    """The next `count` cmd_vel messages from now on."""
    out = []
    for _ in range(count):
        out.append(p.wait("cmd_vel", TWIST, lambda m: True))
    return out


@pytest.fixture
def creep(tmp_path, grl, peer):
    program = tmp_path / "creep.grl"
    program.write_text(CREEP)
    ep = endpoint()
    p = peer(listen=ep)
    p.record("cmd_vel")
    bridge = grl("bridge", str(program), "--robot", "turtlebot", "--connect", ep)
    bridge.wait_for("bridge:")
    feed = Feed(p, laser_scan([2.0] * 360))
    feed.running.set()
    twist = p.wait("cmd_vel", TWIST, driving)
    assert twist.linear.x == pytest.approx(1.9, abs=1e-6)  # 2 m from the centre: 1800 mm
    yield bridge, p, feed
    feed.stop()


@pytest.mark.parametrize(
    "ranges",
    [[math.nan] * 360, [], [0.05] * 180 + [3.7] * 180],
    ids=["every range NaN", "no ranges", "every range outside range_min..range_max"],
)
def test_a_scan_with_no_valid_reading_is_a_failed_sensor(creep, ranges):
    bridge, p, feed = creep
    feed.scan = laser_scan(ranges)
    p.wait("cmd_vel", TWIST, is_zero, timeout=0.5 + 0.05 + 3.0)
    # the scans keep coming, with nothing in them: the robot is held still
    assert all(is_zero(t) for t in following(p))
    feed.scan = laser_scan([1.0] * 360)
    twist = p.wait("cmd_vel", TWIST, driving)
    assert twist.linear.x == pytest.approx(0.9, abs=1e-6)  # the new reading, not an old one
    assert bridge.finish(interrupt=True) == 0
    err = bridge.stderr
    assert err.count("scan: no valid reading for 500 ms (a failed sensor") == 1, err
    assert "the robot gets zero commands until valid readings come" in err
    assert "scan: valid readings again: the program drives" in err
    assert "malformed message" not in err
    assert "with no valid reading" in bridge.stdout  # the summary counts them
    assert "Traceback" not in err


def test_one_valid_beam_is_a_reading_and_the_empty_sectors_read_zero(creep):
    bridge, p, feed = creep
    ranges = [math.nan] * 360
    ranges[180] = 1.5  # straight ahead (the scan starts at -180 degrees): sector 0
    feed.scan = laser_scan(ranges)
    twist = p.wait("cmd_vel", TWIST, lambda m: m.linear.x == pytest.approx(1.4, abs=1e-6))
    assert twist.angular.z == pytest.approx(0.5)
    ranges[180] = math.nan
    ranges[0] = 1.5  # behind: sector 8; sector 0 has no valid reading and reads 0
    feed.scan = laser_scan(ranges)
    twist = p.wait("cmd_vel", TWIST, lambda m: m.linear.x == pytest.approx(0.1, abs=1e-6))
    assert bridge.finish(interrupt=True) == 0
    assert "failed sensor" not in bridge.stderr


RANGE_PROFILE = """
name = "one-range"

[inputs.front]
topic = "range/front"
type = "sensor_msgs/msg/Range"
field = "range"
scale = 1000.0
max = 3000.0
stale_ms = 300

[outputs.base]
topic = "cmd_vel"
type = "geometry_msgs/msg/Twist"
fields = { rotation = "angular.z", translation = "linear.x" }
scale = { translation = 0.001 }
"""

RANGE_PROGRAM = """
(define-input front 3000.0)
(define-output base (rt-vector 0.0 (+ 100.0 front)))
"""


def range_message(value: float):
    return STORE.types["sensor_msgs/msg/Range"](
        header=header(),
        radiation_type=0,
        field_of_view=0.5,
        min_range=0.02,
        max_range=4.0,
        range=value,
    )


def test_a_nan_range_is_a_failed_sensor(tmp_path, grl, peer):
    (tmp_path / "range.grl").write_text(RANGE_PROGRAM)
    (tmp_path / "range.toml").write_text(RANGE_PROFILE)
    ep = endpoint()
    p = peer(listen=ep)
    p.record("cmd_vel")
    bridge = grl(
        "bridge",
        str(tmp_path / "range.grl"),
        "--robot",
        str(tmp_path / "range.toml"),
        "--connect",
        ep,
    )
    bridge.wait_for("bridge:")

    def send_until(value: float, test, count: int = 1) -> list:
        seen = []
        for _ in range(400):
            p.put("range/front", range_message(value), "sensor_msgs/msg/Range")
            twist = p.wait("cmd_vel", TWIST, lambda m: True)
            seen = [*seen, twist] if test(twist) else []
            if len(seen) >= count:
                return seen
        raise AssertionError(bridge.stderr)

    send_until(0.5, lambda t: t.linear.x == pytest.approx(0.6, abs=1e-6))
    held = send_until(math.nan, is_zero, count=10)  # NaN after NaN: held still
    assert all(is_zero(t) for t in held)
    send_until(1.0, lambda t: t.linear.x == pytest.approx(1.1, abs=1e-6))
    assert bridge.finish(interrupt=True) == 0
    err = bridge.stderr
    assert err.count("range/front: no valid reading for 300 ms (a failed sensor") == 1, err
    assert "range/front: valid readings again: the program drives" in err
    assert "Traceback" not in err

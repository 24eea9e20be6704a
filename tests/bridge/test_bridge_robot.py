"""`grl robot`, the simulator served as a ROS 2 robot: what it publishes, what it obeys,
and `grl bridge` driving it, alone and beside a second namespaced robot."""

from __future__ import annotations

import math
import re
import time

import pytest
from bridge_helpers import STORE, endpoint

pytestmark = pytest.mark.slow  # processes and loopback sockets

TWIST = "geometry_msgs/msg/Twist"


def twist(translation: float, rotation: float = 0.0):
    v3 = STORE.types["geometry_msgs/msg/Vector3"]
    return STORE.types[TWIST](
        linear=v3(x=translation, y=0.0, z=0.0), angular=v3(x=0.0, y=0.0, z=rotation)
    )


def summary_number(text: str, label: str) -> float:
    m = re.search(rf"{label}: (-?[\d.]+)", text)
    assert m, text
    return float(m.group(1))


def test_the_served_robot_publishes_a_turtlebots_topics_and_obeys_cmd_vel(grl, peer):
    ep = endpoint()
    robot = grl("robot", "--world", "arena", "--listen", ep, "--seconds", "60")
    robot.wait_for("robot:")
    p = peer(connect=ep)
    for key in ("scan", "odom", "bumper"):
        p.record(key)
    scan = p.wait("scan", "sensor_msgs/msg/LaserScan", lambda m: True)
    assert len(scan.ranges) == 360
    assert scan.angle_increment == pytest.approx(2 * math.pi / 360)
    # the arena is a 4 m box and the robot starts at its centre, facing +x: 2 m ahead
    assert scan.ranges[0] == pytest.approx(2.0, abs=1e-3)
    assert scan.ranges[90] == pytest.approx(2.0, abs=1e-3)
    odom = p.wait("odom", "nav_msgs/msg/Odometry", lambda m: True)
    assert (odom.pose.pose.position.x, odom.pose.pose.position.y) == (2.0, 2.0)
    assert p.wait("bumper", "std_msgs/msg/Bool", lambda m: True).data is False
    for _ in range(200):  # drive forward at 0.3 m/s until the pose moves
        p.put("cmd_vel", twist(0.3), TWIST)
        moved = p.messages("odom", "nav_msgs/msg/Odometry")[-1].pose.pose.position.x
        if moved > 2.1:
            break
        p.wait("odom", "nav_msgs/msg/Odometry", lambda m: True)
    assert moved > 2.1
    # a bad CDR (again if a loaded machine drops it) until the robot reports it, then a
    # NaN and a good command after it: once the good one shows in odom the NaN was
    # taken before it (one publisher's samples arrive in order)
    raw_sent, resend, until = 0, 0.0, time.monotonic() + 20
    while "cmd_vel: a malformed command, not used" not in robot.stderr:
        assert time.monotonic() < until, robot.stderr
        if time.monotonic() >= resend:  # once a second
            p.put_raw("cmd_vel", b"not a twist")
            raw_sent, resend = raw_sent + 1, time.monotonic() + 1.0
        time.sleep(0.05)
    p.put("cmd_vel", twist(math.nan), TWIST)
    for _ in range(100):
        p.put("cmd_vel", twist(0.0, 0.25), TWIST)
        turning = p.wait("odom", "nav_msgs/msg/Odometry", lambda m: True).twist.twist
        if turning.angular.z == 0.25:
            break
    assert turning.angular.z == 0.25
    assert robot.finish(interrupt=True) == 0
    assert summary_number(robot.stdout, "distance driven") > 100
    bad = re.search(r"cmd_vel: \d+ commands, (\d+) malformed", robot.stdout)
    assert bad, robot.stdout
    assert 2 <= int(bad.group(1)) <= raw_sent + 1  # each bad CDR taken and the NaN
    assert "Traceback" not in robot.stderr


def test_the_wall_follower_laps_the_served_corridor(grl):
    """Two processes on a loopback endpoint, 30 s of real time: no collision."""
    ep = endpoint()
    robot = grl("robot", "--world", "corridor", "--listen", ep)
    robot.wait_for("robot:")
    bridge = grl(
        "bridge",
        "examples/wall-follow.grl",
        "--robot",
        "turtlebot",
        "--connect",
        ep,
        "--seconds",
        "30",
    )
    assert bridge.finish(timeout=60) == 0, bridge.stderr
    assert robot.finish(interrupt=True) == 0
    assert summary_number(robot.stdout, "collisions") == 0
    assert summary_number(robot.stdout, "distance driven") > 5000  # mm
    assert re.search(r"scan: \d+ messages, 0 malformed", bridge.stdout), bridge.stdout
    sent = int(re.search(r"commands sent: (\d+)", bridge.stdout).group(1))
    assert sent > 300  # most of 600 cycles drove the robot


DRIVE = """
(define-input sonar (make-vector 16 3000.0))
(define-output base (rt-vector 0.0 (if (< (vector-ref sonar 0) 500.0) 0.0 {speed})))
"""


def test_two_namespaced_robots_and_bridges_do_not_hear_each_other(tmp_path, grl, peer):
    ep = endpoint()
    one = grl("robot", "--listen", ep, "--namespace", "robot1")
    one.wait_for("robot:")
    two = grl("robot", "--connect", ep, "--namespace", "robot2")
    two.wait_for("robot:")
    p = peer(connect=ep)
    p.record("*/cmd_vel")
    bridges = []
    for name, speed in (("robot1", 200.0), ("robot2", 100.0)):
        program = tmp_path / f"{name}.grl"
        program.write_text(DRIVE.format(speed=speed))
        bridges.append(
            grl("bridge", str(program), "--connect", ep, "--namespace", name, "--seconds", "5")
        )
    for b in bridges:
        assert b.finish(timeout=40) == 0, b.stderr
    assert one.finish(interrupt=True) == 0 and two.finish(interrupt=True) == 0
    speeds = {
        key: {round(t.linear.x, 6) for t in p.messages(key, TWIST)}
        for key in ("robot1/cmd_vel", "robot2/cmd_vel")
    }
    assert speeds == {"robot1/cmd_vel": {0.0, 0.2}, "robot2/cmd_vel": {0.0, 0.1}}
    assert "publishes robot1/scan" in one.stdout and "robot1/cmd_vel" in bridges[0].stdout
    d1 = summary_number(one.stdout, "distance driven")
    d2 = summary_number(two.stdout, "distance driven")
    assert d1 > d2 > 100  # each drove at its own bridge's speed: 200 and 100 mm/s
    assert abs(d1 - 2 * d2) < 0.3 * d1
    for b, r in zip(bridges, (one, two)):  # each robot heard its own bridge only
        published = sum(
            int(n)
            for n in re.search(r"commands sent: (\d+) .*zero commands: (\d+)", b.stdout).groups()
        )
        heard = int(re.search(r"cmd_vel: (\d+) commands", r.stdout).group(1))
        assert 0 < heard <= published

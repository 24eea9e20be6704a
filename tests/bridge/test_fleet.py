"""`grl robot --robots N` (issue 24): robot1 ... robotN in one world, each in its own
namespace, each an obstacle to the others' scans; `grl bridge --namespace robotK` drives one
of them on each middleware; each robot stops on its own cmd_vel timeout; a bridge's zero
command on exit reaches its robot only; three robots and three bridges, 30 s, no collision."""

from __future__ import annotations

import math
import re
import time

import pytest
from bridge_helpers import endpoint
from test_bridge_robot import summary_number as number
from test_bridge_robot import twist

pytestmark = pytest.mark.slow  # processes and loopback sockets

TWIST = "geometry_msgs/msg/Twist"
SCAN = "sensor_msgs/msg/LaserScan"
ODOM = "nav_msgs/msg/Odometry"

# on where the way ahead is clear (600 mm from the rim), turn in place where it is not
CAREFUL = """\
(define-input sonar (make-vector 16 3000.0))
(define-signal front (vector-min (vector-region-circular sonar 14 5)))
(define-output base
  (motor-vector (behavior #t (if (> front 600) (rt-vector 0.2 200.0) (rt-vector 1.0 0.0)))))
"""


@pytest.fixture(autouse=True)
def no_ros_environment(monkeypatch):
    """The shell's ROS 2 settings do not steer these tests (each sets what it tests)."""
    for name in ("RMW_IMPLEMENTATION", "ROS_DOMAIN_ID", "ROS_DISTRO"):
        monkeypatch.delenv(name, raising=False)


def robot_summary(stdout: str, name: str) -> str:
    """The summary lines under `name:` in grl robot --robots N's output."""
    m = re.search(rf"^{name}:\n((?:  .*\n?)+)", stdout, re.MULTILINE)
    assert m, stdout
    return m.group(1)


def test_each_robots_scan_sees_the_others_and_each_obeys_and_times_out_on_its_own(grl, peer):
    ep = endpoint()
    robot = grl("robot", "--robots", "3", "--listen", ep, "--seconds", "60", "--status", "0")
    line = robot.wait_for("robot:")
    assert "3 simulated robots in arena" in line and "robot1, robot2, robot3" in line
    p = peer(connect=ep)
    for k in (1, 2, 3):
        p.record(f"robot{k}/scan")
        p.record(f"robot{k}/odom")
    # robot1 at the centre (2000, 2000) facing +x; robot2 at (1000, 1000), robot3 at
    # (3000, 3000): each 1414 mm from robot1's centre, a disc of radius 200 (beams from
    # the centre, one a degree counter-clockwise from the heading)
    scan = p.wait("robot1/scan", SCAN, lambda m: True)
    seen = math.hypot(1000, 1000) / 1000 - 0.2
    assert scan.ranges[45] == pytest.approx(seen, abs=2e-3)  # robot3
    assert scan.ranges[225] == pytest.approx(seen, abs=2e-3)  # robot2
    assert scan.ranges[0] == pytest.approx(2.0, abs=1e-3)  # the wall, 2 m ahead
    # robot2 faces robot1 (heading 0.785 rad): its beam 0 meets robot1
    scan2 = p.wait("robot2/scan", SCAN, lambda m: True)
    assert scan2.ranges[0] == pytest.approx(seen, abs=2e-3)
    # robot3 backs away from the centre (it faces it), robot1 turns in place
    start = {k: p.wait(f"robot{k}/odom", ODOM, lambda m: True).pose.pose.position for k in (1, 3)}
    until = time.monotonic() + 20
    while True:
        p.put("robot1/cmd_vel", twist(0.0, 1.0), TWIST)  # robot1 turns in place
        p.put("robot3/cmd_vel", twist(-0.2), TWIST)  # robot3 backs away from the centre
        odom3 = p.messages("robot3/odom", ODOM)[-1]
        if odom3.pose.pose.position.x > start[3].x + 0.15:
            break
        assert time.monotonic() < until, "robot3 never moved"
        time.sleep(0.05)
    # robot3's commands stop; robot1's go on: robot3 stops on its own timeout (0.5 s)
    stopped_at = time.monotonic()
    while time.monotonic() < stopped_at + 3:
        p.put("robot1/cmd_vel", twist(0.0, 1.0), TWIST)
        time.sleep(0.05)
    odom1, odom3 = p.messages("robot1/odom", ODOM)[-1], p.messages("robot3/odom", ODOM)[-1]
    assert odom3.twist.twist.linear.x == 0.0
    assert odom1.twist.twist.angular.z == pytest.approx(1.0)  # still obeying its own
    two = p.messages("robot2/odom", ODOM)[-1].pose.pose.position
    assert (two.x, two.y) == (1.0, 1.0)  # nobody commanded robot2: it never moved
    assert robot.finish(interrupt=True) == 0, robot.stderr
    out = robot.stdout
    assert number(robot_summary(out, "robot2"), "robot2/cmd_vel") == 0
    assert number(robot_summary(out, "robot3"), "robot3/cmd_vel") > 0
    for k in (1, 2, 3):
        assert number(robot_summary(out, f"robot{k}"), "collisions") == 0
    assert "Traceback" not in robot.stderr


def ros_options(middleware: str, ep: str, domain: int) -> tuple[list[str], list[str]]:
    """(grl robot's options, grl bridge's) for one middleware on this test's endpoint."""
    if middleware == "dds":
        ros = ["--middleware", "dds", "--domain", str(domain)]
        return ros, ros
    if middleware == "rmw_zenoh":  # both connect to the test's peer, a router's stand-in
        ros = ["--middleware", "rmw_zenoh", "--connect", ep]
        return ros, ros
    return ["--listen", ep], ["--connect", ep]


@pytest.mark.parametrize("middleware", ["zenoh-bridge", "rmw_zenoh", "dds"])
def test_a_bridge_drives_one_robot_of_the_fleet_and_its_zero_command_reaches_it_only(
    grl, peer, domain, tmp_path, middleware
):
    ep = endpoint()
    if middleware == "rmw_zenoh":
        peer(listen=ep)
    robot_ros, bridge_ros = ros_options(middleware, ep, domain)
    program = tmp_path / "careful.grl"
    program.write_text(CAREFUL)
    robot = grl("robot", "--robots", "3", *robot_ros, "--seconds", "90", "--status", "0")
    robot.wait_for("robot:")
    bridge = grl(
        "bridge", str(program), *bridge_ros, "--namespace", "robot2", "--seconds", "6",
        "--status", "0",
    )  # fmt: skip
    assert bridge.finish(timeout=60) == 0, bridge.stderr
    assert "robot2/cmd_vel" in bridge.stdout
    sent = re.search(r"commands sent: (\d+) to robot2/cmd_vel, zero commands: (\d+)", bridge.stdout)
    assert sent and int(sent.group(1)) > 20 and int(sent.group(2)) >= 1, bridge.stdout
    assert robot.finish(interrupt=True) == 0, robot.stderr
    out = robot.stdout
    two = robot_summary(out, "robot2")
    assert number(two, "robot2/cmd_vel") > 20
    assert number(two, "distance driven") > 100  # mm
    assert number(two, "collisions") == 0
    for k in (1, 3):  # no command of robot2's bridge, its last zero included, reached them
        other = robot_summary(out, f"robot{k}")
        assert number(other, f"robot{k}/cmd_vel") == 0, out
        assert number(other, "distance driven") == 0
    assert "robot2/cmd_vel: commanded by" in robot.stderr
    assert "robot1/cmd_vel: commanded" not in robot.stderr
    assert "Traceback" not in robot.stderr + bridge.stderr


def test_three_robots_and_three_bridges_in_the_arena_30_s_without_a_collision(grl, tmp_path):
    ep = endpoint()
    program = tmp_path / "careful.grl"
    program.write_text(CAREFUL)
    robot = grl("robot", "--robots", "3", "--listen", ep, "--seconds", "120", "--status", "0")
    robot.wait_for("robot:")
    bridges = [
        grl(
            "bridge",
            str(program),
            "--connect",
            ep,
            "--namespace",
            f"robot{k}",
            "--seconds",
            "30",
            "--status",
            "0",
        )  # fmt: skip
        for k in (1, 2, 3)
    ]
    for b in bridges:
        assert b.finish(timeout=90) == 0, b.stderr
    assert robot.finish(interrupt=True) == 0, robot.stderr
    for k, b in enumerate(bridges, 1):
        sent = int(re.search(r"commands sent: (\d+)", b.stdout).group(1))
        assert sent > 300, b.stdout  # most of 600 cycles
        mine = robot_summary(robot.stdout, f"robot{k}")
        assert number(mine, "collisions") == 0, robot.stdout
        assert number(mine, "distance driven") > 1000, robot.stdout  # mm: they moved
        assert number(mine, f"robot{k}/cmd_vel") > 300
    assert "Traceback" not in robot.stderr + "".join(b.stderr for b in bridges)


def test_a_fleet_larger_than_the_worlds_start_poses_or_namespaced_is_an_error(grl):
    too_many = grl("robot", "--robots", "6", "--world", "arena", "--seconds", "5")
    assert too_many.finish() == 1
    assert too_many.stderr.strip() == (
        'error: world arena has 5 start poses, and 6 robots need 6: give its "start" a list '
        "of 6 poses [[x, y, heading], ...]"
    )
    named = grl("robot", "--robots", "2", "--namespace", "base", "--seconds", "5")
    assert named.finish() == 1
    assert named.stderr.strip() == (
        "error: --namespace names one robot; --robots N serves robot1 ... robotN (each its "
        "own namespace)"
    )
    none = grl("robot", "--robots", "0", "--seconds", "5")
    assert none.finish() == 1
    assert none.stderr.strip() == "error: --robots must be 1 or more, not 0"

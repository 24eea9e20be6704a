"""`grl robot --middleware dds` and `grl bridge --middleware dds` as processes, checked by a
plain cyclonedds peer that sees what a ROS 2 node or tool would: the topics' values and
units, the QoS, and grl's nodes on ros_discovery_info. Every process and participant on
loopback (tests/conftest.py's CYCLONEDDS_URI, inherited) and on a domain of the test's own."""

from __future__ import annotations

import math
import re

import pexpect  # the test extra installs it
import pytest

pytest.importorskip("cyclonedds")  # the ros extra; the test extra installs it

from dds_peers import Bool, Graph, LaserScan, Odometry, Twist, Vector3, ros_qos, wait_for

pytestmark = pytest.mark.slow  # processes, DDS participants, seconds of real time

ROBOT_TOPICS = {
    "readers": [("rt/cmd_vel", "geometry_msgs::msg::dds_::Twist_")],
    "writers": [
        ("rt/bumper", "std_msgs::msg::dds_::Bool_"),
        ("rt/odom", "nav_msgs::msg::dds_::Odometry_"),
        ("rt/scan", "sensor_msgs::msg::dds_::LaserScan_"),
    ],
}


def summary_number(text: str, label: str) -> float:
    m = re.search(rf"{label}: (-?[\d.]+)", text)
    assert m, text
    return float(m.group(1))


def test_the_served_robot_is_a_ros_node_with_a_turtlebots_topics(grl, dds_peer, domain):
    robot = grl(
        "robot", "--middleware", "dds", "--domain", str(domain), "--world", "arena",
        "--node-name", "sim", "--seconds", "60",
    )  # fmt: skip
    assert "(dds, domain" in robot.wait_for("robot:")
    p = dds_peer()
    graph = Graph(p)
    # a node is announced as it is made, then again with each reader and writer it adds
    wait_for(lambda: graph.node("/sim") == ROBOT_TOPICS)
    assert graph.node("/sim") == ROBOT_TOPICS
    # as a lidar driver does, scans are best effort: a best-effort reader hears them
    scans = p.reader("rt/scan", LaserScan, ros_qos(reliable=False, depth=5))
    odoms = p.reader("rt/odom", Odometry)
    bumpers = p.reader("rt/bumper", Bool, ros_qos(reliable=False, depth=5))
    scan = wait_for(lambda: scans.take(N=1))[0]
    assert len(scan.ranges) == 360 and scan.header.frame_id == "base_scan"
    assert scan.angle_increment == pytest.approx(2 * math.pi / 360)
    # the arena is a 4 m box and the robot starts at its centre, facing +x: 2 m ahead
    assert scan.ranges[0] == pytest.approx(2.0, abs=1e-3)
    assert scan.ranges[90] == pytest.approx(2.0, abs=1e-3)
    assert (scan.range_min, scan.range_max) == pytest.approx((0.12, 3.5))
    odom = wait_for(lambda: odoms.take(N=1))[0]
    assert (odom.pose.pose.position.x, odom.pose.pose.position.y) == (2.0, 2.0)
    assert (odom.header.frame_id, odom.child_frame_id) == ("odom", "base_footprint")
    assert wait_for(lambda: bumpers.take(N=1))[0].data is False
    # a teleop: reliable, as ROS 2 publishes commands; 0.3 m/s forward until the pose moves
    teleop = p.writer("rt/cmd_vel", Twist)

    def moved() -> bool:
        teleop.write(Twist(Vector3(0.3, 0.0, 0.0), Vector3(0.0, 0.0, 0.0)))
        return any(o.pose.pose.position.x > 2.1 for o in odoms.take(N=20))

    assert wait_for(moved, seconds=20, every=0.05)
    # a NaN command stops the robot and is counted as malformed, never used
    teleop.write(Twist(Vector3(math.nan, 0.0, 0.0), Vector3(0.0, 0.0, 0.0)))

    def turning() -> bool:
        teleop.write(Twist(Vector3(0.0, 0.0, 0.0), Vector3(0.0, 0.0, 0.25)))
        return any(o.twist.twist.angular.z == 0.25 for o in odoms.take(N=20))

    assert wait_for(turning, seconds=20, every=0.05)
    assert robot.finish(interrupt=True) == 0
    assert summary_number(robot.stdout, "distance driven") > 100
    bad = re.search(r"cmd_vel: \d+ commands, (\d+) malformed", robot.stdout)
    assert bad and int(bad.group(1)) == 1, robot.stdout
    assert "cmd_vel: a malformed command, not used (cmd_vel is not finite" in robot.stderr
    assert "Traceback" not in robot.stderr


def test_the_wall_follower_drives_the_served_corridor_on_dds(grl, dds_peer, domain):
    """Two processes, grl's nodes both on the graph, 30 s of real time: no collision."""
    ros = ("--middleware", "dds", "--domain", str(domain))
    robot = grl("robot", *ros, "--world", "corridor", "--namespace", "robot1")
    robot.wait_for("robot:")
    bridge = grl(
        "bridge", "examples/wall-follow.grl", "--robot", "turtlebot", *ros,
        "--namespace", "robot1", "--seconds", "30",
    )  # fmt: skip
    graph = Graph(dds_peer())
    pilot = {
        "readers": [("rt/robot1/scan", "sensor_msgs::msg::dds_::LaserScan_")],
        "writers": [("rt/robot1/cmd_vel", "geometry_msgs::msg::dds_::Twist_")],
    }
    wait_for(lambda: graph.node("/robot1/grl") == pilot)
    assert graph.node("/robot1/grl") == pilot
    served = {
        kind: [(t.replace("rt/", "rt/robot1/"), n) for t, n in topics]
        for kind, topics in ROBOT_TOPICS.items()
    }
    wait_for(lambda: graph.node("/robot1/grl_robot") == served)
    assert graph.node("/robot1/grl_robot") == served
    assert bridge.finish(timeout=90) == 0, bridge.stderr
    assert robot.finish(interrupt=True) == 0
    assert summary_number(robot.stdout, "collisions") == 0
    assert summary_number(robot.stdout, "distance driven") > 2000  # mm
    assert "commanded by /robot1/grl" in robot.stderr + robot.stdout
    assert re.search(r"scan: \d+ messages, 0 malformed", bridge.stdout), bridge.stdout
    sent = int(re.search(r"commands sent: (\d+)", bridge.stdout).group(1))
    assert sent > 300  # most of 600 cycles drove the robot
    assert "Traceback" not in robot.stderr + bridge.stderr


def test_humble_s_discovery_message_under_ros_distro_humble(grl, dds_peer, domain, monkeypatch):
    monkeypatch.setenv("ROS_DISTRO", "humble")  # as a sourced Humble install sets it
    robot = grl("robot", "--middleware", "dds", "--domain", str(domain), "--seconds", "30")
    robot.wait_for("robot:")
    graph = Graph(dds_peer(), gid_bytes=24)
    wait_for(lambda: graph.node("/grl_robot") == ROBOT_TOPICS)
    assert graph.node("/grl_robot") == ROBOT_TOPICS
    assert robot.finish(interrupt=True) == 0


def test_live_programming_the_served_robot_on_dds(grl, dds_peer, domain, repl):
    ros = ("--middleware", "dds", "--domain", str(domain))
    robot = grl("robot", *ros, "--world", "arena")
    robot.wait_for("robot:")
    base = dds_peer().reader("rt/cmd_vel", Twist, ros_qos(depth=100))
    child = repl("examples/patrol.grl", "--robot", "turtlebot", *ros, prompt=False)
    child.expect(r"the robot \(turtlebot\) is driven now: .*base -> cmd_vel")
    child.expect("grl>")
    drives = wait_for(lambda: any(t.linear.x > 0 for t in base.take(N=100)), seconds=20)
    assert drives, f"patrol never drove the robot; robot said {robot.stderr!r}"
    child.send(
        "(define-action (go-to (x 0.0) (y 0.0))\r  (terminate-when #f)\r  (rt-vector 0.25 0.0))\r"
    )
    child.expect("redefined go-to")
    child.expect("grl>")  # the definition's evaluation is over: Ctrl-D meets an empty prompt

    def turning() -> bool:
        return any(t.angular.z == 0.25 and t.linear.x == 0.0 for t in base.take(N=100))

    assert wait_for(turning, seconds=20), f"no turn in place; robot said {robot.stderr!r}"
    child.sendeof()
    child.expect(pexpect.EOF)
    last = []
    wait_for(
        lambda: last.extend(base.take(N=100)) or (last and last[-1].angular.z == 0.0), seconds=20
    )
    assert last and (last[-1].linear.x, last[-1].angular.z) == (0.0, 0.0), last[-3:]  # zero
    assert robot.finish(interrupt=True) == 0
    assert "collisions: 0" in robot.stdout

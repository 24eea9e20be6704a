"""`grl.bridge.Bridge` embedded in a host that has its own Runtime and Zenoh session, and
grl without the `ros` extra."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest
from bridge_helpers import ROOT, endpoint, is_zero, laser_scan, open_peer

from grl import Runtime
from grl.bridge import Bridge, topic_key

TWIST = "geometry_msgs/msg/Twist"
SCAN = "sensor_msgs/msg/LaserScan"


@pytest.fixture
def robot_and_host(peer):
    """A robot side (a test peer listening) and the host's own session, a client of it."""
    ep = endpoint()
    robot = peer(listen=ep)
    robot.record("robot1/cmd_vel")
    host = open_peer(connect=ep)
    yield robot, host
    host.close()


@pytest.mark.slow
def test_a_host_steps_the_bridge_on_its_own_session(robot_and_host):
    robot, host = robot_and_host
    rt = Runtime(dt=0.05)
    rt.load(str(ROOT / "examples" / "wall-follow.grl"))
    bridge = Bridge(rt, "turtlebot", host, namespace="/robot1/")
    assert bridge.mapping() == [
        "sonar <- robot1/scan (sensor_msgs/msg/LaserScan)",
        "base -> robot1/cmd_vel (geometry_msgs/msg/Twist)",
    ]
    scan = laser_scan([2.0] * 360)  # a wall 1.8 m from the rim all round
    deadline = time.monotonic() + 15
    while not any(not is_zero(t) for t in robot.messages("robot1/cmd_vel", TWIST)):
        assert time.monotonic() < deadline
        robot.put("robot1/scan", scan, SCAN)
        time.sleep(0.05)
        bridge.step()
    # the wall follower: right = 1800 mm, too far from its 400 mm, so it steers right
    twist = robot.messages("robot1/cmd_vel", TWIST)[-1]
    assert twist.linear.x == pytest.approx(0.4)
    assert twist.angular.z == pytest.approx(-0.8)
    assert rt.value("right") == pytest.approx(1800.0, abs=1e-3)
    # no cycle for a while (a paused host): the bridge holds the robot with zeros
    robot.wait("robot1/cmd_vel", TWIST, is_zero)
    held = robot.count("robot1/cmd_vel")
    time.sleep(1.0)
    later = robot.messages("robot1/cmd_vel", TWIST)[held:]
    assert len(later) >= 3 and all(is_zero(t) for t in later)
    bridge.close()
    bridge.close()  # twice is harmless
    assert is_zero(robot.messages("robot1/cmd_vel", TWIST)[-1])
    assert not host.is_closed()  # the host's session is the host's


@pytest.mark.slow
def test_a_host_runs_the_bridge_in_real_time(robot_and_host):
    robot, host = robot_and_host
    rt = Runtime(dt=0.05)
    rt.eval(
        "(define-input sonar (make-vector 16 3000.0))"
        "(define-output base (rt-vector 0.0 (vector-ref sonar 0)))"
    )
    with Bridge(rt, "turtlebot", host, namespace="robot1") as bridge:
        stats = bridge.run(hz=50, seconds=0.5)  # no scan: the robot is held still
        assert stats["cycles"] >= 10 and stats["rate"] > 0
        assert bridge.sent == 0 and bridge.zeros >= stats["cycles"]
    twists = robot.messages("robot1/cmd_vel", TWIST)
    assert twists and all(is_zero(t) for t in twists)
    assert any("robot1/scan" in line and "stale 1 times" in line for line in bridge.summary())


def test_keys_follow_zenoh_bridge_ros2dds():
    assert topic_key("/cmd_vel") == "cmd_vel"
    assert topic_key("cmd_vel", "robot1") == "robot1/cmd_vel"
    assert topic_key("/scan", "/fleet/robot2/") == "fleet/robot2/scan"


BLOCKED = (
    "import sys; sys.modules['zenoh'] = None; sys.modules['rosbags'] = None; "
    "from grl.cli import main; sys.exit(main(sys.argv[1:]))"
)


@pytest.mark.slow
@pytest.mark.parametrize("args", [["bridge", "examples/wall-follow.grl"], ["robot"]])
def test_without_the_ros_extra_a_bridge_command_says_what_to_install(args):
    r = subprocess.run(
        [sys.executable, "-c", BLOCKED, *args], cwd=ROOT, capture_output=True, text=True, timeout=60
    )
    assert r.returncode == 1
    assert r.stderr == "error: the ROS 2 bridge needs the ros extra: pip install 'grl[ros]'\n"


@pytest.mark.slow
def test_without_the_ros_extra_grl_runs():
    r = subprocess.run(
        [sys.executable, "-c", BLOCKED, "run", "examples/wall-follow.grl", "--cycles", "2"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("cycle,time,base\n0,0.0,(rt-vector -0.8 400.0)\n")

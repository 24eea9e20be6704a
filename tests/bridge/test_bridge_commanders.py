"""Two commanders on one robot are a fault (SPEC §10.1): a bridge refuses to start
commanding a robot that another commander drives (unless --shared), a commander that
appears later is reported on both sides, and `grl robot` stops while it hears two.
The other commanders are grl bridges (named by their samples) and a bare zenoh peer
(a publisher that does not name itself); every command is decoded from the wire."""

from __future__ import annotations

import time

import pytest
from bridge_helpers import commanding, endpoint

pytestmark = pytest.mark.slow

TWIST = "geometry_msgs/msg/Twist"
UNNAMED = "a publisher that does not name itself (not grl)"

SPIN = "(define-output base (rt-vector {turn} 0.0))\n"  # no input: it commands at once


def spinner(tmp_path, turn: float) -> str:
    path = tmp_path / f"spin-{turn}.grl"
    path.write_text(SPIN.format(turn=turn))
    return str(path)


def settles(peer, pid: int, test, count: int = 10, timeout: float = 15.0) -> None:
    """Wait until the next `count` commands of the grl process `pid` all pass `test`."""
    start = len(peer.messages_from("cmd_vel", TWIST, pid))
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        fresh = peer.messages_from("cmd_vel", TWIST, pid)[start:]
        if len(fresh) >= count and all(test(t) for t in fresh[-count:]):
            return
        if fresh and not test(fresh[-1]):
            start += len(fresh)  # not yet: count from the next one
        time.sleep(0.02)
    raise AssertionError(f"the commands of grl pid {pid} did not settle in {timeout} s")


def turning(rate: float):
    return lambda t: t.angular.z == pytest.approx(rate) and t.linear.x == 0.0


def test_a_bridge_refuses_a_robot_that_another_commander_drives(tmp_path, grl, peer):
    ep = endpoint()
    robot = peer(listen=ep)
    robot.record("cmd_vel")
    with commanding(peer(connect=ep), 0.125):
        robot.wait("cmd_vel", TWIST, turning(0.125))
        bridge = grl("bridge", spinner(tmp_path, 0.5), "--connect", ep, "--seconds", "20")
        assert bridge.finish(timeout=30) == 1
    assert (
        f"error: cmd_vel: another commander already drives the robot: {UNNAMED}; "
        "stop it, or start this bridge with --shared"
    ) in bridge.stderr
    assert robot.messages_from("cmd_vel", TWIST, bridge.proc.pid) == []  # not even a zero
    assert all(t.angular.z == 0.125 for t in robot.messages("cmd_vel", TWIST))
    assert "Traceback" not in bridge.stderr


def test_a_second_bridge_refuses_or_shares_and_both_report_it(tmp_path, grl, peer):
    ep = endpoint()
    robot = peer(listen=ep)
    robot.record("cmd_vel")
    first = grl("bridge", spinner(tmp_path, 0.5), "--connect", ep)
    first.wait_for("bridge:")
    settles(robot, first.proc.pid, turning(0.5), count=3)
    second = grl("bridge", spinner(tmp_path, 0.25), "--connect", ep, "--seconds", "20")
    assert second.finish(timeout=30) == 1
    assert (
        f"error: cmd_vel: another commander already drives the robot: grl pid {first.proc.pid} on "
    ) in second.stderr
    assert robot.messages_from("cmd_vel", TWIST, second.proc.pid) == []

    shared = grl("bridge", spinner(tmp_path, 0.25), "--connect", ep, "--shared")
    line = shared.wait_for("another commander already drives the robot", stderr=True)
    assert (
        f"grl pid {first.proc.pid} on " in line and "(--shared: this bridge commands too)" in line
    )
    line = first.wait_for("cmd_vel: another commander: ", stderr=True)
    assert f"grl pid {shared.proc.pid} on " in line
    assert "the robot gets zero commands from this bridge while it commands" in line
    settles(robot, first.proc.pid, turning(0.0))  # the first holds the robot still
    settles(robot, shared.proc.pid, turning(0.25))  # the shared one goes on
    assert shared.finish(interrupt=True) == 0
    line = first.wait_for(f"grl pid {shared.proc.pid} on ", stderr=True)
    assert line.rstrip().endswith("is gone: the program drives")
    settles(robot, first.proc.pid, turning(0.5))
    assert first.finish(interrupt=True) == 0
    assert f"grl pid {second.proc.pid}" not in first.stderr  # the refused one sent nothing
    assert f"cmd_vel: other commanders heard: grl pid {shared.proc.pid} on " in first.stdout
    assert "Traceback" not in first.stderr + shared.stderr + second.stderr


def test_a_commander_that_appears_later_holds_the_bridge_at_zero(tmp_path, grl, peer):
    """The robot here is not grl: the bridge sees the other publisher on its key."""
    ep = endpoint()
    robot = peer(listen=ep)
    robot.record("cmd_vel")
    bridge = grl("bridge", spinner(tmp_path, 0.5), "--connect", ep)
    bridge.wait_for("bridge:")
    settles(robot, bridge.proc.pid, turning(0.5), count=3)
    with commanding(peer(connect=ep), 0.125):
        bridge.wait_for(f"cmd_vel: another commander: {UNNAMED}", stderr=True)
        settles(robot, bridge.proc.pid, turning(0.0))
    bridge.wait_for(f"cmd_vel: {UNNAMED} is gone: the program drives", stderr=True)
    settles(robot, bridge.proc.pid, turning(0.5))
    assert bridge.finish(interrupt=True) == 0
    assert "Traceback" not in bridge.stderr


def test_grl_robot_reports_each_commander_and_stops_while_two_command(tmp_path, grl, peer):
    ep = endpoint()
    robot = grl("robot", "--listen", ep)
    robot.wait_for("robot:")
    p = peer(connect=ep)
    p.record("odom")
    odom = "nav_msgs/msg/Odometry"

    def spins(rate: float, count: int = 10) -> None:
        """Wait until the robot's next `count` odometry messages show it turning so."""
        run, end = 0, time.monotonic() + 15
        while run < count:
            assert time.monotonic() < end, robot.stderr
            m = p.wait("odom", odom, lambda m: True)
            run = run + 1 if m.twist.twist.angular.z == pytest.approx(rate) else 0

    first = grl("bridge", spinner(tmp_path, 0.5), "--connect", ep)
    line = robot.wait_for("cmd_vel: commanded by ", stderr=True)
    assert f"grl pid {first.proc.pid} on " in line
    spins(0.5)
    shared = grl("bridge", spinner(tmp_path, 0.25), "--connect", ep, "--shared")
    line = robot.wait_for("cmd_vel: a second commander: ", stderr=True)
    assert f"grl pid {first.proc.pid} on " in line and f"grl pid {shared.proc.pid} on " in line
    assert "the robot stops while more than one commands" in line
    spins(0.0)  # the shared bridge commands 0.25 rad/s, the robot obeys neither
    assert shared.finish(interrupt=True) == 0
    line = robot.wait_for("stopped commanding", stderr=True)
    assert f"grl pid {shared.proc.pid} on " in line
    assert f"one commander again, grl pid {first.proc.pid} on " in line
    spins(0.5)
    assert first.finish(interrupt=True) == 0
    assert robot.finish(interrupt=True) == 0
    assert "Traceback" not in robot.stderr + first.stderr + shared.stderr

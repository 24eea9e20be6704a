"""`grl repl --robot`: the live REPL with the bridge as its host, in a pseudo-terminal,
driving the served simulated robot: a plan redefined while the robot runs it, a
non-finite command that pauses the program with the robot held at zero."""

from __future__ import annotations

import time

import pexpect  # the test extra installs it: these tests must run, not skip
import pytest
from bridge_helpers import commanding, endpoint, is_zero

pytestmark = pytest.mark.slow  # processes and loopback sockets

TWIST = "geometry_msgs/msg/Twist"


def test_live_programming_the_served_robot(grl, peer, repl):
    ep = endpoint()
    robot = grl("robot", "--world", "arena", "--listen", ep)
    robot.wait_for("robot:")
    p = peer(connect=ep)
    p.record("cmd_vel")
    child = repl("examples/patrol.grl", "--robot", "turtlebot", "--connect", ep, prompt=False)
    child.expect(r"the robot \(turtlebot\) is driven now: .*base -> cmd_vel")
    child.expect("grl>")
    p.wait("cmd_vel", TWIST, lambda t: t.linear.x > 0)  # patrol heads for its first corner
    child.send(
        "(define-action (go-to (x 0.0) (y 0.0))\r  (terminate-when #f)\r  (rt-vector 0.25 0.0))\r"
    )
    child.expect("redefined go-to")
    p.wait("cmd_vel", TWIST, lambda t: t.angular.z == 0.25 and t.linear.x == 0.0)
    # heading * inf is not finite whatever the heading: a motor fault
    child.send("(define-output base (rt-vector (* heading +inf.0) 0.0))\r")
    child.expect("the motor command base is not finite")
    child.expect("the control loop is paused")
    p.wait("cmd_vel", TWIST, is_zero)
    held = p.count("cmd_vel")
    time.sleep(1.0)  # paused: the bridge keeps the robot at zero
    later = p.messages("cmd_vel", TWIST)[held:]
    assert len(later) >= 3 and all(is_zero(t) for t in later)
    child.sendeof()
    child.expect(pexpect.EOF)
    twists = p.messages("cmd_vel", TWIST)
    assert is_zero(twists[-1])
    assert not any(t.angular.z != t.angular.z for t in twists)  # never a NaN
    assert robot.finish(interrupt=True) == 0
    assert "collisions: 0" in robot.stdout


def test_a_repl_without_base_waits_to_drive(grl, peer, repl):
    ep = endpoint()
    robot = grl("robot", "--listen", ep)
    robot.wait_for("robot:")
    p = peer(connect=ep)
    p.record("cmd_vel")
    child = repl("--robot", "turtlebot", "--connect", ep, prompt=False)
    child.expect("running without the robot until the program defines base")
    child.expect("grl>")
    child.send("(define-input sonar (make-vector 16 3000.0))\r")
    child.send(
        "(define-output base (rt-vector 0.0 (if (< (vector-ref sonar 0) 600.0) 0.0 150.0)))\r"
    )
    child.expect(r"the robot \(turtlebot\) is driven now: sonar <- scan")
    p.wait("cmd_vel", TWIST, lambda t: t.linear.x == pytest.approx(0.15))
    child.sendeof()
    child.expect(pexpect.EOF)
    assert is_zero(p.messages("cmd_vel", TWIST)[-1])


def test_the_repl_refuses_two_hosts(grl):
    r = grl("repl", "--sim", "arena", "--robot", "turtlebot")
    assert r.finish() == 1
    assert "--sim and --robot" in r.stderr
    r = grl("repl", "--connect", endpoint())
    assert r.finish() == 1
    assert "need --robot PROFILE" in r.stderr
    r = grl("repl", "--wait", "5")
    assert r.finish() == 1
    assert "error: --wait needs --robot PROFILE" in r.stderr


def test_the_repl_waits_for_its_robot_a_bounded_time(repl):
    ep = endpoint()  # nothing listens there
    child = repl("--robot", "turtlebot", "--connect", ep, "--wait", "1", prompt=False)
    child.expect(f"waiting for {ep} \\(is the robot or router up\\?, up to 1 s\\)")
    child.expect(f"error: no robot at {ep}: is it up\\?")
    child.expect("grl>")  # the session goes on without a robot
    child.sendeof()
    child.expect(pexpect.EOF)


def test_the_repl_does_not_drive_a_robot_another_commander_drives(grl, peer, repl):
    """Refused, the program runs without the robot; with --shared it drives it too."""
    ep = endpoint()
    robot = grl("robot", "--listen", ep)
    robot.wait_for("robot:")
    p = peer(connect=ep)
    with commanding(peer(connect=ep), 0.125):
        robot.wait_for("cmd_vel: commanded by ", stderr=True)
        child = repl("--robot", "turtlebot", "--connect", ep, prompt=False)
        child.expect("grl>")
        child.send("(define-output base (rt-vector 0.5 0.0))\r")
        child.expect("error: cmd_vel: another commander already drives the robot: a publisher")
        child.expect("grl>")  # the session goes on, without the robot
        child.sendeof()
        child.expect(pexpect.EOF)
        p.record("cmd_vel")
        child = repl("--robot", "turtlebot", "--connect", ep, "--shared", prompt=False)
        child.expect("grl>")
        child.send("(define-output base (rt-vector 0.5 0.0))\r")
        child.expect(r"the robot \(turtlebot\) is driven now")
        p.wait("cmd_vel", TWIST, lambda t: t.angular.z == 0.5)
        robot.wait_for("cmd_vel: a second commander: ", stderr=True)
        child.expect("grl>")
        child.sendeof()
        child.expect(pexpect.EOF)
    assert robot.finish(interrupt=True) == 0

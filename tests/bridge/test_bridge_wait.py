"""A bridge never waits forever: `--wait S` (30 s by default) bounds the wait for the
robot, and `--seconds` bounds the whole run, the wait included; a run that never
reaches its robot is `error: no robot at ...: is it up?`, exit 1."""

from __future__ import annotations

import pytest
from bridge_helpers import endpoint, is_zero

pytestmark = pytest.mark.slow

TWIST = "geometry_msgs/msg/Twist"
SPIN = "(define-output base (rt-vector 0.5 0.0))\n"


@pytest.fixture
def spin(tmp_path) -> str:
    path = tmp_path / "spin.grl"
    path.write_text(SPIN)
    return str(path)


@pytest.mark.parametrize("bound", [["--wait", "1"], ["--seconds", "1"], ["--wait", "0"]])
def test_no_robot_within_the_wait_is_one_error(spin, grl, bound):
    ep = endpoint()  # nothing listens there
    bridge = grl("bridge", spin, "--connect", ep, *bound)
    assert bridge.finish(timeout=15) == 1  # not the default 30 s, nor forever
    assert f"error: no robot at {ep}: is it up?" in bridge.stderr
    assert "Traceback" not in bridge.stderr
    assert "bridge:" not in bridge.stdout  # it never started


def test_a_robot_that_comes_up_during_the_wait_is_driven(spin, grl, peer):
    ep = endpoint()
    bridge = grl("bridge", spin, "--connect", ep, "--wait", "60")
    # the robot comes up once the bridge says it waits for it
    line = bridge.wait_for(f"waiting for {ep}", stderr=True)
    assert "up to 60 s" in line
    p = peer(listen=ep)
    p.record("cmd_vel")
    bridge.wait_for("bridge:")
    twist = p.wait("cmd_vel", TWIST, lambda m: not is_zero(m))
    assert twist.angular.z == pytest.approx(0.5)
    assert bridge.finish(interrupt=True) == 0
    assert "no robot" not in bridge.stderr


def test_a_negative_wait_is_refused(spin, grl):
    bridge = grl("bridge", spin, "--wait", "-1")
    assert bridge.finish(timeout=15) == 1
    assert "error: --wait must be a number of seconds, 0 or more, not -1" in bridge.stderr


def test_a_run_that_never_hears_its_robot_exits_1(grl):
    # listening (or behind a router) there is nothing to wait for: the run goes on, its
    # inputs stale (zero commands); but if no message ever came, the robot was never reached
    ep = endpoint()
    bridge = grl("bridge", "examples/wall-follow.grl", "--listen", ep, "--seconds", "1.5")
    assert bridge.finish(timeout=30) == 1
    assert f"error: no robot at listen {ep}: nothing came on scan in the whole run" in (
        bridge.stderr
    )
    assert "Traceback" not in bridge.stderr
    assert "ran " in bridge.stdout  # the summary is still printed

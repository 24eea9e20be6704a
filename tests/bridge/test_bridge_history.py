"""`grl bridge --at C --why NAME / --value EXPR` (issue 26): a run on the served robot
(`grl robot`, on loopback) answers the debugger's questions about one of its cycles when
it is over, from its history; refused up front when there is nothing to ask."""

from __future__ import annotations

import re

import pytest
from bridge_helpers import endpoint

pytestmark = pytest.mark.slow  # processes and loopback sockets


def test_a_bridge_run_answers_at_a_cycle_of_its_history(grl):
    ep = endpoint()
    robot = grl("robot", "--world", "corridor", "--listen", ep, "--seconds", "60")
    robot.wait_for("robot:")
    bridge = grl(
        "bridge",
        "examples/wall-follow.grl",
        "--connect",
        ep,
        "--seconds",
        "3",
        "--at",
        "-1",
        "--value",
        "(vector-ref sonar 0)",
        "--why",
        "base",
    )
    assert bridge.finish(timeout=60) == 0, bridge.stderr
    assert robot.finish(interrupt=True) == 0, robot.stderr
    m = re.search(r"^\(vector-ref sonar 0\) at cycle (\d+) = ([0-9.e+-]+)$", bridge.stdout, re.M)
    assert m, bridge.stdout
    assert re.search(rf"^base = \(rt-vector [^)]*\) at cycle {m.group(1)}$", bridge.stdout, re.M)
    assert "Traceback" not in bridge.stderr


def test_questions_without_a_cycle_are_refused_before_any_network(grl_cli):
    done = grl_cli("bridge", "examples/wall-follow.grl", "--why", "base")
    assert (done.returncode, done.stderr) == (
        1,
        "error: --why and --value ask about one cycle: give it with --at C\n",
    )

"""Behavior tests from Python (issue 27): `simulate` (the grl_sim fixture) runs a program as
a define-test would; its expectations are the test file's forms, their verdicts print as
the runner's report."""

from __future__ import annotations

import pytest
from testing_helpers import EXAMPLES

from grl.errors import GrlError
from grl.testing import simulate

OBSTACLE = str(EXAMPLES / "obstacle.grl")


def test_scripted_inputs_and_setup_from_python():
    ahead = "(list->vector (cons 400.0 (make-list 15 3000.0)))"
    run = simulate(OBSTACLE, inputs={"sonar": ahead}, cycles=4, setup="(define-signal speed 1)")
    assert run.summary == [] and run.simulation is None
    assert run.cycles == 4 and len(run.trace.rows) == 4
    assert run.always("blocked?")
    assert run.always("(= (rt-vector-rotation base) 0.8)")
    assert run.eventually("(> blocked-for 0.1)")
    assert run.at_least(3, "blocked?") and not run.at_most(2, "blocked?")
    verdict = run.never("blocked?")
    assert not verdict
    assert str(verdict).splitlines()[0] == "FAIL (never blocked?) (0.15 s, 4 cycles)"
    assert "decided at cycle 0 (0.0 s): it was true at 0.0 s" in str(verdict)
    assert "blocked? = #t" in str(verdict)


def test_a_world_run_gives_the_simulators_summary_and_a_frame():
    pytest.importorskip("pandas")  # to_frame needs it; the test extra has it
    run = simulate(OBSTACLE, world="arena", seconds=2)
    assert run.summary[0].startswith("simulated 41 cycles")
    frame = run.frame()
    assert list(frame.index) == list(range(41))
    assert {"front", "base", "clearance", "collisions"} <= set(frame.columns)
    assert run.never("(> collisions 0)")
    assert run.expect("(after 1.0 (always (> odometer 250)))")


def test_a_program_that_does_not_load_is_a_grl_error():
    with pytest.raises(GrlError, match="cannot read"):
        simulate(str(EXAMPLES / "nowhere.grl"), cycles=1)
    with pytest.raises(GrlError, match="unbound variable: nothing"):
        simulate(OBSTACLE, cycles=1, setup="(define-signal x nothing)")

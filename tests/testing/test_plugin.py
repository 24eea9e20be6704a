"""The pytest plugin (issue 27): pytest collects .test.grl files in a project, each
define-test an item with its name, a failure reported as grl test reports it; -k, -x and
--junitxml work as for Python tests; the grl_runtime and grl_sim fixtures."""

from __future__ import annotations

import xml.etree.ElementTree as ET

from testing_helpers import EXAMPLES, TESTS, WALL, plugin_args

import grl.sim
import grl.testing.python
import grl.testing.report  # noqa: F401
from grl import Runtime

# pytester's in-process runs forget the modules they import (numpy cannot be imported twice
# in one process): import here what a grl test run imports, so it stays
Runtime()

pytest_plugins = ["pytester"]

PROGRAM = f'(load "{WALL}")\n'


def test_pytest_collects_each_define_test_as_an_item(pytester):
    pytester.makefile(".test.grl", wall=TESTS)
    r = pytester.runpytest(*plugin_args(), "--collect-only", "-q")
    out = r.stdout.str()
    assert "wall.test.grl::turns away when something appears ahead" in out
    assert "wall.test.grl::keeps its speed" in out
    assert "2 tests collected" in out


def test_a_failure_is_the_runners_report_not_a_traceback(pytester):
    pytester.makefile(".test.grl", wall=TESTS)
    r = pytester.runpytest(*plugin_args())
    r.assert_outcomes(passed=1, failed=1)
    out = r.stdout.str()
    assert (
        "wall.test.grl:14:3: expectation 2 failed: (expect (always (> (rt-vector-translation"
        in out  # makefile strips the first newline
    )
    assert "decided at cycle 20 (1.0 s): it was false at 1.0 s" in out
    assert "base = (rt-vector 1.2 150.0)" in out
    assert "Traceback" not in out and "grl/testing" not in out


def test_k_x_and_junitxml_work_as_for_python_tests(pytester):
    pytester.makefile(".test.grl", wall=TESTS)
    r = pytester.runpytest(*plugin_args(), "-k", "turns")
    r.assert_outcomes(passed=1, deselected=1)
    r = pytester.runpytest(*plugin_args(), "-x", "-k", "speed or turns")
    r.assert_outcomes(passed=1, failed=1)
    xml = pytester.path / "out.xml"
    r = pytester.runpytest(*plugin_args(), f"--junitxml={xml}")
    cases = {c.get("name"): c for c in ET.parse(xml).getroot().iter("testcase")}
    assert set(cases) == {"turns away when something appears ahead", "keeps its speed"}
    failure = cases["keeps its speed"].find("failure")
    assert failure is not None and "expectation 2 failed" in failure.get("message")


def test_a_test_file_that_does_not_read_is_a_collection_error(pytester):
    pytester.makefile(".test.grl", broken=PROGRAM + '\n\n(define-test "x" (seconds 1)\n')
    r = pytester.runpytest(*plugin_args())
    r.assert_outcomes(errors=1)
    assert "broken.test.grl:4:1" in r.stdout.str()


def test_python_files_are_collected_as_before(pytester):
    pytester.makepyfile(test_plain="def test_one():\n    assert 1\n")
    pytester.makefile(".grl", notatest=PROGRAM)  # a program, not a test file
    r = pytester.runpytest(*plugin_args(), "--collect-only", "-q")
    assert "1 test collected" in r.stdout.str()


def test_grl_sim_fixture_runs_a_program_and_checks_expectations(pytester):
    pytester.makepyfile(
        test_sim=f"""
def test_corridor(grl_sim):
    run = grl_sim({str(EXAMPLES / "wall-follow.grl")!r}, world="corridor", seconds=10)
    assert run.cycles == 201
    assert any(line.startswith("collisions: 0") for line in run.summary)
    assert run.never("(> collisions 0)")
    assert run.always("(> clearance 150)")
    assert not run.always("(> clearance 390)")
    assert len(run.frame()) == 201

def test_runtime(grl_runtime):
    grl_runtime.eval("(define-signal x 1)")
    grl_runtime.step()
    assert grl_runtime.value("x") == 1
"""
    )
    r = pytester.runpytest(*plugin_args())
    r.assert_outcomes(passed=2)

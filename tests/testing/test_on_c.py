"""Behavior tests on the C back end (docs/testing.md, "On the C back end"): `grl test
--backend c` and pytest's `--grl-backend c` run every test on the native step function,
with the report the Python back end gives; a program C cannot be is the test's error,
located, not a pass on Python."""

from __future__ import annotations

import pytest
from testing_helpers import TESTS, WALL, plugin_args

from grl.cli import main
from grl.errors import GrlError

pytestmark = pytest.mark.slow
pytest_plugins = ["pytester"]


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("GRL_CACHE", str(tmp_path_factory.getbasetemp() / "grl-cache"))


def grl_test(capsys, *args: str) -> tuple[int, str, str]:
    status = main(["test", *args])
    out = capsys.readouterr()
    return status, out.out, out.err


def test_grl_test_on_c_reports_what_python_reports(tmp_path, capsys):
    (tmp_path / "wall.test.grl").write_text(TESTS)
    python = grl_test(capsys, str(tmp_path / "wall.test.grl"))
    c = grl_test(capsys, str(tmp_path / "wall.test.grl"), "--backend", "c")
    assert python[0] == c[0] == 1  # a pass and a failure
    lines_py, lines_c = python[1].splitlines(), c[1].splitlines()
    assert lines_c[:-1] == lines_py[:-1]  # the same failure, cycle and values read
    assert lines_c[-1] == lines_py[-1] + " (on the C back end)"
    assert "expectation 2 failed" in c[1] and c[2] == ""
    parallel = grl_test(capsys, str(tmp_path / "wall.test.grl"), "--backend", "c", "-j", "2")
    assert parallel[1] == c[1]


SYMBOLS = """(define-input x 0.0)
(define-signal mode (if (> x 1.0) 'fast 'slow))
(define-signal speed (if (eq? mode 'fast) 2.0 1.0))
(define-test "goes fast"
  (cycles 20)
  (ramp x 0.0 3.0 0.0 0.5)
  (expect (eventually (= speed 2.0))))
"""
"""A program with a symbol-valued signal, which the C back end refuses."""

REFUSED = (
    "error: the C back end cannot compile this test's program: {}:2:1: a symbol: "
    "C holds booleans, integers, reals and vectors of them (fast)"
)


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_a_program_c_cannot_be_is_the_tests_located_error(tmp_path, capsys, jobs):
    test = tmp_path / "sym.test.grl"
    test.write_text(SYMBOLS)
    assert grl_test(capsys, str(test), "-j", jobs)[0] == 0  # on Python it passes
    status, out, err = grl_test(capsys, str(test), "--backend", "c", "-j", jobs)
    assert status == 1
    assert out.splitlines()[:2] == ["FAIL goes fast", "  " + REFUSED.format(test)]
    assert err == ""  # said once, as the test's error: no warning beside it


def test_without_a_c_compiler_grl_test_says_so_before_any_test(tmp_path, capsys, monkeypatch):
    (tmp_path / "wall.test.grl").write_text(TESTS)
    monkeypatch.setenv("CC", "no-such-compiler-here")
    status, out, err = grl_test(capsys, str(tmp_path / "wall.test.grl"), "--backend", "c")
    assert status == 2 and out == ""
    assert "needs a C compiler: no-such-compiler-here not found" in err


def test_pytest_runs_grl_tests_on_c(pytester):
    pytester.makefile(".test.grl", wall=TESTS, sym=SYMBOLS)
    python = pytester.runpytest(*plugin_args())
    python.assert_outcomes(passed=2, failed=1)
    c = pytester.runpytest(*plugin_args(), "--grl-backend", "c")
    c.assert_outcomes(passed=1, failed=2)  # the symbols' test is C's error
    failure = [x for x in python.outlines if "expectation 2 failed" in x]
    assert failure and all(x in c.outlines for x in failure)
    assert any("the C back end cannot compile this test's program" in x for x in c.outlines)


def test_grl_sim_runs_a_program_on_c(grl_sim):
    python = grl_sim(str(WALL), world="corridor", seconds=5)
    c = grl_sim(str(WALL), world="corridor", seconds=5, backend="c")
    assert c.runtime.backend == "c" and hasattr(c.runtime.step_function.fn, "native")
    assert c.summary == python.summary
    assert bool(c.never("(> collisions 0)")) and bool(python.never("(> collisions 0)"))
    with pytest.raises(GrlError, match="the C back end cannot compile this test's program"):
        grl_sim(str(WALL), cycles=5, setup="(define-signal mode 'fast)", backend="c")

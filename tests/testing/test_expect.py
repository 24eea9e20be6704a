"""Each temporal form against a hand-computed trace (issue 27): when it is decided (the
first cycle, an early decision, the first cycle past its window, the last cycle) and how,
and the status signal's value cycle by cycle.

The scripted input x, at dt 0.05 s over 6 cycles (set before cycle 2 and cycle 4):

| cycle | 0   | 1    | 2   | 3    | 4   | 5    |
| time  | 0.0 | 0.05 | 0.1 | 0.15 | 0.2 | 0.25 |
| x     | 0   | 0    | 1   | 1    | 0   | 0    |
"""

from __future__ import annotations

import pytest

from grl.testing import read_test_file, run_test

PROGRAM = "\n(define-input x 0)\n(define-signal double (* 2 x))\n"

# (expectation, passed, the cycle that decided it)
CASES = [
    ("(always (= x 0))", False, 2),  # fails at its first false cycle
    ("(always (= x 1))", False, 0),  # the first cycle
    ("(= x 0)", False, 2),  # a bare condition means always
    ("(always (>= x 0))", True, 5),  # passes at the last cycle
    ("(never (> x 1))", True, 5),
    ("(never (= x 1))", False, 2),
    ("(eventually (= x 1))", True, 2),  # decided early
    ("(eventually (= cycle 5))", True, 5),  # the last cycle counts
    ("(eventually (= x 5))", False, 5),
    ("(within 0.05 (= x 1))", False, 2),  # window 0 to 0.05 s: decided past it
    ("(within 0.1 (= x 1))", True, 2),  # the window's end is inclusive
    ("(after 0.2 (always (= x 0)))", True, 5),
    ("(after 0.15 (always (= x 0)))", False, 3),  # from 0.15 s: cycle 3 is in it
    ("(after 0.1 (within 0.05 (always (= x 1))))", True, 4),  # passes past its window
    ("(after 0.25 (eventually (= x 1)))", False, 5),
    ("(at-least 1 (rising-edge (= x 1)))", True, 2),
    ("(at-least 2 (rising-edge (= x 1)))", False, 5),
    ("(at-most 0 (falling-edge (= x 1)))", False, 4),
    ("(at-most 2 (= x 1))", True, 5),
    ("(exactly 2 (= x 1))", True, 5),
    ("(exactly 1 (= x 1))", False, 3),  # a second true cycle decides it early
    ("(exactly 3 (= x 1))", False, 5),
    ("(after 0.1 (exactly 1 (= double 2)))", False, 3),
]


def make_test_file(tmp_path, expectations: list[str], extra: str = "") -> object:
    lines = "\n".join(f"  (expect {e})" for e in expectations)
    text = (
        f'{PROGRAM}\n(define-test "t"\n  (inputs (x 0))\n  (at 0.1 (set-input! x 1))\n'
        f"  (at 0.2 (set-input! x 0))\n  (dt 0.05)\n  (cycles 6){extra}\n{lines})\n"
    )
    path = tmp_path / "t.test.grl"
    path.write_text(text)
    return read_test_file(str(path))


@pytest.mark.parametrize("expectation, passed, cycle", CASES)
def test_each_form_is_decided_at_the_cycle_worked_out_by_hand(tmp_path, expectation, passed, cycle):
    tf = make_test_file(tmp_path, [expectation])
    result = run_test(tf, tf.tests[0])
    assert result.error is None, result.error
    (o,) = result.outcomes
    assert (o.passed, o.cycle) == (passed, cycle)
    assert o.time == pytest.approx(cycle * 0.05)
    assert result.passed is passed


def test_all_at_once_give_the_same_verdicts_as_each_alone(tmp_path):
    tf = make_test_file(tmp_path, [e for e, _, _ in CASES])
    result = run_test(tf, tf.tests[0])
    assert [(o.passed, o.cycle) for o in result.outcomes] == [(p, c) for _, p, c in CASES]


def test_the_status_signal_keeps_its_first_verdict(tmp_path):
    tf = make_test_file(tmp_path, ["(eventually (= x 1))", "(always (= x 0))", "(never (> x 1))"])
    result = run_test(tf, tf.tests[0])
    statuses = [row[2:] for row in result.trace]
    assert statuses == [(0, 0, 0), (0, 0, 0), (1, -1, 0), (1, -1, 0), (1, -1, 0), (1, -1, 1)]
    assert [row[0] for row in result.trace] == [0, 1, 2, 3, 4, 5]


def test_a_decision_reports_the_values_its_condition_read(tmp_path):
    tf = make_test_file(tmp_path, ["(always (< (+ x double) 3))"])
    (o,) = run_test(tf, tf.tests[0]).outcomes
    assert (o.passed, o.cycle) == (False, 2)
    assert o.values == [("x", "1"), ("double", "2")]
    assert o.why == "it was false at 0.1 s"
    assert o.where.endswith("t.test.grl:11:3")


@pytest.mark.parametrize(
    "expectation, message, col",
    [
        ("(always (+ x 1))", "(+ x 1) is a number signal, not a condition", 19),
        (
            "(always (and (eventually x) #t))",
            "(eventually ...) is an expectation, not a signal",
            24,
        ),
        ("(always (> y 1))", "unbound variable: y", 22),
        ("(always (> clearance 1))", "clearance is what the simulator measures", 19),
        ("(sometimes (> x 1))", "unbound variable: sometimes", 11),
        ("(within 1.0)", "within takes seconds and an expectation", 11),
        ("(at-least 1.5 x)", "at-least's count must be a whole number", 21),
        ("(after -1 (always x))", "after's seconds must be a finite number of at least 0", 18),
    ],
)
def test_a_malformed_expectation_is_a_located_error(tmp_path, expectation, message, col):
    from grl.errors import GrlError

    try:
        tf = make_test_file(tmp_path, [expectation])
    except GrlError as e:  # found when the file is read
        assert message in e.sentence()
        assert (e.span.line, e.span.col) == (11, col), e.format()
        return
    result = run_test(tf, tf.tests[0])  # found when the test is built
    assert not result.passed
    assert message in result.error
    assert f"t.test.grl:11:{col}:" in result.error, result.error

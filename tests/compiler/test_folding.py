"""Single-use temporaries fold into their reader's line (grl/compiler/folding.py): an
unnamed computation that cannot fail is part of the one expression that reads it, so an
arm of a signal `if` is computed only in the cycles that take it; the values, the
named signals' lines and the error locations of a failing cycle stay as they were."""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.errors import RunError

PROGRAM = """(define-input x 0.0)
(define-input v (make-vector 4 1.5))
(define-input i 0)
(define-signal m (if (< x 1) (* x 2.0) (+ x (/ x 4.0))))
(define-signal w (if (> x 5) (max x (* 2 (vector-ref v 1))) (- x 1)))
(define-signal bad (+ (* x 3.0) (vector-ref v i)))
"""


def test_an_arm_folds_into_the_mux_line_and_gives_the_same_values():
    rt = Runtime()
    rt.eval(PROGRAM, "prog.grl")
    assert len(rt.generated_source("m").splitlines()) == 1  # one line: test and both arms
    for x in (0.0, 0.5, 2.0, 7.0, -3.0):
        rt.set_input("x", x)
        rt.step()
        assert rt.value("m") == (x * 2.0 if x < 1 else x + x / 4.0)
        assert rt.value("w") == (max(x, 2 * 1.5) if x > 5 else x - 1)
        assert rt.value("bad") == x * 3.0 + 1.5


def test_what_can_fail_keeps_its_line_and_its_location():
    rt = Runtime()
    rt.eval(PROGRAM, "prog.grl")
    lines = rt.generated_source("bad").splitlines()
    assert len(lines) == 2 and "__vref" in lines[0] and "(s0 * 3.0)" in lines[1]
    rt.set_input("i", 9)
    with pytest.raises(RunError) as e:
        rt.step()
    assert "index 9 is out of range" in str(e.value)
    assert (e.value.span.source, e.value.span.line, e.value.span.col) == ("prog.grl", 6, 1)


def test_named_signals_and_what_state_elements_read_keep_their_lines():
    rt = Runtime()
    rt.eval("""(define-input x 0.0)
(define-signal half (* x 0.5))
(define-signal p (previous (* x 2.0) 0.0))
(define-signal y (+ half 1.0))""")
    src = rt.generated_source()
    assert "# half" in src and "(s0 * 2.0)  # (* ...) in p" in src
    for x in (1.0, 3.0):
        rt.set_input("x", x)
        rt.step()
    assert (rt.value("half"), rt.value("p"), rt.value("y")) == (1.5, 2.0, 2.5)


def test_deep_chains_stay_bounded_lines():
    chain = "x"
    for _ in range(40):
        chain = f"(+ (* {chain} 0.5) 1.0)"
    rt = Runtime()
    rt.eval(f"(define-input x 0.0)\n(define-signal y {chain})")
    want = 0.0
    for _ in range(40):
        want = want * 0.5 + 1.0
    rt.step()
    assert rt.value("y") == want
    assert max(line.count("(") for line in rt.generated_source("y").splitlines()) <= 20

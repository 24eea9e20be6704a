"""SPEC §5: run-time values are real. Scheme has complex numbers at compile time
(R7RS 6.2.6); one that would reach the signal network is a link-time error when it is
a constant and a run-time error when a cycle computes it, each naming the value."""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.errors import LinkError, RunError


@pytest.mark.parametrize(
    ("src", "message"),
    [
        ("(define-signal x 1+2i)", "1+2i is a complex number, which cannot be a run-time value"),
        ("(define-input a 1.0+2.0i)", "1.0+2.0i is a complex number"),
        ("(define-input a 0)\n(define-signal x (+ a (sqrt -4)))", "+2i is a complex number"),
        (
            "(define-input a 0)\n(define-signal x (vector a (log -1)))",
            "0.0+3.141592653589793i is a complex number",
        ),
        # a computation over constant signals is folded when linking
        (
            "(define-signal k -4)\n(define-signal x (sqrt k))",
            "sqrt: (sqrt -4) is the complex number +2i, and run-time values are real numbers",
        ),
    ],
)
def test_a_complex_constant_is_a_link_error(src, message):
    rt = Runtime()
    with pytest.raises(LinkError) as info:
        rt.eval(src)
        rt.step()
    assert message in info.value.sentence()


@pytest.mark.parametrize(
    ("expr", "a", "b", "message"),
    [
        ("(sqrt a)", -4, 0, "sqrt: (sqrt -4) is the complex number +2i"),
        ("(sqrt a)", -2.0, 0, "sqrt: (sqrt -2.0) is the complex number 0.0+1.4142135623730951i"),
        ("(log a)", -1, 0, "log: (log -1) is the complex number 0.0+3.141592653589793i"),
        ("(log a b)", -8, 2, "log: (log -8 2) is the complex number"),
        ("(asin a)", 2, 0, "asin: (asin 2) is the complex number"),
        ("(acos a)", -2.0, 0, "acos: (acos -2.0) is the complex number"),
        ("(expt a b)", -8.0, 0.5, "expt: (expt -8.0 0.5) is the complex number"),
        ("(expt a b)", -4, 0.5, "expt: (expt -4 0.5) is the complex number"),
        (
            "((lift (lambda (v) (make-rectangular v 1))) a)",
            1,
            0,
            "returned 1+i, which is not a run-time value",
        ),
    ],
)
def test_a_complex_result_in_a_cycle_is_a_run_time_error(expr, a, b, message):
    rt = Runtime()
    rt.eval(f"(define-input a {a})\n(define-input b {b})\n(define-signal x {expr})")
    with pytest.raises(RunError) as info:
        rt.step()
    assert message in info.value.sentence()
    assert "computing x failed" in info.value.sentence()


@pytest.mark.parametrize(
    ("expr", "a", "b", "value"),
    [
        ("(sqrt a)", 4, 0, 2),
        ("(sqrt a)", 2.25, 0, 1.5),
        ("(log a)", 1, 0, 0.0),
        ("(asin a)", 1, 0, 1.5707963267948966),
        ("(expt a b)", 4, 0.5, 2.0),
        ("(expt a b)", -8, 3, -512),
    ],
)
def test_real_results_of_the_same_operators_are_unchanged(expr, a, b, value):
    rt = Runtime()
    rt.eval(f"(define-input a {a})\n(define-input b {b})\n(define-signal x {expr})")
    rt.step()
    got = rt.value("x")
    assert got == value and type(got) is type(value)


def test_the_cycle_after_the_input_turns_negative_fails():
    rt = Runtime()
    rt.eval("(define-input a 9)\n(define-signal x (sqrt a))")
    rt.step()
    assert rt.value("x") == 3
    rt.set_input("a", -9)
    with pytest.raises(RunError) as info:
        rt.step()
    assert "(sqrt -9) is the complex number +3i" in info.value.sentence()

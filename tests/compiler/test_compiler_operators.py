"""SPEC §3, §5: every lifted primitive computes at run time what it computes at
compile time (the run-time value of Scheme's result: no rationals at run time), over
scalars and element-wise over vectors."""

from __future__ import annotations

import itertools

import pytest

from grl import Runtime
from grl.errors import GrlError, RunError
from grl.reader import write_string
from grl.signals.lifting import runtime_value

EXPRESSIONS = [
    "(+ a b)",
    "(- a b)",
    "(* a b)",
    "(/ a b)",
    "(/ a)",
    "(/ a b 3)",
    "(- a)",
    "(+ a)",
    "(quotient a b)",
    "(remainder a b)",
    "(modulo a b)",
    "(abs a)",
    "(min a b)",
    "(max a b)",
    "(max a 2.0)",
    "(min a 2.5)",
    "(floor a)",
    "(ceiling a)",
    "(round a)",
    "(truncate a)",
    "(sqrt a)",
    "(exp a)",
    "(log a)",
    "(log a 2)",
    "(sin a)",
    "(cos a)",
    "(tan a)",
    "(asin (/ a 10))",
    "(acos (/ a 10))",
    "(atan a)",
    "(atan a b)",
    "(expt a b)",
    "(square a)",
    "(exact a)",
    "(inexact a)",
    "(= a b)",
    "(< a b)",
    "(> a b)",
    "(<= a b)",
    "(>= a b)",
    "(< a b 10)",
    "(not a)",
    "(eq? a b)",
    "(eqv? a b)",
    "(equal? a b)",
    "(zero? a)",
    "(positive? a)",
    "(negative? a)",
    "(even? a)",
    "(odd? a)",
    "(clamp a 0 3)",
]
VALUES = [(7, 2), (-7, 2), (7.5, 2), (2, 7.0), (0, 3), (-2.5, -1), (3, 3), (4, 0.5)]


def compile_time(expr: str, a: object, b: object) -> object:
    try:
        return runtime_value(Runtime().eval(f"(let ((a {a}) (b {b})) {expr})"))
    except GrlError:
        return GrlError


@pytest.mark.parametrize(("expr", "ab"), list(itertools.product(EXPRESSIONS, VALUES)))
def test_run_time_scalar_agrees_with_compile_time(expr, ab):
    a, b = ab
    expected = compile_time(expr, a, b)
    rt = Runtime()
    rt.eval(f"(define-input a {a})\n(define-input b {b})\n(define-signal x {expr})")
    if expected is GrlError:
        with pytest.raises(RunError):
            rt.step()
        return
    rt.step()
    assert write_string(rt.value("x")) == write_string(expected)


@pytest.mark.parametrize(
    "expr",
    [
        "(+ v 1)",
        "(* v v)",
        "(- v)",
        "(/ v 2)",
        "(abs v)",
        "(max v 2)",
        "(min v 2)",
        "(sqrt (abs v))",
        "(floor (/ v 3))",
        "(< v 2)",
        "(= v 2)",
        "(zero? v)",
        "(clamp v 0 2)",
        "(remainder v 2)",
        "(exact (round (/ v 2)))",
    ],
)
def test_run_time_vector_is_element_wise(expr):
    values = [4, -1, 2, 0]
    rt = Runtime()
    rt.eval(f"(define-input v (vector {' '.join(map(str, values))}))\n(define-signal x {expr})")
    rt.step()
    got = [float(x) if not isinstance(x, bool) else x for x in rt.value("x").tolist()]
    want = []
    for e in values:
        r = runtime_value(Runtime().eval(f"(let ((v {e})) {expr})"))
        want.append(float(r) if not isinstance(r, bool) else r)
    assert got == want


def test_division_of_constants_folds_like_run_time_division():
    rt = Runtime()
    rt.eval(
        "(define-input six 6)\n(define-signal folded (/ 6 3))\n(define-signal computed (/ six 3))"
        "\n(define-signal half (/ six 4))"
    )
    rt.step()
    assert (rt.value("folded"), rt.value("computed"), rt.value("half")) == (2, 2, 1.5)
    assert type(rt.value("computed")) is int


def test_a_negative_constant_base_of_expt_is_the_base():
    # -2 ** v would be -(2 ** v) in the generated Python (found by the C back end's sweep)
    rt = Runtime()
    rt.eval("(define-input v (vector 2.0 3.0 0.5))\n(define-signal p (expt -2 v))")
    rt.step()
    got = rt.value("p").tolist()
    assert got[:2] == [4.0, -8.0]
    assert got[2] != got[2]  # (-2) ** 0.5 is NaN in a vector, as numpy and C compute it

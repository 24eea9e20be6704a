"""Issue 12, link-time checks: the operators' arguments (count and kind), regions no
longer than their vectors, multiplexers that never turn a scalar into a group, huge
exact integers in vectors, and lifted procedures that return something that is not a
run-time value. Each is a located GrlError (or a RunError of the failed cycle, which
commits nothing)."""

from __future__ import annotations

import numpy as np
import pytest

from grl import Runtime
from grl.errors import GrlError, LinkError, RunError, SchemeError
from grl.reader.datum import Symbol

PRELUDE = """(define-input s 1.0)
(define-input n 3)
(define-input b #f)
(define-input v (make-vector 4 1.0))
(define-signal g (rt-vector s 1.0))
"""
LINE = 2  # the line of the definition under test: `refused` starts it with a newline


def refused(text: str, kind: type = GrlError) -> GrlError:
    rt = Runtime()
    rt.eval(PRELUDE)
    with pytest.raises(kind) as e:
        rt.eval("\n" + text)
    assert "a" not in rt.table.cells  # the transaction was rolled back
    return e.value


# --- argument counts: refused at the call ----------------------------------------------


@pytest.mark.parametrize(
    ("call", "words"),
    [
        (
            "(vector-region-circular s 12)",
            "vector-region-circular: wrong number of arguments: expected exactly 3, got 2",
        ),
        (
            "(vector-min-region v)",
            "vector-min-region: wrong number of arguments: expected exactly 3",
        ),
        ("(vector-ref v)", "vector-ref: wrong number of arguments: expected exactly 2, got 1"),
        ("(vector-max v 1)", "vector-max: wrong number of arguments"),
        ("(vector-reduce + v)", "vector-reduce: wrong number of arguments"),
        ("(not b b)", "not: wrong number of arguments: expected exactly 1, got 2"),
        ("(eq? s)", "eq?: wrong number of arguments: expected exactly 2, got 1"),
        ("(clamp s 0)", "clamp: wrong number of arguments: expected exactly 3, got 2"),
        ("(compose-activation not)", "compose-activation: wrong number of arguments"),
    ],
)
def test_a_wrong_number_of_arguments_is_an_error_at_the_call(call, words):
    e = refused(f"(define-signal a {call})", SchemeError)
    assert words in e.sentence()
    assert (e.span.line, e.span.col) == (LINE, 18)  # the call, not the definition


# --- argument kinds ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "words"),
    [
        ("(vector-ref v 1.5)", "vector-ref: expected an exact integer index (argument 2), got 1.5"),
        ("(vector-ref v 'x)", "vector-ref: expected an exact integer index (argument 2), got x"),
        ("(vector-ref 5 n)", "vector-ref: expected a vector (argument 1), got 5"),
        ("(vector-region v n 2.0)", "expected an exact integer length (argument 3), got 2.0"),
        ("(vector-region-circular v n -1)", "the length must be at least 0, not -1"),
        ("(vector-reduce 1 0 v)", "vector-reduce: expected a procedure (argument 1), got 1"),
        (
            "(compose-activation not 3)",
            "compose-activation: expected a behavior (argument 2), got 3",
        ),
        ("(compose-motor-vector 3 g)", "compose-motor-vector: expected a procedure (argument 1)"),
    ],
)
def test_a_constant_argument_of_the_wrong_kind_is_an_error_at_the_call(call, words):
    e = refused(f"(define-signal a {call})", SchemeError)
    assert words in e.sentence()
    assert (e.span.line, e.span.col) == (LINE, 18)


@pytest.mark.parametrize(
    ("call", "words"),
    [
        ("(vector-ref s 0)", "vector-ref: expected a vector signal, but s is a scalar"),
        ("(vector-ref v b)", "vector-ref: type clash: the index b is a bool, not a number"),
        ("(vector-ref v v)", "vector-ref: the index v is a vector, not an index"),
        ("(vector-ref v s)", "the index s is an inexact number"),
        ("(vector-region v b 2)", "the start b is a bool"),
        ("(vector-min-region v 0 0)", "an empty region (length 0) of v has no minimum"),
        ("(vector-max (vector-region v 0 0))", "vector-max: (vector-region ...) in a is an empty"),
        ("(vector-reduce + v v)", "the initial value v is a vector"),
        ("(vector (quote x) s)", "vector: the element x is a symbol"),
        ("(= b #t)", "=: type clash: b is a bool, not a number"),
        ("(quotient n 0.5)", "quotient: expected an integer, but 0.5 is not one"),
        ("(if b (quote x) v)", "if: the arm x is a symbol"),
        ("(if g 1 2)", "if: the test is a group (an rt-vector), not a signal"),
    ],
)
def test_a_signal_argument_of_the_wrong_kind_is_a_link_error_at_the_definition(call, words):
    e = refused(f"(define-signal a {call})", LinkError)
    assert words in e.sentence()
    assert (e.span.line, e.span.col) == (LINE, 1)


def test_an_index_signal_that_is_not_an_exact_integer_is_a_run_error_naming_it():
    rt = Runtime()
    rt.eval(PRELUDE + "(define-signal a (vector-ref v (* s 2)))")
    with pytest.raises(RunError) as e:
        rt.step()
    assert (
        "computing a failed: vector-ref: the index must be an exact integer, not 2.0"
        in e.value.sentence()
    )
    assert rt.cycle == 0


# --- regions longer than their vector --------------------------------------------------------


@pytest.mark.parametrize(
    "call",
    [
        "(vector-region-circular v 0 100000000)",
        "(vector-region-circular v 3 5)",
        "(vector-region v 0 5)",
        "(vector-min-region v 0 5)",
    ],
)
def test_a_region_longer_than_its_vector_is_refused_when_linking(call):
    e = refused(f"(define-signal a {call})", LinkError)
    assert "is longer than v, which has 4 elements" in e.sentence()
    assert e.span.line == LINE


def test_a_circular_region_of_the_whole_vector_still_wraps():
    rt = Runtime()
    rt.eval("(define-input v (vector 1 2 3 4))\n(define-signal a (vector-region-circular v 3 4))")
    rt.step()
    assert rt.value("a").tolist() == [4, 1, 2, 3]


def test_a_region_of_a_scheme_vector_longer_than_it_is_a_scheme_error_at_once():
    rt = Runtime()
    with pytest.raises(
        SchemeError, match="the length 100000000 is not between 0 and the vector's length 2"
    ):
        rt.eval("(vector-region-circular (vector 1 2) 0 100000000)")


def test_a_computed_region_length_is_checked_every_cycle():
    rt = Runtime()
    rt.eval(
        "(define-input v (vector 5 2 7))\n(define-input k 2)\n(define-input i 0)\n"
        "(define-signal m (vector-min-region v i k))"
    )
    rt.step()
    assert rt.value("m") == 2
    for inputs, words in (
        ({"k": 4}, "elements 0 to 3 are out of range for a vector of 3"),
        ({"k": 0}, "an empty region (length 0) has no minimum"),
        ({"k": 1, "i": 3}, "elements 3 to 3 are out of range"),
    ):
        for name, value in inputs.items():
            rt.set_input(name, value)
        with pytest.raises(RunError) as e:
            rt.step()
        assert f"computing m failed: vector-min-region: {words}" in e.value.sentence()
        assert e.value.span.line == 4
    assert rt.cycle == 1  # the failed cycles committed nothing


# --- multiplexers never turn a scalar into a group --------------------------------------


@pytest.mark.parametrize(
    ("expr", "words"),
    [
        (
            "(if (< s 1) (rt-vector 1.0 0.0) 300.0)",
            "the first arm is an rt-vector, the second arm is the constant 300.0",
        ),
        (
            "(if (< s 1) 300.0 g)",
            "the first arm is the constant 300.0, the second arm g is an rt-vector",
        ),
        (
            "(if (< s 1) g (xy-vector 1 2))",
            "the first arm g is an rt-vector, the second arm is an xy-vector",
        ),
        ("(if (< s 1) v g)", "the first arm v is not a group, the second arm g is an rt-vector"),
        ("(cond ((< s 1) g) ((< s 2) 3) (else g))", "the first arm is the constant 3"),
        ("(when (< s 1) g)", "the second arm is the constant #f"),
    ],
)
def test_a_mux_of_a_group_and_something_else_is_a_link_error_naming_both_arms(expr, words):
    e = refused(f"(define-signal a {expr})", LinkError)
    assert words in e.sentence() and "if: the arms do not agree: " in e.sentence()
    assert "never turns a scalar into a group" in e.sentence()
    assert e.span.line == LINE


def test_a_redefinition_that_makes_a_mux_arm_a_group_is_refused():
    rt = Runtime()
    rt.eval(PRELUDE + "(define-signal turn 300.0)\n(define-output base (if (< s 1) 0.0 turn))")
    rt.step()
    with pytest.raises(
        LinkError, match="the first arm is the constant 0.0, the second arm turn is an rt-vector"
    ):
        rt.eval("(define-signal turn (rt-vector 2.0 0.0))")
    rt.step()  # the old program runs on
    assert rt.value("base") == 300.0


def test_vector_and_scalar_arms_still_select_element_wise():
    rt = Runtime()
    rt.eval(
        "(define-input sonar (vector 100.0 900.0))\n"
        "(define-signal near (if (< sonar 500) 0.0 sonar))\n"
        "(define-signal pick (if (> (vector-ref sonar 0) 0) sonar 1.0))\n"
        "(define-signal both (if (< cycle 1) (rt-vector 1 2) (rt-vector 3 4)))"
    )
    rt.step()
    assert rt.value("near").tolist() == [0.0, 900.0]
    assert rt.value("pick").tolist() == [100.0, 900.0]
    assert rt.value("both")["translation"] == 2


# --- huge exact integers ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "text",
    [
        "(define-input a (make-vector 2 99999999999999999999))",
        "(define-signal a (vector s 99999999999999999999))",
        "(define-signal a (+ v 99999999999999999999))",
        "(define-signal a (list->vector (list 1.0 (expt 10 400))))",
    ],
)
def test_a_huge_exact_integer_in_a_vector_is_a_link_error(text):
    e = refused(text, LinkError)
    assert "is too large" in e.sentence() and "at most 64 bits" in e.sentence()
    assert e.span.line == LINE


def test_a_large_integer_among_floats_becomes_a_float():
    rt = Runtime()
    rt.eval("(define-input a (vector 1.0 99999999999999999999))")
    rt.step()
    assert rt.value("a").tolist() == [1.0, 1e20]


def test_a_huge_power_of_a_signal_is_a_run_error_not_a_hang():
    rt = Runtime()
    rt.eval(
        PRELUDE + "(define-signal a (expt n 99999999999999999999))\n(define-signal sq (expt n 2))"
    )
    with pytest.raises(
        RunError, match="computing a failed: expt: the exact result would be too large"
    ):
        rt.step()
    rt.eval("(define-signal a (expt n 0.5))")
    rt.step()
    assert rt.value("sq") == 9 and rt.value("a") == pytest.approx(3**0.5)


# --- lifted procedures return run-time values ---------------------------------------------


@pytest.mark.parametrize(
    ("fn", "shown"),
    [
        (lambda x: None, "None"),
        (lambda x: "far", "'far'"),
        (lambda x: [1.0, 2.0], "[1.0, 2.0]"),
        (lambda x: np.zeros((2, 2)), "array([[0., 0.], [0., 0.]])"),
        (lambda x: {"x": 1}, "{'x': 1}"),
    ],
)
def test_a_python_callable_returning_a_wrong_kind_fails_the_cycle_naming_the_value(fn, shown):
    rt = Runtime()
    rt.define("f", fn)
    rt.eval(
        "(define-input x 1.0)\n(define-register r 0)\n"
        "(define-signal a ((lift f) x))\n(define-signal c)\n(define-signal c (previous (+ c 1) 0))"
    )
    with pytest.raises(RunError) as e:
        rt.step()
    msg = e.value.sentence()
    assert (
        f"cycle 0: computing a failed: (lift <lambda>) returned {shown}, which is not a "
        "run-time value" in msg
    )
    assert e.value.span.line == 3
    assert rt.cycle == 0  # nothing committed
    rt.define("f", lambda x: x * 2)
    rt.eval("(define-signal a ((lift f) x))")
    rt.step(2)
    assert (rt.value("a"), rt.value("c")) == (2.0, 1)


@pytest.mark.parametrize(
    ("body", "shown"),
    [
        ('"far"', '"far"'),
        ("(list 1 2)", "(1 2)"),
        ("(if #f #f)", "#<unspecified>"),
        ("(vector 'x)", "#(x)"),
    ],
)
def test_a_scheme_procedure_returning_a_wrong_kind_fails_the_cycle(body, shown):
    rt = Runtime()
    rt.eval(f"(define (named x) {body})\n(define-signal a ((lift named) cycle))")
    with pytest.raises(RunError) as e:
        rt.step()
    assert f"computing a failed: (lift named) returned {shown}, which is not" in e.value.sentence()


def test_a_lifted_procedure_may_return_numbers_booleans_symbols_and_vectors():
    rt = Runtime()
    rt.define("py", lambda x: np.float64(x) if x < 2 else np.array([x, x]))
    rt.eval(
        "(define (sc x) (if (> x 0) 'pos (vector x 1/2)))\n"
        "(define-signal p ((lift py) cycle))\n(define-signal q ((lift sc) cycle))"
    )
    rt.step()
    assert (rt.value("p"), rt.value("q").tolist()) == (0.0, [0.0, 0.5])
    assert type(rt.value("p")) is float
    rt.step(2)
    assert (rt.value("p").tolist(), rt.value("q")) == ([2, 2], Symbol.intern("pos"))


def test_a_fold_whose_procedure_returns_a_string_fails_the_cycle():
    rt = Runtime()
    rt.eval(
        '(define-input v (vector 1 2))\n(define-signal a (vector-reduce (lambda (acc x) "no") 0 v))'
    )
    with pytest.raises(RunError, match='vector-reduce\'s procedure returned "no"'):
        rt.step()

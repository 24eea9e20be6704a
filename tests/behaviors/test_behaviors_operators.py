"""SPEC §8.1: each arbitration operator and its edge cases, through the public API.

b1 is binary (activation a1, a boolean), b2 graded (a2, a number), b3 binary (a3);
their motor vectors are rt-vectors (1 10), (2 20), (3 30).
"""

import numpy as np
import pytest

from grl import Runtime
from grl.errors import LinkError

PRELUDE = """
(define-input a1 #f)
(define-input a2 0.0)
(define-input a3 #f)
(define-signal b1 (behavior a1 (rt-vector 1 10)))
(define-signal b2 (behavior a2 (rt-vector 2 20)))
(define-signal b3 (behavior a3 (rt-vector 3 30)))
"""


def run(expr: str, a1=False, a2=0.0, a3=False, prelude: str = PRELUDE) -> Runtime:
    rt = Runtime()
    rt.eval(prelude + f"\n(define-signal r {expr})")
    rt.set_input("a1", a1)
    rt.set_input("a2", a2)
    rt.set_input("a3", a3)
    rt.step()
    return rt


CASES = [
    # behavior-or: the first active argument's motor; activation #t if any is active
    (
        "(behavior-or b1 b2 b3)",
        (False, 0.0, False),
        "(behavior #f (rt-vector 3 30))",
    ),  # none active: the last's motor
    ("(behavior-or b1 b2 b3)", (True, 0.0, True), "(behavior #t (rt-vector 1 10))"),
    ("(behavior-or b1 b2 b3)", (False, 0.5, True), "(behavior #t (rt-vector 2 20))"),
    ("(behavior-or b1 b2 b3)", (False, 0.0, True), "(behavior #t (rt-vector 3 30))"),
    (
        "(behavior-or b1 b2 b3)",
        (False, -1.0, False),
        "(behavior #f (rt-vector 3 30))",
    ),  # < 0 is not active
    ("(behavior-or b2)", (False, 0.25, False), "(behavior #t (rt-vector 2 20))"),
    ("(behavior-or)", (False, 0.0, False), "(behavior #f 0)"),
    # behavior-max: greatest activation (#t counts 1), the earliest wins a tie
    (
        "(behavior-max b1 b2 b3)",
        (False, 0.0, False),
        "(behavior #f (rt-vector 1 10))",
    ),  # all 0: a tie, the first
    ("(behavior-max b1 b2 b3)", (True, 0.5, False), "(behavior #t (rt-vector 1 10))"),
    ("(behavior-max b1 b2 b3)", (True, 2.0, False), "(behavior 2.0 (rt-vector 2 20))"),
    (
        "(behavior-max b1 b2 b3)",
        (True, 1.0, True),
        "(behavior #t (rt-vector 1 10))",
    ),  # three-way tie
    (
        "(behavior-max b1 b2 b3)",
        (False, 1.0, True),
        "(behavior 1.0 (rt-vector 2 20))",
    ),  # b2 ties b3, b2 first
    ("(behavior-max b1 b2 b3)", (False, -1.0, False), "(behavior #f (rt-vector 1 10))"),
    # behavior-+: motor Σ aᵢ·mᵢ; activation the leading argument, else Σ aᵢ
    ("(behavior-+ b1 b2 b3)", (True, 0.5, False), "(behavior 1.5 (rt-vector 2.0 20.0))"),
    ("(behavior-+ b1 b2 b3)", (False, 0.0, False), "(behavior 0.0 (rt-vector 0.0 0.0))"),
    ("(behavior-+ 7 b1 b2)", (True, 0.5, False), "(behavior 7 (rt-vector 2.0 20.0))"),
    (
        "(behavior-+ a1 b2 b3)",
        (True, 0.5, True),
        "(behavior #t (rt-vector 4.0 40.0))",
    ),  # a signal leads
    ("(behavior-+ #f b1)", (True, 0.0, False), "(behavior #f (rt-vector 1 10))"),
    # weighted-sum: the motor vector of behavior-+ only
    ("(weighted-sum b1 b2 b3)", (True, 0.5, True), "(rt-vector 5.0 50.0)"),
    ("(weighted-sum b1 b3)", (False, 0.0, False), "(rt-vector 0 0)"),
    # behavior-average: Σ aᵢ·mᵢ / Σ aᵢ (zero when Σ aᵢ = 0); activation the mean aᵢ
    ("(behavior-average b1 b2 b3)", (True, 1.0, True), "(behavior 1.0 (rt-vector 2.0 20.0))"),
    (
        "(behavior-average b1 b2 b3)",
        (False, 0.0, False),
        "(behavior 0.0 (rt-vector 0.0 0.0))",
    ),  # zero weight
    (
        "(behavior-average b1 b2 b3)",
        (True, -1.0, False),
        "(behavior 0.0 (rt-vector 0.0 0.0))",
    ),  # Σ aᵢ = 0, Σ aᵢmᵢ ≠ 0
    ("(behavior-average #t b1 b2)", (True, 1.0, False), "(behavior #t (rt-vector 1.5 15.0))"),
    ("(behavior-average 0.5 b1 b2)", (False, 0.0, False), "(behavior 0.5 (rt-vector 0.0 0.0))"),
    # suppress: behavior-or of high and low
    ("(suppress b1 b3)", (True, 0.0, True), "(behavior #t (rt-vector 1 10))"),
    ("(suppress b1 b3)", (False, 0.0, True), "(behavior #t (rt-vector 3 30))"),
    ("(suppress b1 b3)", (False, 0.0, False), "(behavior #f (rt-vector 3 30))"),
    # inhibit: activation false (binary) or 0 (graded) while c is true
    ("(inhibit b3 a1)", (True, 0.0, True), "(behavior #f (rt-vector 3 30))"),
    ("(inhibit b3 a1)", (False, 0.0, True), "(behavior #t (rt-vector 3 30))"),
    ("(inhibit b2 a1)", (True, 0.5, False), "(behavior 0 (rt-vector 2 20))"),
    ("(inhibit b2 a1)", (False, 0.5, False), "(behavior 0.5 (rt-vector 2 20))"),
    ("(inhibit b2 (> a2 1))", (False, 2.0, False), "(behavior 0 (rt-vector 2 20))"),
    # compose-activation, compose-motor-vector
    ("(compose-activation not b1)", (True, 0.0, False), "(behavior #f (rt-vector 1 10))"),
    (
        "(compose-motor-vector (lambda (m) (* 2 m)) b2)",
        (False, 0.5, False),
        "(behavior 0.5 (rt-vector 4 40))",
    ),
    (
        "(compose-activation (lambda (a) (* a 2)) b2)",
        (False, 0.5, False),
        "(behavior 1.0 (rt-vector 2 20))",
    ),
    # arbitration of arbitration
    (
        "(behavior-or (inhibit b1 a3) (behavior-max b2 b3))",
        (True, 0.5, True),
        "(behavior #t (rt-vector 3 30))",
    ),
    (
        "(behavior-+ (behavior-or b1 b3) b2)",
        (False, 1.0, True),
        "(behavior 2.0 (rt-vector 5.0 50.0))",
    ),
]


@pytest.mark.parametrize(("expr", "inputs", "expected"), CASES)
def test_operator(expr, inputs, expected):
    rt = run(expr, *inputs)
    assert repr(rt.value("r")) == expected


@pytest.mark.parametrize(
    "expr",
    [
        "(behavior-or b1 b2 b3)",
        "(behavior-max b1 b2 b3)",
        "(behavior-+ b1 b2 b3)",
        "(behavior-+ 2 b1 b2 b3)",
        "(weighted-sum b1 b2 b3)",
        "(behavior-average b1 b2 b3)",
        "(behavior-average a2 b1 b2 b3)",
        "(suppress b1 b2)",
        "(inhibit b2 a1)",
    ],
)
def test_no_python_call_per_cycle(expr):
    # every operator is inlined: no __f (a called function) in the lines of r
    lines = run(expr).generated_source("r")
    assert lines.strip() and "__f" not in lines and "__vmap" not in lines


def test_constant_behaviors_fold():
    rt = run("(behavior-or (behavior #f 1) (behavior 0 2) (behavior 0.5 3) (behavior #t 4))")
    assert repr(rt.value("r")) == "(behavior #t 3)"
    assert " if " not in rt.generated_source("r")  # chosen when linking


@pytest.mark.parametrize(
    ("motors", "inputs", "expected"),
    [
        ("1.5 -1.0", (True, 0.0, False), 1.5),
        ("1.5 -1.0", (False, 0.0, False), -1.0),
        ("'left 'right", (True, 0.0, False), "left"),
        ("'left 'right", (False, 0.0, False), "right"),
    ],
)
def test_scalar_and_symbol_motors_under_priority(motors, inputs, expected):
    m1, m2 = motors.split()
    rt = run(f"(motor-vector (behavior-or (behavior a1 {m1}) (behavior a3 {m2})))", *inputs)
    v = rt.value("r")
    assert (v.name if hasattr(v, "name") else v) == expected


def test_vector_motors():
    prelude = PRELUDE + "(define-input v (vector 0.0 0.0 0.0))"
    rt = run(
        "(behavior-+ (behavior a1 v) (behavior a2 (vector 1 2 3)))", True, 2.0, prelude=prelude
    )
    rt.set_input("v", [10.0, 20.0, 30.0])
    rt.step()
    value = rt.value("r")
    assert value["activation-level"] == 3.0
    assert np.array_equal(value["motor-vector"], [12.0, 24.0, 36.0])
    rt.eval("(define-signal p (behavior-or (behavior a3 v) (behavior #t (vector 1 2 3))))")
    rt.step()
    assert np.array_equal(rt.value("p")["motor-vector"], [1, 2, 3])


@pytest.mark.parametrize(
    ("expr", "message"),
    [
        (
            "(behavior-or b1 (behavior #t 5))",
            "behavior-or: the motor vectors do not agree: b1's is an rt-vector, argument 2's is a scalar",
        ),
        (
            "(behavior-max b1 (behavior #t (xy-vector 1 2)))",
            "behavior-max: the motor vectors do not agree: b1's is an rt-vector, argument 2's is an xy-vector",
        ),
        (
            "(behavior-or (behavior #t (vector 1 2)) (behavior #t (vector 1 2 3)))",
            "behavior-or: the motor vectors do not agree: argument 1's is a vector of 2, argument 2's is a vector of 3",
        ),
        (
            "(behavior-or (behavior #t 'go) (behavior #t 1))",
            "behavior-or: the motor vectors do not agree: argument 1's is a symbol, argument 2's is a scalar",
        ),
        (
            "(behavior-+ 2 b2 (behavior #t 5))",
            "behavior-+: the motor vectors do not agree: b2's is an rt-vector, argument 3's is a scalar",
        ),
        (
            "(behavior-average b1 b2 (behavior #t (vector 1 2)))",
            "b1's is an rt-vector, argument 3's is a vector of 2",
        ),
        (
            "(behavior-or b1 (rt-vector 1 2))",
            "behavior-or: argument 2 is an rt-vector, not a behavior",
        ),
        ("(behavior-or b1 7)", "behavior-or: argument 2 is 7, not a behavior"),
    ],
)
def test_motor_clash_is_a_link_error_naming_the_behaviors(expr, message):
    rt = run("(behavior-or b1 b2)")
    with pytest.raises(LinkError) as e:
        rt.eval(f"\n(define-signal r {expr})")
    assert message in str(e.value)
    assert "<eval>:2:1" in str(e.value)
    rt.step()  # rejected: the previous r runs on
    assert repr(rt.value("r")) == "(behavior #f (rt-vector 2 20))"


def test_clash_found_when_a_behavior_is_redefined():
    rt = run("(behavior-or b1 b2)")
    with pytest.raises(LinkError, match="b1's is a scalar, b2's is an rt-vector"):
        rt.eval("(define-signal b1 (behavior a1 5))")
    rt.step()
    assert repr(rt.value("b1")) == "(behavior #f (rt-vector 1 10))"


def test_redefinition_of_an_argument_takes_effect_next_cycle():
    rt = run("(behavior-or b1 b2 b3)", False, 0.0, False)
    assert repr(rt.value("r")) == "(behavior #f (rt-vector 3 30))"
    rt.eval("(define-signal b1 (behavior (not a1) (rt-vector 9 90)))")
    rt.step()
    assert repr(rt.value("r")) == "(behavior #t (rt-vector 9 90))"
    rt.eval("(define-signal b1 (behavior 0.75 (rt-vector 8 80)))")  # binary -> graded
    rt.step()
    assert repr(rt.value("r")) == "(behavior #t (rt-vector 8 80))"
    rt.eval("(define-signal b1 (behavior 0 (rt-vector 8 80)))")
    rt.step()
    assert repr(rt.value("r")) == "(behavior #f (rt-vector 3 30))"


def test_accessors_and_predicate_on_an_arbitration():
    rt = run("(behavior-or b1 b2)", False, 0.5, False)
    rt.eval(
        "(define-signal act (activation-level r)) "
        "(define-signal rot (rt-vector-rotation (motor-vector r)))"
    )
    rt.step()
    assert rt.value("act") is True and rt.value("rot") == 2


@pytest.mark.parametrize(
    ("expr", "message"),
    [
        ("(inhibit b1)", "inhibit"),
        ("(contribute! b1 b2 1)", "contribute!: expected an accumulator"),
    ],
)
def test_bad_calls(expr, message):
    rt = run("(behavior-or b1 b2)")
    with pytest.raises(Exception, match=message):
        rt.eval(expr)


@pytest.mark.parametrize(
    ("activation", "inputs", "expected"),
    [
        # graded activations from every kind of signal: inhibited to 0, counted as numbers
        ("(previous a2 0.0)", (True, 0.5, False), "(behavior 0 (rt-vector 2 20))"),
        ("(integrator a2)", (True, 0.5, False), "(behavior 0 (rt-vector 2 20))"),
        ("(vector-ref (vector a2 1.0) 0)", (True, 0.5, False), "(behavior 0 (rt-vector 2 20))"),
        ("(if a3 a2 1.0)", (True, 0.5, False), "(behavior 0 (rt-vector 2 20))"),
        ("(true-time a1)", (True, 0.5, False), "(behavior 0 (rt-vector 2 20))"),
        # binary ones: inhibited to #f
        ("(rising-edge a1)", (True, 0.5, False), "(behavior #f (rt-vector 2 20))"),
        ("(and a1 a3)", (True, 0.5, False), "(behavior #f (rt-vector 2 20))"),
    ],
)
def test_inhibit_keeps_the_kind_of_activation(activation, inputs, expected):
    rt = run(f"(inhibit (behavior {activation} (rt-vector 2 20)) a1)", *inputs)
    assert repr(rt.value("r")) == expected


@pytest.mark.parametrize(
    ("expr", "inputs", "expected"),
    [
        # an activation from a lifted call: its type is known only at run time
        (
            "(behavior-or (behavior (bool? a2) (rt-vector 1 10)) b3)",
            (False, 2.0, False),
            "(behavior #t (rt-vector 1 10))",
        ),
        (
            "(behavior-or (behavior (bool? a2) (rt-vector 1 10)) b3)",
            (False, 0.5, False),
            "(behavior #f (rt-vector 3 30))",
        ),
        (
            "(behavior-or (behavior (num a2) (rt-vector 1 10)) b3)",
            (False, 0.5, False),
            "(behavior #t (rt-vector 1 10))",
        ),
        (
            "(behavior-or (behavior (num a2) (rt-vector 1 10)) b3)",
            (False, -0.5, False),
            "(behavior #f (rt-vector 3 30))",
        ),
        (
            "(behavior-+ (behavior (bool? a2) (rt-vector 1 10)) b2)",
            (False, 2.0, False),
            "(behavior 3.0 (rt-vector 5.0 50.0))",
        ),
        (
            "(behavior-max (behavior (num a2) (rt-vector 1 10)) b1)",
            (True, 0.5, False),
            "(behavior #t (rt-vector 1 10))",
        ),
    ],
)
def test_activation_of_unknown_type(expr, inputs, expected):
    prelude = (
        PRELUDE
        + """
        (define bool? (lift (lambda (x) (> x 1))))
        (define num (lift (lambda (x) x)))"""
    )
    rt = run(expr, *inputs, prelude=prelude)
    assert repr(rt.value("r")) == expected


def test_a_clash_inside_an_argument_is_reported_as_itself():
    rt = run("(behavior-or b1 b2)")
    rt.eval(
        "(define-signal inner (behavior-or b1 b2)) (define-signal outer (behavior-max inner b3))"
    )
    with pytest.raises(
        LinkError,
        match="behavior-or: the motor vectors do not agree: b1's is a scalar, b2's is an rt-vector",
    ):
        rt.eval("(define-signal b1 (behavior a1 5))")

"""Motor-vector helpers of the behavior library: rt-vector arithmetic, xy->rt,
saturate, on scalar, numpy vector and group motor vectors."""

import math

import numpy as np
import pytest

from grl import Runtime


def value(text: str, name: str = "r", **inputs):
    rt = Runtime()
    rt.eval(text)
    for k, v in inputs.items():
        rt.set_input(k, v)
    rt.step()
    return rt.value(name)


@pytest.mark.parametrize(
    ("expr", "expected"),
    [
        ("(+ (rt-vector 1 2) (rt-vector 10 20))", "(rt-vector 11 22)"),
        ("(* 2 (rt-vector g 3))", "(rt-vector 1.0 6)"),
        ("(- (rt-vector g 1) (rt-vector 0.5 1))", "(rt-vector 0.0 0)"),
        ("(saturate (rt-vector 5 -500) (rt-vector 1 300))", "(rt-vector 1 -300)"),
        ("(saturate (rt-vector g -0.25) 0.4)", "(rt-vector 0.4 -0.25)"),
        ("(saturate (* g -10) 2)", -2),
        ("(saturate g 2)", 0.5),
    ],
)
def test_motor_arithmetic_and_saturation(expr, expected):
    v = value(f"(define-input g 0.5) (define-signal r {expr})")
    assert (repr(v) if hasattr(v, "scheme_repr") else v) == expected


def test_saturate_a_numpy_motor_vector():
    v = value(
        "(define-input v (vector 0.0 0.0 0.0)) (define-signal r (saturate (* 10 v) 1))",
        v=[0.5, -0.05, -3.0],
    )
    assert np.allclose(v, [1.0, -0.5, -1.0])


@pytest.mark.parametrize(
    ("x", "y", "gain", "rotation", "translation"),
    [
        (1.0, 0.0, 2.0, 0.0, 1.0),  # straight ahead
        (1.0, 1.0, 2.0, 2 * math.pi / 4, 1.0),  # ahead and to the left: turn left
        (1.0, -1.0, 1.0, -math.pi / 4, 1.0),  # to the right: turn right
        (-1.0, 0.0, 1.0, math.pi, 0.0),  # behind: turn, do not back up
        (0.0, 0.0, 1.0, 0.0, 0.0),  # at the goal
    ],
)
def test_xy_to_rt(x, y, gain, rotation, translation):
    v = value(
        f"(define-input gx 0.0) (define-input gy 0.0) "
        f"(define-signal r (xy->rt (xy-vector gx gy) {gain}))",
        gx=x,
        gy=y,
    )
    assert v["rotation"] == pytest.approx(rotation)
    assert v["translation"] == pytest.approx(translation)


def test_a_goal_behavior_with_helpers():
    # seek a goal, saturated, under an avoid behavior
    rt = Runtime()
    rt.eval("""
        (define-input goal-x 2.0)
        (define-input goal-y 0.0)
        (define-input front 3000.0)
        (define-signal seek
          (behavior #t (saturate (xy->rt (xy-vector goal-x goal-y) 1.0) (rt-vector 0.5 1.0))))
        (define-signal avoid (behavior (< front 300) (rt-vector 0.5 0.0)))
        (define-output base (motor-vector (behavior-or avoid seek)))
    """)
    rt.step()
    assert repr(rt.value("base")) == "(rt-vector 0.0 1.0)"
    rt.set_input("goal-y", 2.0)
    rt.step()
    assert repr(rt.value("base")) == "(rt-vector 0.5 1.0)"
    rt.set_input("front", 100.0)
    rt.step()
    assert repr(rt.value("base")) == "(rt-vector 0.5 0.0)"

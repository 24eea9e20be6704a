"""A host's float32 array or list of floats for a vector input, and a numpy scalar for
a number or boolean input, take a fast path (issue 28, "A host's inputs"); what the
program reads is what the general path gave: the same values, the same dtype or Python
type, a copy of its own, NaN refused."""

from __future__ import annotations

import numpy as np
import pytest

from grl import InputError, Runtime

PROGRAM = """
(define-input sonar (make-vector 4 3000.0))
(define-input flags (make-vector 2 #f))
(define-input heading 0.0)
(define-input count 0)
(define-input bumped #f)
(define-output near (vector-min sonar))
(define-output turned (* heading 2))
"""


@pytest.fixture
def rt():
    r = Runtime(dt=0.05)
    r.eval(PROGRAM)
    return r


def general(value, default):
    """What the general path of check_input makes of a vector for a number input."""
    v = np.asarray(value)
    return v.astype(np.result_type(v.dtype, default.dtype))


@pytest.mark.parametrize(
    "given",
    [
        np.array([1.5, 2.5, 300.25, 4.0], dtype=np.float32),
        np.array([1.5, 2.5, 300.25, 4.0], dtype=np.float16),
        [1.5, 2.5, 300.25, 4.0],
        (1.5, 2.5, 300.25, 4.0),
        [1.0, 2.0, 3.0, float("inf")],
        [1, 2, 3, 4],  # ints: the general path
        np.array([1, 2, 3, 4], dtype=np.int32),  # the general path
        [1.5, 2, 3.0, 4],  # mixed: the general path
    ],
)
def test_the_program_reads_what_the_general_path_gives(rt, given):
    rt.set_input("sonar", given)
    rt.step()
    got = rt.value("sonar")
    want = general(given, np.full(4, 3000.0))
    assert got.dtype == want.dtype and got.tolist() == want.tolist()
    assert rt.value("near") == min(want.tolist())


def test_the_program_keeps_its_own_copy(rt):
    readings = np.array([1.0, 2.0, 3.0, 4.0], dtype=np.float32)
    rt.set_input("sonar", readings)
    readings[0] = 99.0  # the host reuses its array
    rt.step()
    assert rt.value("sonar").tolist() == [1.0, 2.0, 3.0, 4.0]


@pytest.mark.parametrize(
    "given",
    [
        np.array([1.0, np.nan, 3.0, 4.0], dtype=np.float32),
        [1.0, float("nan"), 3.0, 4.0],
        (float("nan"), 1.0, 2.0, 3.0),
    ],
)
def test_nan_is_refused_on_the_fast_path_too(rt, given):
    with pytest.raises(InputError, match="NaN"):
        rt.set_input("sonar", given)


def test_what_the_fast_path_does_not_take_is_checked_as_before(rt):
    with pytest.raises(InputError, match="cannot mix booleans and numbers"):
        rt.set_input("sonar", [1.0, True, 3.0, 4.0])
    with pytest.raises(InputError, match="wants a vector of 4"):
        rt.set_input("sonar", [1.0, 2.0, 3.0])
    with pytest.raises(InputError, match="wants a vector of 4"):
        rt.set_input("sonar", np.zeros(5, dtype=np.float32))
    with pytest.raises(InputError):
        rt.set_input("flags", [1.0, 2.0])  # numbers for booleans


@pytest.mark.parametrize(
    "given",
    [
        np.float64(0.25),
        np.float32(0.1),  # not 0.1 in float64: the float32's own value
        np.float16(-3.5),
        np.float64("inf"),
        np.float64(-0.0),
    ],
)
@pytest.mark.parametrize("name", ["heading", "count"])
def test_a_numpy_scalar_is_the_python_float_the_general_path_gives(rt, given, name):
    # a pose read out of a simulator's state array: state[2, 0] is a numpy float64
    rt.set_input(name, given)
    rt.step()
    got = rt.value(name)
    want = given.item()  # the general path: a numpy scalar's .item()
    assert type(got) is float and str(got) == str(want)
    if name == "heading":
        assert rt.value("turned") == want * 2


def test_a_numpy_bool_is_a_python_bool(rt):
    rt.set_input("bumped", np.bool_(True))
    rt.step()
    assert rt.value("bumped") is True


def test_numpy_scalars_off_the_fast_path_are_checked_as_before(rt):
    with pytest.raises(InputError, match="NaN is not a reading"):
        rt.set_input("heading", np.float64("nan"))
    with pytest.raises(InputError, match="NaN is not a reading"):
        rt.set_input("heading", np.float32("nan"))
    with pytest.raises(InputError, match="wants a bool, got a number"):
        rt.set_input("bumped", np.float64(1.0))
    with pytest.raises(InputError, match="wants a number, got a bool"):
        rt.set_input("heading", np.bool_(False))
    with pytest.raises(InputError, match="wants a vector of 4, got a scalar"):
        rt.set_input("sonar", np.float64(1.0))

"""The host API's edges (issue 12): bad arguments, NaN inputs, motor faults, exits,
callbacks that raise, non-UTF-8 sources. Each is a clear error, never a stray
AttributeError from inside, and a failed cycle commits nothing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grl import MotorFault, ProgramExit, Runtime
from grl.errors import GrlError, GrlSyntaxError, InputError

PROGRAM = """
(define-input x 1.0)
(define-input v (make-vector 2 0.0))
(define-signal n (integrator 1 0.0))
(define-output base (rt-vector (/ 1.0 x) 100.0))
"""


def program() -> Runtime:
    rt = Runtime(dt=0.1)
    rt.eval(PROGRAM, "<prog>")
    return rt


@pytest.mark.parametrize(
    "dt, error, text",
    [
        (0, ValueError, "dt must be a finite number above zero, not 0"),
        (-1, ValueError, "dt must be a finite number above zero, not -1"),
        (math.nan, ValueError, "not nan"),
        (math.inf, ValueError, "not inf"),
        ("0.1", TypeError, "dt must be a number of seconds or hertz, not '0.1'"),
        (True, TypeError, "not True"),
        (None, TypeError, "not None"),
    ],
)
def test_a_bad_dt_is_refused_with_one_line(dt, error, text):
    with pytest.raises(error, match=text.replace("(", r"\(")) as e:
        Runtime(dt=dt)
    assert "\n" not in str(e.value)


@pytest.mark.parametrize(
    "call, error, text",
    [
        (lambda rt: rt.step(-1), ValueError, "step wants a number of cycles of at least 0, not -1"),
        (lambda rt: rt.step("3"), TypeError, "step wants a whole number of cycles, not '3'"),
        (lambda rt: rt.step(1.5), TypeError, "not 1.5"),
        (lambda rt: rt.run(cycles=-2), ValueError, "not -2"),
        (lambda rt: rt.run(cycles=1, hz=0), ValueError, "hz must be a finite number above zero"),
        (lambda rt: rt.run(cycles=1, hz=-5), ValueError, "not -5"),
        (lambda rt: rt.run(cycles=1, hz=math.nan), ValueError, "not nan"),
        (lambda rt: rt.eval(None), TypeError, "eval wants source text \\(a str\\), not NoneType"),
        (lambda rt: rt.eval(b"(+ 1 2)"), TypeError, "not bytes: decode the bytes first"),
    ],
)
def test_bad_host_calls_are_clear_errors(call, error, text):
    rt = program()
    with pytest.raises(error, match=text):
        call(rt)
    assert rt.cycle == 0


def test_step_zero_runs_nothing():
    rt = program()
    rt.step(0)
    assert rt.cycle == 0
    rt.step(np.int64(2))
    assert rt.cycle == 2


@pytest.mark.parametrize("value", [math.nan, np.float64("nan"), np.array(math.nan)])
def test_nan_is_refused_as_an_input(value):
    rt = program()
    with pytest.raises(InputError, match="input x: NaN is not a reading"):
        rt.set_input("x", value)
    rt.step()
    assert rt.value("base")["rotation"] == 1.0  # the default still stands


@pytest.mark.parametrize("as_array", [False, True])
def test_nan_in_a_vector_input_names_the_element(as_array):
    rt = program()
    value = [0.0, math.nan]
    with pytest.raises(InputError, match=r"input v: NaN is not a reading \(element 1\)"):
        rt.set_input("v", np.array(value) if as_array else value)
    rt.eval("(define-input long (make-vector 100 0.0))")
    long = np.zeros(100)
    long[70] = math.nan
    with pytest.raises(InputError, match=r"input long: NaN is not a reading \(element 70\)"):
        rt.set_input("long", long)


@pytest.mark.parametrize("as_array", [False, True])
def test_infinity_is_a_valid_reading(as_array):
    rt = program()
    rt.set_input("x", math.inf)
    value = [math.inf, -math.inf]  # (their sum is NaN: no NaN for all that)
    rt.set_input("v", np.array(value) if as_array else value)
    rt.step()
    assert rt.value("base")["rotation"] == 0.0


def test_a_zero_dimensional_array_is_a_scalar_input():
    rt = program()
    rt.set_input("x", np.array(4.0))
    rt.step()
    assert rt.value("base")["rotation"] == 0.25


def test_an_exact_number_given_to_a_float_input_becomes_a_float():
    rt = program()
    rt.set_input("x", 4)
    rt.step()
    assert type(rt.value("base")["rotation"]) is float
    with pytest.raises(InputError, match="an integer of 401 digits is too large for a float"):
        rt.set_input("x", 10**400)


def test_a_column_vector_is_described_as_given():
    rt = program()
    with pytest.raises(InputError, match="input v wants a vector of 2, got a 2×1 array"):
        rt.set_input("v", np.zeros((2, 1)))


def test_a_non_finite_motor_command_is_a_fault_and_commits_nothing():
    rt = program()
    rt.require_finite("base")
    rt.step()
    rt.set_input("x", 0.0)  # 1/0.0 is +inf: a full-speed turn nobody asked for
    with pytest.raises(
        MotorFault,
        match=r"cycle 1: the motor command base is not finite: "
        r"\(rt-vector \+inf.0 100.0\)",
    ) as e:
        rt.step()
    assert e.value.output == "base" and str(e.value.span).startswith("<prog>:5:")
    assert rt.cycle == 1 and rt.value("n") == 0.0  # cycle 1 was not committed
    assert rt.zero_value("base") == rt.value("base").__class__(
        "rt-vector", ("rotation", "translation"), (0.0, 0.0)
    )
    rt.set_input("x", 2.0)
    rt.step()
    assert rt.cycle == 2 and rt.value("n") == pytest.approx(0.1)


def test_without_require_finite_an_infinite_output_is_a_value():
    rt = program()
    rt.set_input("x", 0.0)
    rt.step()
    assert rt.value("base")["rotation"] == math.inf


def test_require_finite_survives_a_redefinition_and_checks_vectors():
    rt = Runtime()
    rt.eval("(define-input x 1.0)\n(define-output wheels (vector 1.0 x))")
    rt.require_finite("wheels")
    rt.eval("(define-output wheels (vector x (* x 2)))")
    rt.set_input("x", -math.inf)
    with pytest.raises(MotorFault, match="wheels is not finite"):
        rt.step()
    assert rt.zero_value("wheels").tolist() == [0.0, 0.0]


def test_require_finite_and_zero_value_want_outputs():
    rt = program()
    with pytest.raises(GrlError, match="n is not an output of this program"):
        rt.require_finite("n")
    with pytest.raises(GrlError, match="nope is not an output of this program"):
        rt.zero_value("nope")


def test_exit_in_a_transaction_is_a_program_exit_and_keeps_nothing():
    rt = program()
    with pytest.raises(ProgramExit, match="exited with status 3") as e:
        rt.eval("(define-signal n 42)\n(exit 3)")
    assert e.value.status == 3 and not e.value.emergency
    rt.step()
    assert rt.value("n") == 0.0  # the transaction was rolled back
    with pytest.raises(ProgramExit) as e:
        rt.eval("(emergency-exit #f)")
    assert e.value.status == 1 and e.value.emergency


def test_exit_from_a_lifted_procedure_during_a_cycle():
    rt = Runtime()
    rt.eval(
        "(define-input x 0)\n(define (f v) (if (> v 0) (exit 7) v))\n(define-signal y ((lift f) x))"
    )
    rt.step()
    rt.set_input("x", 1)
    with pytest.raises(ProgramExit) as e:
        rt.step()
    assert e.value.status == 7 and rt.cycle == 1


def test_a_non_utf8_source_is_one_located_error(tmp_path):
    path = tmp_path / "bad.grl"
    path.write_bytes(b'(define-signal a 1)\n(display "\xe9")\n')
    rt = Runtime()
    with pytest.raises(GrlSyntaxError) as e:
        rt.load(str(path))
    assert e.value.span.line == 2 and e.value.span.col == 11
    assert "is not UTF-8 text: byte 0xe9 at offset 30 cannot be decoded" in str(e.value)
    assert "a" not in rt.names()


def test_include_of_a_non_utf8_file_is_located(tmp_path):
    (tmp_path / "bin.grl").write_bytes(b"\xff\xfe(define-signal a 1)")
    (tmp_path / "main.grl").write_text('\n(include "bin.grl")\n')
    with pytest.raises(GrlSyntaxError, match=r"bin.grl:1:1: syntax error: .*byte 0xff at offset 0"):
        Runtime().load(str(tmp_path / "main.grl"))


def test_tracing_an_unknown_name_suggests_the_close_one():
    rt = Runtime()
    rt.eval("(define-signal front 1)\n(define-signal back 2)")
    with pytest.raises(
        GrlError,
        match=r"cannot trace frnt: no signal has that name "
        r"\(did you mean front\?\)",
    ):
        rt.trace(["frnt"])
    with pytest.raises(GrlError, match=r"^error: no signal named zzz$"):
        rt.value("zzz")

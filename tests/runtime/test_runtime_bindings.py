"""Issue 12: an input the host feeds, or an output it reads, keeps its type and shape
across redefinitions unless the host accepts the change (`Runtime.allow_change`); the
refused transaction is rolled back and the old program runs on. Every consumer inside
the program is re-checked when it relinks, as for any signal."""

from __future__ import annotations

import numpy as np
import pytest

from grl import Runtime
from grl.errors import GrlError, InputError, LinkError
from grl.sim import Simulation, load_world

PROGRAM = """
(define-input pose-x 0.0)
(define-input sonar (make-vector 4 3000.0))
(define-signal near (< (vector-min sonar) 500))
(define-output base (rt-vector (if near 0.8 0.0) 300.0))
(define-signal x2 (* 2 pose-x))
"""


def fed(how: str) -> Runtime:
    rt = Runtime()
    rt.eval(PROGRAM)
    if how == "set_input":
        rt.set_input("pose-x", 1.5)
    else:
        rt.on_input("pose-x", lambda: 1.5)
    rt.step()
    return rt


@pytest.mark.parametrize("how", ["set_input", "on_input"])
@pytest.mark.parametrize(
    ("text", "words"),
    [
        (
            "(define-input pose-x (make-vector 3 0.0))",
            "makes it a vector of 3 numbers instead of a number",
        ),
        (
            "(define-input pose-x #f)\n(define-signal x2 (if pose-x 1 2))",
            "makes it a boolean instead of a number",
        ),
        ("(define-signal pose-x 2.0)", "makes it a signal, not an input"),
    ],
)
def test_a_fed_input_that_would_change_is_refused_and_the_old_program_runs(how, text, words):
    rt = fed(how)
    with pytest.raises(LinkError) as e:
        rt.eval("\n(define-signal extra 1)\n" + text)
    msg = e.value.sentence()
    assert msg.startswith("pose-x is an input that the host feeds (set_input, on_input)")
    assert words in msg and 'Runtime.allow_change("pose-x")' in msg
    assert e.value.span.line == 3
    assert "extra" not in rt.table.cells  # the whole transaction is rolled back
    rt.step()
    assert rt.value("x2") == 3.0 and rt.cycle == 2


def test_an_unfed_input_may_change_and_its_consumers_are_rechecked():
    rt = Runtime()
    rt.eval(PROGRAM)
    rt.step()
    with pytest.raises(LinkError, match=r"\*: type clash: pose-x is a bool"):
        rt.eval("(define-input pose-x #f)")  # x2 multiplies it: refused as for signals
    rt.eval("(define-input pose-x 2)")  # still a number: nothing to accept
    rt.eval("(define-input sonar (make-vector 8 3000.0))")
    rt.step()
    assert (rt.value("x2"), rt.value("near")) == (4, False)


def test_a_fed_input_may_change_its_value_but_not_its_kind():
    rt = fed("set_input")
    rt.eval("(define-input pose-x 7.0)")  # same type and shape: accepted
    rt.step()
    assert rt.value("x2") == 3.0  # the host's value still counts


def test_allow_change_accepts_the_change_for_one_transaction():
    rt = fed("set_input")
    rt.allow_change("pose-x")
    with pytest.raises(LinkError, match=r"\*: vectors"):  # the consumer is re-checked
        rt.eval(
            "(define-input pose-x (make-vector 3 0.0))\n(define-signal x2 (* pose-x (vector 1 2)))"
        )
    with pytest.raises(LinkError, match="allow_change"):  # that transaction used it up
        rt.eval("(define-input pose-x (make-vector 3 0.0))")
    rt.allow_change("pose-x")
    rt.eval("(define-input pose-x (make-vector 3 0.0))")
    rt.step()
    assert rt.value("x2").tolist() == [0.0, 0.0, 0.0]  # the old value no longer fits
    with pytest.raises(InputError):
        rt.set_input("pose-x", 1.5)
    rt.set_input("pose-x", [1.0, 2.0, 3.0])
    with pytest.raises(LinkError, match="instead of a vector of 3 numbers"):
        rt.eval("(define-input pose-x 0.0)")  # fed again: its new shape holds


def test_an_output_the_host_reads_keeps_its_group_type():
    rt = Runtime()
    rt.eval(PROGRAM)
    seen = []
    rt.on_output("base", seen.append)
    rt.step()
    with pytest.raises(LinkError) as e:
        rt.eval("(define-output base (xy-vector 1.0 2.0))")
    assert (
        "base is an output that the host reads (on_output, require_finite): the new "
        "definition makes it an xy-vector instead of an rt-vector" in e.value.sentence()
    )
    with pytest.raises(LinkError, match="makes it a number instead of an rt-vector"):
        rt.eval("(define-output base 0.0)")
    rt.eval("(define-output base (rt-vector 0.1 (* 2 pose-x)))")  # same type: fine
    rt.step()
    assert seen[-1]["rotation"] == 0.1
    rt.allow_change("base")
    rt.eval("(define-output base 0.0)")
    rt.step()
    assert seen[-1] == 0.0


def test_the_simulator_refuses_a_pose_input_that_changes_shape_while_it_runs():
    rt = Runtime(dt=0.05)
    rt.eval(
        "(define-input pose-x 0.0)\n(define-input sonar (make-vector 16 3000.0))\n"
        "(define-output base (rt-vector 0.0 (if (< pose-x 2000) 200.0 0.0)))"
    )
    sim = Simulation(rt, load_world("arena"))
    sim.run(cycles=3)
    with pytest.raises(LinkError, match="pose-x is an input that the host feeds"):
        rt.eval("(define-input pose-x (make-vector 3 0.0))")
    sim.run(cycles=3)  # runs on, no TypeError in the simulator
    assert rt.cycle == 6


def test_allow_change_of_an_unknown_name_is_an_error():
    rt = Runtime()
    rt.eval(PROGRAM)
    with pytest.raises(GrlError, match="allow_change: pose-y is not defined.*pose-x"):
        rt.allow_change("pose-y")


def test_an_input_read_as_a_numpy_vector_keeps_working_after_an_accepted_change():
    rt = Runtime()
    rt.eval(PROGRAM)
    rt.on_input("sonar", lambda: np.full(4, 100.0))
    rt.step()
    assert rt.value("near") is True
    rt.allow_change("sonar")
    rt.eval("(define-input sonar (make-vector 2 3000.0))")
    with pytest.raises(InputError, match="sonar wants a vector of 2, got a vector of 4"):
        rt.step()  # the host still sends 4 readings: its own to fix

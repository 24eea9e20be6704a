"""SPEC §6, §7, §10: the host interface: inputs, outputs, a failing cycle, run."""

from __future__ import annotations

import numpy as np
import pytest

from grl import Runtime
from grl.errors import CallbackError, GrlError, InputError, RunError

PROGRAM = """
(define-input sonar (make-vector 16 3000.0))
(define-input speed 0.0)
(define-input bumped #f)
(define-signal front (vector-min (vector-region-circular sonar 15 3)))
(define-signal v speed)
(define-signal hit bumped)
(define-signal odo (integrator speed 0.0))
"""


def program() -> Runtime:
    rt = Runtime()
    rt.eval(PROGRAM)
    return rt


def test_inputs_start_at_their_default():
    rt = program()
    rt.step()
    assert (rt.value("front"), rt.value("v"), rt.value("hit")) == (3000.0, 0.0, False)


def test_set_input_with_the_right_shape_is_used_from_the_next_cycle():
    rt = program()
    readings = np.full(16, 3000.0)
    readings[0] = 250.0
    rt.set_input("sonar", readings)
    rt.set_input("speed", 2.0)
    rt.set_input("bumped", True)
    rt.step(2)
    assert (rt.value("front"), rt.value("v"), rt.value("hit")) == (250.0, 2.0, True)
    assert rt.value("odo") == 0.02


def test_a_list_is_accepted_for_a_vector_input_and_the_host_array_is_copied():
    rt = program()
    readings = np.full(16, 3000.0)
    rt.set_input("sonar", readings)
    readings[15] = 1.0  # the host reuses its buffer: the program has its own copy
    rt.step()
    assert rt.value("front") == 3000.0
    rt.set_input("sonar", [400.0] * 16)
    rt.step()
    assert rt.value("front") == 400.0


@pytest.mark.parametrize(
    ("name", "value", "words"),
    [
        ("sonar", np.zeros(8), ["sonar", "16", "8"]),
        ("sonar", 5.0, ["sonar", "vector of 16", "scalar"]),
        ("speed", True, ["speed", "number", "bool"]),
        ("speed", [1.0, 2.0], ["speed", "scalar", "vector of 2"]),
        ("bumped", 1.0, ["bumped", "bool", "number"]),
        ("nosuch", 1.0, ["nosuch", "not an input"]),
    ],
)
def test_an_input_of_the_wrong_shape_or_type_is_refused_and_no_cycle_runs(name, value, words):
    rt = program()
    rt.set_input("speed", 3.0)
    rt.step()
    with pytest.raises(InputError) as e:
        rt.set_input(name, value)
    for w in words:
        assert w in e.value.sentence()
    assert rt.cycle == 1  # nothing ran
    rt.step()
    assert (rt.value("front"), rt.value("v"), rt.value("hit")) == (3000.0, 3.0, False)


def test_an_input_keeps_its_host_value_across_a_redefinition_of_other_signals():
    rt = program()
    rt.set_input("speed", 4.0)
    rt.step()
    rt.eval("(define-signal fast? (> speed 3))\n(define-signal front 0)")
    rt.step()
    assert (rt.value("v"), rt.value("fast?")) == (4.0, True)


def test_an_input_redefined_with_another_shape_drops_the_host_value():
    rt = program()
    rt.set_input("speed", 4.0)
    rt.allow_change("speed")  # the host feeds speed: it accepts the new shape first
    rt.eval("(define-input speed (vector 0.0 0.0))\n(define-signal odo (vector-ref speed 0))")
    rt.step()
    assert rt.value("v").tolist() == [0.0, 0.0]


def test_outputs_reach_the_host_every_cycle():
    rt = Runtime()
    rt.eval("(define-output motor (* 10 cycle))")
    seen = []
    rt.on_output("motor", seen.append)
    rt.step(3)
    assert seen == [0, 10, 20]
    with pytest.raises(GrlError, match="not an output"):
        rt.on_output("nothing", print)


def failing_program() -> Runtime:
    def boom(x):
        if x >= 7:
            raise ValueError("the sensor exploded")
        return x

    rt = Runtime()
    rt.define("boom", boom)
    rt.eval(
        """
(define-signal i (integrator 1 0.0))
(define-signal c (previous cycle -1))
(define-signal b
  ((lift boom) cycle))
""",
        "robot.grl",
    )
    return rt


def test_a_cycle_that_raises_is_a_run_error_naming_the_signal_and_its_definition():
    rt = failing_program()
    t = rt.trace(["i", "b"])
    rt.step(7)  # cycles 0..6
    with pytest.raises(RunError) as e:
        rt.step()
    assert "cycle 7" in e.value.sentence()
    assert "b" in e.value.sentence().split("computing ")[1].split()[0]
    assert "the sensor exploded" in e.value.sentence()
    assert (e.value.span.source, e.value.span.line, e.value.span.col) == ("robot.grl", 4, 1)
    assert "robot.grl:4:1" in e.value.format()
    # nothing of cycle 7 is committed
    assert rt.cycle == 7
    assert rt.time == pytest.approx(0.06)
    assert rt.value("i") == 0.06 and rt.value("b") == 6 and rt.value("c") == 5
    assert len(t.rows) == 7


def test_a_failed_cycle_is_run_again_by_the_next_step():
    rt = failing_program()
    rt.step(7)
    for _ in range(2):
        with pytest.raises(RunError):
            rt.step()
    assert rt.cycle == 7 and rt.value("i") == 0.06
    rt.eval("(define-signal b\n  (+ cycle 100))")
    rt.step()
    assert (rt.cycle, rt.value("b"), rt.value("i"), rt.value("c")) == (8, 107, 0.07, 6)


def test_a_scheme_error_in_a_lifted_procedure_is_a_run_error():
    rt = Runtime()
    rt.eval("\n(define (f x) (car x))\n(define-signal y ((lift f) cycle))", "p.grl")
    with pytest.raises(RunError, match="car") as e:
        rt.step()
    assert e.value.span.line == 3
    assert rt.cycle == 0


def test_run_in_simulated_time():
    rt = Runtime(dt=0.5)
    rt.eval("(define-signal i (integrator 1 0.0))")
    stats = rt.run(cycles=4)
    assert stats["cycles"] == 4 and rt.cycle == 4
    assert rt.value("i") == 1.5 and rt.time == 1.5


def test_run_until():
    rt = Runtime()
    rt.eval("(define-signal c cycle)")
    rt.run(until=lambda r: r.cycle == 5)
    assert rt.value("c") == 4


def test_run_in_real_time_at_a_rate():
    rt = Runtime()
    rt.eval("(define-signal t time)\n(define-signal d dt)")
    tr = rt.trace(["t"])
    stats = rt.run(cycles=10, hz=200)
    assert stats["cycles"] == 10
    times = tr.column("t")
    assert times[0] == pytest.approx(0.0, abs=0.004)
    assert times == sorted(times)
    assert 0.035 <= times[-1] < 0.5  # nine periods of 5 ms, measured
    assert rt.value("d") > 0


def test_run_needs_cycles_or_until():
    with pytest.raises(GrlError):
        Runtime().run()


@pytest.mark.parametrize(
    ("value", "words"),
    [
        ([True] * 15 + [1.0], ["sonar", "mix booleans and numbers"]),
        (["near"] * 16, ["sonar", "numbers or booleans"]),
        ([[1.0] * 16], ["sonar", "vector of 16"]),
    ],
)
def test_a_vector_input_of_the_wrong_element_type_is_refused(value, words):
    rt = program()
    with pytest.raises(InputError) as e:
        rt.set_input("sonar", value)
    for w in words:
        assert w in e.value.sentence()


def test_a_symbol_input_accepts_a_string_naming_the_symbol():
    from grl.reader.datum import Symbol

    rt = Runtime()
    rt.eval("(define-input mode 'idle)\n(define-signal fast? (eq? mode 'fast))")
    rt.set_input("mode", "fast")
    rt.step()
    assert rt.value("fast?") is True
    rt.set_input("mode", Symbol.intern("idle"))
    rt.step()
    assert rt.value("fast?") is False


def test_an_output_callback_that_raises_does_not_half_commit_a_cycle():
    rt = Runtime()
    rt.eval("(define-output o cycle)\n(define-signal i (integrator 1 0.0))")

    def fail(v):
        if v == 1:
            raise RuntimeError("host trouble")

    rt.on_output("o", fail)
    rt.step()
    with pytest.raises(
        CallbackError,
        match=r"callback .*fail of o raised RuntimeError: "
        r"host trouble \(the cycle is committed\)",
    ) as err:
        rt.step()
    assert err.value.output == "o" and isinstance(err.value.__cause__, RuntimeError)
    assert rt.cycle == 2  # cycle 1 ran and was committed before the host saw it
    rt.step()
    assert (rt.value("o"), rt.value("i")) == (2, 0.02)


def test_a_vector_the_host_reads_is_its_own_copy():
    rt = Runtime()
    rt.eval("(define-signal v (vector cycle 0))\n(define-signal p (previous v (vector 0 0)))")
    rt.step()
    rt.value("v")[1] = 99  # must not reach the state that previous will expose
    rt.value("p")[0] = 99
    rt.step()
    assert rt.value("p").tolist() == [0, 0]


def test_unknown_names_are_errors():
    rt = program()
    with pytest.raises(GrlError, match="no signal named nope"):
        rt.value("nope")
    with pytest.raises(GrlError, match="nope"):
        rt.trace(["front", "nope"])
    with pytest.raises(GrlError, match="no cycle has run"):
        rt.value("front")

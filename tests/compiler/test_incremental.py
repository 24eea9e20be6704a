"""Incremental redefinition (grl/compiler/incremental.py): a redefinition in a running
Runtime gives, cycle by cycle, exactly what the full relink gives, whether it took the
incremental path or fell back to the full one."""

from __future__ import annotations

import math

import numpy as np
import pytest
from redefining import Taken, full_only, made_incrementally

import grl.compiler.assemble as assemble
from grl import Runtime
from grl.errors import CycleError, GrlError, LinkError, RunError


@pytest.fixture
def chunks(monkeypatch, taken):
    """Small chunks, so that even a short program is several chunk functions (and its
    elements' code several groups); and a count of the redefinitions that took the
    incremental path."""
    monkeypatch.setattr(assemble, "CHUNK", 3)
    monkeypatch.setattr(assemble, "ECHUNK", 12)
    return taken


def same(x, y) -> bool:
    if hasattr(x, "values") and hasattr(x, "fields"):  # a group's value
        return type(x) is type(y) and x.fields == y.fields and same(x.values, y.values)
    if isinstance(x, tuple):
        return isinstance(y, tuple) and len(x) == len(y) and all(map(same, x, y))
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        floats = getattr(getattr(x, "dtype", None), "kind", "") == "f"
        return type(x) is type(y) and x.dtype == y.dtype and np.array_equal(x, y, floats)
    if isinstance(x, float) and isinstance(y, float) and math.isnan(x):
        return math.isnan(y)
    return type(x) is type(y) and x == y


def run(
    program: str, steps: list, inputs: dict | None = None, plans: tuple = ()
) -> tuple[list, Runtime]:
    """Load `program`, then for each step: an eval text (a redefinition) or a number
    of cycles; every named signal's value after each cycle (and the state and running
    flag of each of `plans`)."""
    rt = Runtime()
    rt.eval(program)
    for name, v in (inputs or {}).items():
        rt.set_input(name, v)
    rows = []
    for s in steps:
        if isinstance(s, str):
            try:
                rt.eval(s)
            except GrlError as e:  # refused: the same error either way
                rows.append({"refused": e.format()})
            continue
        for _ in range(s):
            rt.step()
            rows.append({n: rt.value(n) for n in rt.names()})
            for p in plans:
                rows[-1][f"{p} state"] = rt.plan_state(p)
                rows[-1][f"{p} running"] = rt.running(p)
    return rows, rt


def assert_same_rows(a: list, b: list) -> None:
    assert len(a) == len(b)
    for cycle, (x, y) in enumerate(zip(a, b)):
        assert x.keys() == y.keys(), cycle
        for name in x:
            assert same(x[name], y[name]), (cycle, name, x[name], y[name])


def against_full(monkeypatch, program: str, steps: list, inputs=None, plans=()) -> Runtime:
    """The run with the incremental path against the same run with full relinks only."""
    got, rt = run(program, steps, inputs, plans)
    with monkeypatch.context() as m:
        full_only(m)
        want, full = run(program, steps, inputs, plans)
    assert_same_rows(got, want)
    assert rt.size() == full.size()
    assert [d[:5] for d in rt.definitions()] == [d[:5] for d in full.definitions()]
    assert all(same(a.default, b.default) for a, b in zip(rt.definitions(), full.definitions()))
    return rt


CHAIN = """
(define-input speed 0.5)
(define-input turn 0.25)
(define-signal a (+ speed 1.0))
(define-signal b (* a 2.0))
(define-signal c (min a b turn))
(define-signal d (if (< c 0.5) a b))
(define-signal e (- d c))
(define-signal f (clamp e -1.0 1.0))
(define-signal p (previous f 0.0))
(define-signal i (integrator e 0.0))
(define-signal g (+ p i f))
(define-output out (* g 0.5))
"""


def test_a_redefinition_of_the_same_type_is_incremental_and_gives_what_a_fresh_program_gives(
    chunks,
):
    redefined = "(define-signal d (if (>= c 0.25) (* b 3.0) (- a 1.0)))"
    rows, rt = run(CHAIN, [2, redefined, 3], {"speed": 0.75})
    assert chunks["incremental"] == 1
    assert rt.value("d") == 2 * 1.75 * 3.0
    fresh = Runtime()
    fresh.eval(CHAIN + redefined)
    fresh.set_input("speed", 0.75)
    fresh.step(5)  # no state reads d: every value but the state's is the fresh one's
    for name in ("a", "b", "c", "d", "e", "f", "out"):
        if name != "out":
            assert same(rt.value(name), fresh.value(name)), name
    assert "* 3.0)" in rt.generated_source("d")
    assert rt.generated_source().startswith("def __grl_step(")


def test_redefinitions_against_the_full_relink_cycle_by_cycle(monkeypatch, chunks):
    steps = [
        2,
        "(define-signal d (if (> c 0.25) (* b 3.0) (- a 1.0)))",
        2,
        "(define-signal a (- speed 2.0))\n(define-signal c (max a turn))",  # two at once
        2,
        "(define-signal b (* a a))",
        1,
        "(define-signal e (+ d 1.5))",
        3,
    ]
    against_full(monkeypatch, CHAIN, steps, {"speed": 0.75})
    assert chunks["incremental"] >= 4


@pytest.mark.parametrize(
    "redefinition",
    [
        "(define-signal d (< c 0.5))",  # a number becomes a boolean
        "(define-signal d (vector c c))",  # a scalar becomes a vector
        "(define-signal d (previous c 0.0))",  # a new state element
        "(define-signal p (+ f 1.0))",  # a state element goes
        "(define-signal d (+ g 1.0))",  # reads what is computed after it
        "(define-signal z (+ a 1.0))",  # a new definition
        "(define-signal d 5.0)",  # a constant
        "(define-signal d a)",  # another signal under this name
        "(define-output d (+ a 1.0))",  # another role
    ],
)
def test_what_the_incremental_path_cannot_do_falls_back_to_the_full_relink(
    monkeypatch, chunks, redefinition
):
    against_full(monkeypatch, CHAIN, [3, redefinition, 3], {"speed": 0.75})


def test_state_elements_keep_their_values_across_an_incremental_redefinition(monkeypatch, chunks):
    steps = [5, "(define-signal c (min a turn))", 1, "(define-signal f (clamp e -0.5 0.5))", 4]
    rt = against_full(monkeypatch, CHAIN, steps)
    assert chunks["incremental"] >= 2
    assert rt.value("i") != 0.0 and rt.value("p") != 0.0


@pytest.mark.parametrize(
    ("bad", "error"),
    [
        ("(define-signal d (+ nowhere 1.0))", GrlError),
        ("(define-signal d (+ d 1.0))", CycleError),
        ("(define-signal d (+ a (vector 1.0 2.0 3.0)))", LinkError),
    ],
)
def test_a_refused_redefinition_leaves_the_old_code_running(chunks, bad, error):
    rt = Runtime()
    rt.eval(CHAIN)
    rt.step(2)
    source, values = rt.generated_source(), {n: rt.value(n) for n in rt.names()}
    generation = rt.generation
    with pytest.raises(error):
        rt.eval(bad)
    assert rt.generated_source() == source and rt.generation == generation
    rt.step()
    fresh = Runtime()
    fresh.eval(CHAIN)
    fresh.step(3)
    for name in values:
        assert same(rt.value(name), fresh.value(name)), name
    rt.eval("(define-signal d (* b 0.5))")  # and the next redefinition still works
    rt.step()
    assert rt.value("d") == rt.value("b") * 0.5


def test_a_cycle_that_fails_in_a_redefined_signal_is_located_at_its_new_definition(chunks):
    rt = Runtime()
    rt.eval("(define-input k 0)\n(define-input v (vector 1.0 2.0))\n" + CHAIN)
    rt.step()
    rt.eval("\n\n(define-signal d (+ a (vector-ref v k)))", "<redefined>")
    assert chunks["incremental"] == 1
    rt.step()
    assert rt.value("d") == 1.5 + 1.0
    rt.set_input("k", 5)
    with pytest.raises(RunError) as e:
        rt.step()
    span = e.value.span
    assert (span.source, span.line) == ("<redefined>", 3)
    assert "computing" in str(e.value)


def test_a_signal_shared_through_a_scheme_value(monkeypatch, chunks):
    program = CHAIN + "(define half (* a 0.5))\n(define-signal h1 (+ half 1.0))\n"
    program += "(define-signal h2 (- half 1.0))\n"
    steps = [2, "(define-signal h1 (* half 3.0))", 2, "(define-signal h2 (+ half b))", 2]
    against_full(monkeypatch, program, steps)


def test_a_value_of_a_refused_transaction_used_later(monkeypatch, chunks):
    def scenario() -> list:
        rt = Runtime()
        rt.eval(CHAIN)
        rt.step()
        with pytest.raises(GrlError):
            rt.eval("(define later (* b 4.0))\n(define-signal d (+ later nowhere))")
        rt.eval("(define-signal e (+ later 1.0))")
        rt.step(2)
        return [{n: rt.value(n) for n in rt.names()}]

    got = scenario()
    with monkeypatch.context() as m:
        full_only(m)
        want = scenario()
    assert_same_rows(got, want)


PLANS = """
(define-input range 100.0)
(define-signal near (< range 50.0))
(define-signal speed (if near 0.1 0.5))
(define-register n 0)
(define-action (drive (v 0.0)) (* v 2.0))
(define-plan (go)
  (while #t
    (drive speed)
    (sleep 20)
    (set! n (+ n 1))))
(define-signal avoid (behavior near (rt-vector 0.0 1.0)))
(define-signal cruise (behavior #t (rt-vector speed 0.0)))
(define-output motor (motor-vector (behavior-or avoid cruise)))
(start (go))
"""


def test_plans_actions_and_arbitration_against_the_full_relink(monkeypatch, chunks):
    steps = [
        5,
        "(define-signal speed (if near 0.2 0.7))",
        5,
        "(define-signal near (< range 80.0))",
        5,
    ]
    against_full(monkeypatch, PLANS, steps, {"range": 60.0})


BEHAVIORS = """
(define-input sonar (make-vector 16 3000.0))
(define-signal right (vector-min (vector-region sonar 11 3)))
(define-signal front (vector-min (vector-region-circular sonar 15 3)))
(define-input k 1.0)
(define-signal gain (* 0.004 k))
(define-signal steer (clamp (* (- gain) (- right 400.0)) -0.8 0.8))
(define-signal follow (behavior #t (rt-vector steer 400.0)))
(define-signal corner (behavior (< front 800.0) (rt-vector 1.2 150.0)))
(define-signal wander (behavior (> front 2000.0) (rt-vector (* steer 0.5) 300.0)))
(define-accumulator drive behavior-or)
(contribute! drive corner 10)
(contribute! drive wander 5)
(contribute! drive follow 1)
(define-output base (motor-vector drive))
(define-output other (motor-vector (behavior-or corner follow)))
"""


def test_behaviors_arbitration_groups_and_accumulators_against_the_full_relink(monkeypatch, chunks):
    sonar = [2500.0] * 16
    sonar[12] = 350.0
    steps = [
        2,
        "(define-signal gain (* 0.008 k))",  # read by behaviors' motor vectors
        2,
        "(define-signal front (vector-min (vector-region sonar 0 2)))",  # their tests
        2,
        "(define-signal steer (clamp (* gain (- 400.0 right)) -0.5 0.5))",
        2,
        "(contribute! drive corner 0)",  # the accumulator itself: in full
        2,
        "(define-signal follow (behavior #t (rt-vector (- steer) 500.0)))",  # a group
        2,
    ]
    against_full(monkeypatch, BEHAVIORS, steps, {"sonar": sonar})
    assert chunks["incremental"] >= 2  # gain and front; the others fall back


def test_a_vector_that_may_now_hold_a_nan_is_read_as_such(monkeypatch, chunks):
    program = """
(define-input clean (vector 1.0 2.0 3.0))
(define-input dirty (vector 1.0 +nan.0 3.0))
(define-signal v (vector-region clean 0 3))
(define-signal low (vector-min v))
(define-signal high (vector-max v))
"""
    steps = [1, "(define-signal v (vector-region dirty 0 3))", 2]
    against_full(monkeypatch, program, steps)


def test_new_definitions_are_incremental_and_give_what_the_full_relink_gives(monkeypatch, chunks):
    steps = [
        2,
        "(define-signal n1 (+ a c))",  # reads old signals: at the end of the last chunk
        2,
        "(define-signal n2 (* n1 2.0))\n(define-signal n3 (- n2 e))",  # one reads the other
        1,
        "(define-output n4 (max n3 n1 f))",
        1,
        "(define-signal n5 (+ n4 0.5))\n(define-signal n6 (min n5 n2))",
        2,
        "(define-signal n1 (- a c))",  # and a new one redefined
        2,
        "(define-signal n7 n1)",  # another name for a signal: in full
        "(define-signal n8 (previous n1 0.0))",  # a state element: in full
        "(define-signal n9 (+ nowhere 1.0))",  # refused
        2,
    ]
    rt = against_full(monkeypatch, CHAIN, steps, {"speed": 0.75})
    assert chunks["incremental"] >= 5
    assert rt.value("n6") == min(rt.value("n4") + 0.5, rt.value("n2"))
    assert rt.definition("n4").role == "output"


def test_a_new_signal_has_no_value_until_a_cycle_runs(chunks):
    rt = Runtime()
    rt.eval(CHAIN)
    rt.step()
    rt.eval("(define-signal late (+ a 1.0))")
    assert chunks["incremental"] == 1
    with pytest.raises(GrlError, match="no cycle has run since late was defined"):
        rt.value("late")
    rt.step()
    assert rt.value("late") == rt.value("a") + 1.0
    assert "late" in rt.names() and "# late" in rt.generated_source("late")


def test_a_clock_read_for_the_first_time(monkeypatch, chunks):
    steps = [
        2,
        "(define-signal d (+ a (* 0.0 time)))",  # the program's first use of time
        2,
        "(define-signal late (+ c cycle))",  # a new definition, the first use of cycle
        2,
        "(define-signal e (+ d (* dt 0.0)))",
        2,
    ]
    against_full(monkeypatch, CHAIN, steps)
    assert chunks["incremental"] == 3
    rt = Runtime()
    rt.eval("(define-signal x (+ cycle 1))")  # a new definition in an empty program
    rt.step(3)
    assert rt.value("x") == 3


def test_a_host_s_outputs_traces_and_motor_checks_across_incremental_redefinitions(chunks):
    from grl.errors import MotorFault

    rt = Runtime()
    rt.eval(CHAIN)
    seen = []
    rt.on_output("out", seen.append)
    rt.require_finite("out")
    trace = rt.trace(["d", "out"])
    rt.step(2)
    rt.eval("(define-signal d (* b 4.0))")
    rt.eval("(define-output out (* g 0.25))")
    rt.step(2)
    assert chunks["incremental"] == 2
    assert seen == trace.column("out") and len(seen) == 4
    assert trace.column("d")[2:] == [rt.value("b") * 4.0] * 2
    rt.eval("(define-output out (/ g 0.0))")  # +inf: a motor command must be finite
    assert chunks["incremental"] == 3
    with pytest.raises(MotorFault, match="out is not finite"):
        rt.step()
    assert len(seen) == 4  # the failed cycle committed nothing


ELEMENTS = """
(define-input range 100.0)
(define-signal near (< range 50.0))
(define-signal speed (if near 0.1 0.5))
(define-signal limit (+ speed 0.25))
(define-signal extra (if near 1 2))
(define-register n 0)
(define-register total 0.0)
(define-action (drive (v 0.0) (until 0)) (terminate-when (>= cycle (+ until extra))) (* v 2.0))
(define-plan (go)
  (while #t
    (drive speed (+ cycle 2))
    (sleep 40)
    (set! total (+ total limit))
    (set! n (+ n 1))))
(define-plan (count) (while #t (sleep 30) (if near (set! n (+ n 10)))))
(define-signal shown (+ total n))
(start (go))
(start (count))
"""


def test_plain_redefinitions_with_plans_mid_sleep_and_mid_call_are_incremental(monkeypatch, chunks):
    steps = [
        3,  # go waits for drive (its call), count sleeps
        "(define-signal extra (if near 3 1))",  # what drive's terminate-when reads
        4,
        "(define-signal limit (- speed 0.5))",  # what go's set! writes, mid-sleep
        3,
        "(define-signal speed (if near 0.3 0.9))",  # drive's argument
        2,
        "(define-signal near (> range 70.0))",
        9,
        "(define-signal shown (* total 2.0))",  # reads what plans write
        5,
    ]
    rt = against_full(monkeypatch, ELEMENTS, steps, {"range": 60.0}, ("go", "count"))
    assert chunks["incremental"] == 5
    assert len(rt.step_function.assembly.chunking.chunks) > 1  # the elements' code: the tail


def test_an_element_or_a_register_it_writes_redefined_falls_back(monkeypatch, chunks):
    steps = [
        6,
        "(define-register total 1.5)",  # a set! target, mid-call
        4,
        "(define-signal limit (+ speed 1.0))",  # incremental again after it
        3,
        "(define-plan (count) (while #t (sleep 20) (set! n (+ n 100))))",  # a plan: incremental
        5,
        "(define-action (drive (v 0.0) (until 0)) (terminate-when (>= cycle until)) v)",  # motor
        5,
        "(define-signal extra (+ range 1))",  # retyped: an exact integer no more
        4,
    ]
    rt = against_full(monkeypatch, ELEMENTS, steps, {"range": 60.0}, ("go", "count"))
    assert chunks["incremental"] == 2
    assert rt.value("n") >= 100


@pytest.mark.parametrize(
    "bad",
    [
        "(define-signal limit (+ speed nowhere))",  # unbound
        "(define-signal limit (vector 1.0 2.0))",  # go's set! of total: a type clash
        "(define-signal near (+ range 1.0))",  # retyped, accepted: the full relink
    ],
)
def test_a_refused_redefinition_with_plans_keeps_the_old_code(monkeypatch, chunks, bad):
    steps = [5, bad, 6, "(define-signal limit (* speed 2.0))", 4]
    against_full(monkeypatch, ELEMENTS, steps, {"range": 40.0}, ("go", "count"))


def test_with_plans_a_definition_that_read_another_s_unnamed_node_falls_back(monkeypatch, chunks):
    program = """
(define-input range 100.0)
(define e (+ range 1.0))
(define-signal y (* e 2.0))
(define-signal x (+ e 3.0))
(define-register total 0.0)
(define-plan (go) (while #t (set! total (+ total e)) (sleep 20)))
(start (go))
"""
    steps = [3, "(define-signal x (+ range 4.0))", 3, "(define-signal y (* range 5.0))", 3]
    against_full(monkeypatch, program, steps, {"range": 2.0}, ("go",))
    assert chunks["incremental"] == 0  # x read e, y's; y's e is read by the plan


# --- redefining an action or a plan (grl/compiler/elements.py) -------------------------


def test_a_plan_redefined_mid_sleep_and_mid_call_is_incremental(monkeypatch, chunks):
    steps = [
        3,  # go waits for drive (its call), count sleeps
        "(define-plan (count) (while #t (sleep 20) (if near (set! n (+ n 100)))))",  # mid-sleep
        4,
        "(define-plan (go)\n  (while #t\n    (drive (* speed 2.0) (+ cycle 3))\n"
        "    (sleep 30)\n    (set! total (+ total limit))\n    (set! n (+ n 2))))",  # mid-call
        12,
        "(define-plan (count) (while #t (sleep 10) (set! n (+ n 1000))))",  # another body
        6,
    ]
    rt = against_full(monkeypatch, ELEMENTS, steps, {"range": 40.0}, ("go", "count"))
    assert chunks["incremental"] == 3
    assert rt.value("n") >= 1000


def test_an_action_redefined_while_it_runs_is_incremental(monkeypatch, chunks):
    steps = [
        2,  # drive runs (go's call)
        "(define-action (drive (v 0.0) (until 0)) (terminate-when (>= cycle until)) (* v 2.0))",
        5,
        "(define-action (drive (v 0.0) (until 0)) (terminate-when (> cycle (* until 2))) "
        "(* v 2.0))",
        9,
    ]
    against_full(monkeypatch, ELEMENTS, steps, {"range": 60.0}, ("go", "count"))
    assert chunks["incremental"] == 2


@pytest.fixture
def taken(monkeypatch):
    """The count of redefinitions that took the incremental path, chunks as they are."""
    return Taken(made_incrementally(monkeypatch))


def test_without_chunks_a_redefined_plan_is_the_full_relink(monkeypatch, taken):
    steps = [3, "(define-plan (count) (while #t (sleep 20) (set! n (+ n 100))))", 5]
    against_full(monkeypatch, ELEMENTS, steps, {"range": 40.0}, ("go", "count"))
    assert taken["incremental"] == 0  # one function: nothing to compile on its own


def test_a_plan_redefined_in_a_larger_program_is_incremental_with_the_usual_chunks(
    monkeypatch, taken
):
    counters = "".join(
        f"(define-register k{i} 0)\n(define-plan (q{i}) (while #t (set! k{i} (+ k{i} 1)) "
        f"(sleep {10 * (1 + i % 3)})))\n(start (q{i}))\n"
        for i in range(60)
    )
    steps = [
        4,
        "(define-plan (q7) (while #t (set! k7 (+ k7 5)) (sleep 30)))",
        6,
        "(define-plan (count) (while #t (sleep 10) (set! n (+ n 7))))",
        5,
    ]
    rt = against_full(monkeypatch, ELEMENTS + counters, steps, {"range": 40.0}, ("q7", "count"))
    assert taken["incremental"] == 2
    assert len(rt.step_function.assembly.grouping.groups) > 1


def test_a_terminated_plan_redefined_then_started_again(monkeypatch, chunks):
    program = ELEMENTS + "(define-plan (once) (set! n (+ n 1)) (sleep 20) (set! n (+ n 1)))\n"
    program += "(start (once))\n"
    steps = [
        6,  # once has finished
        "(define-plan (once) (set! n (+ n 50)) (sleep 20) (set! n (+ n 50)))",
        2,
        "(start (once))",
        6,
    ]
    rt = against_full(monkeypatch, program, steps, {"range": 60.0}, ("once", "go", "count"))
    assert chunks["incremental"] == 1
    assert rt.plan_state("once") == "once: idle" and rt.value("n") >= 102


def test_several_elements_and_a_signal_redefined_in_one_transaction(monkeypatch, chunks):
    steps = [
        5,
        "(define-plan (count) (while #t (sleep 10) (set! n (+ n 3))))\n"
        "(define-action (drive (v 0.0) (until 0)) (terminate-when (>= cycle (+ until 1))) "
        "(* v 2.0))\n"
        "(define-signal limit (* speed 3.0))",
        10,
    ]
    against_full(monkeypatch, ELEMENTS, steps, {"range": 40.0}, ("go", "count"))
    assert chunks["incremental"] == 1


@pytest.mark.parametrize(
    "bad",
    [
        "(define-plan (count) (while #t (sleep 30) (walk)))",  # no such action
        "(define-plan (count) (while #t (sleep 30) (set! total (< range 1.0))))",  # a clash
        "(define-plan (count) (while #t (sleep 30) (set! nowhere 1)))",  # not a register
        "(define-plan (count) (while #t (sleep 30) (count)))",  # calls itself
        "(define-plan (count) (while #t (sleep 30) (drive 1.0)))",  # drive takes 2
    ],
)
def test_a_refused_plan_leaves_the_old_one_running(monkeypatch, chunks, bad):
    steps = [4, bad, 8, "(define-plan (count) (while #t (sleep 20) (set! n (+ n 9))))", 6]
    against_full(monkeypatch, ELEMENTS, steps, {"range": 40.0}, ("go", "count"))
    assert chunks["incremental"] == 1  # the good one after it
    rt = Runtime()
    rt.eval(ELEMENTS)
    rt.step(4)
    source = rt.generated_source()
    with pytest.raises(GrlError) as e:
        rt.eval("\n" + bad, "<bad>")
    assert (e.value.span.source, e.value.span.line) == ("<bad>", 2)
    assert rt.generated_source() == source and "count: " in rt.plan_state("count")


@pytest.mark.parametrize(
    "redefinition",
    [
        "(define-plan (count (x 1)) (while #t (sleep 30) (set! n (+ n x))))",  # a parameter
        "(define-plan (count) (while #t (sleep 30) (sleep 10) (set! n (+ n 1))))",  # a register
        "(define-action (drive (v 0.0) (until 0)) (terminate-when (>= cycle until)) "
        "(* v 3.0))",  # its motor vector
        "(define-action (drive (v 0.0) (until 0)) (trigger-when (> range 10.0)) "
        "(terminate-when (>= cycle until)) (* v 2.0))",  # computed every cycle
        "(define-plan (count) (while #t (sleep 30) (if (> half 5.0) (set! n 0))))",  # h's node
        "(define-signal count (+ range 1.0))",  # a plan becomes a signal
        "(define-plan (walk) (while #t (sleep 30)))",  # a new plan
    ],
)
def test_what_an_element_s_incremental_path_cannot_do_falls_back(monkeypatch, chunks, redefinition):
    program = ELEMENTS + "(define half (* range 0.5))\n(define-signal h (+ half 1.0))\n"
    against_full(monkeypatch, program, [4, redefinition, 8], {"range": 40.0}, ("go",))
    assert chunks["incremental"] == 0


def test_a_cycle_that_fails_in_a_redefined_plan_is_located_at_it(chunks):
    rt = Runtime()
    rt.eval("(define-input k 0)\n(define-input v (vector 1.0 2.0))\n" + ELEMENTS)
    rt.step(3)
    rt.eval(
        "(define-plan (count)\n  (while #t\n    (sleep 10)\n"
        "    (set! total (+ total (vector-ref v k)))))",
        "<redefined>",
    )
    assert chunks["incremental"] == 1
    rt.step(3)
    rt.set_input("k", 5)
    with pytest.raises(RunError) as e:
        rt.step(5)
    assert (e.value.span.source, e.value.span.line) == ("<redefined>", 4)
    assert "count" in str(e.value)


def test_a_called_plan_and_its_caller_redefined_mid_call(monkeypatch, chunks):
    program = (
        ELEMENTS
        + """
(define-register m 0)
(define-plan (inner (x 1)) (sleep 30) (set! m (+ m x)))
(define-plan (outer) (while #t (inner 2) (sleep 10)))
(define-signal busy (running? inner))
(start (outer))
"""
    )
    steps = [
        2,  # outer waits for inner, which sleeps
        "(define-plan (inner (x 1)) (sleep 20) (set! m (+ m (* x 10))))",
        6,
        "(define-plan (outer) (while #t (inner 3) (sleep 20)))",  # while inner runs
        12,
    ]
    rt = against_full(monkeypatch, program, steps, {"range": 40.0}, ("inner", "outer"))
    assert chunks["incremental"] == 2
    assert rt.value("m") > 0


FORMS = """
(define-input range 100.0)
(define-register n 0)
(define-register log 0)
(define-action (blink (times 1)) (terminate-when (>= cycle (+ times 3))) (* times 1.0))
(define-plan (helper (k 0)) (sleep 20) (set! n (+ n k)))
(define-plan (boss)
  (let ((i 0))
    (while (< i 100)
      (start (helper 2))
      (wait (> n i))
      (set! i (+ i 1))
      (sleep 10))))
(define-plan (other)
  (while #t
    (let* ((a 1) (b (+ a 1)))
      (blink (+ cycle b))
      (wait-action blink)
      (scheme (set! counted (+ counted 1)))
      (set! log (+ log a)))))
(define counted 0)
(start (boss))
(start (other))
"""


@pytest.mark.parametrize(
    "redefinition",
    [
        # the same registers (a let, a sleep), other values and tests
        "(define-plan (boss)\n  (let ((i 5))\n    (while (< i 200)\n      (start (helper 3))\n"
        "      (wait (> n (* i 2)))\n      (set! i (+ i 2))\n      (sleep 30))))",
        # stop instead of start: a write to another plan's trigger
        "(define-plan (boss)\n  (let ((i 0))\n    (while (< i 100)\n      (stop helper)\n"
        "      (wait (> range i))\n      (set! i (+ i 1))\n      (sleep 10))))",
        # a let* and Scheme code, the action waited on
        "(define-plan (other)\n  (while #t\n    (let* ((a 2) (b (* a 3)))\n"
        "      (blink (+ cycle b))\n      (wait-action blink)\n"
        "      (scheme (set! counted (+ counted 10)))\n      (set! log (+ log b)))))",
        # a let variable of another type: its register's initial value differs
        "(define-plan (boss)\n  (let ((i 0.5))\n    (while (< i 100.0)\n"
        "      (start (helper 2))\n      (wait (> n i))\n      (set! i (+ i 1.0))\n"
        "      (sleep 10))))",
        "(define-plan (helper (k 0)) (sleep 40) (set! n (+ n (* k 3))))",  # a started plan
    ],
)
def test_plan_forms_redefined_against_the_full_relink(monkeypatch, chunks, redefinition):
    steps = [7, redefinition, 15, redefinition.replace("(sleep 10)", "(sleep 20)"), 10]
    against_full(monkeypatch, FORMS, steps, {"range": 30.0}, ("boss", "other", "helper"))
    # (other's first: b, a register read in one state, read in two: the full relink)
    assert chunks["incremental"] >= 1


def test_a_plan_redefined_with_a_new_signal_it_reads_and_one_another_signal_names(
    monkeypatch, chunks
):
    program = ELEMENTS + "(define-signal tally count)\n"  # a signal: count's trigger
    steps = [
        3,
        "(define-signal bonus (* range 0.5))\n"
        "(define-plan (go) (while #t (sleep 20) (if (> bonus 10.0) (set! n (+ n 4)))))",
        6,
        "(define-plan (count) (while #t (sleep 10) (set! n (+ n 2))))",
        6,
    ]
    rt = against_full(monkeypatch, program, steps, {"range": 40.0}, ("go", "count"))
    assert chunks["incremental"] == 2
    assert rt.value("tally") is True


def test_one_plan_under_two_names_redefined_under_one(monkeypatch, chunks):
    program = (
        ELEMENTS
        + """
(define twice (plan (while #t (sleep 10) (set! n (+ n 1)))))
(define-signal first-name twice)
(define-signal second-name twice)
(start (first-name))
"""
    )
    steps = [4, "(define-signal first-name (plan (while #t (sleep 20) (set! n (+ n 5)))))", 8]
    against_full(monkeypatch, program, steps, {"range": 40.0}, ("go", "count"))
    assert chunks["incremental"] == 0  # a plan not under its own name: the full relink


@pytest.mark.parametrize(
    "redefinition",
    [
        "\n(define-plan (count) (while #t (sleep 20) (if near (set! n (+ n 100)))))",
        "\n\n(define-action (drive (v 0.0) (until 0)) (terminate-when (>= cycle (+ until 2)))"
        " (* v 2.0))",
    ],
)
def test_an_incremental_redefinition_shows_the_code_the_full_relink_shows(
    monkeypatch, chunks, redefinition
):
    import re

    def shown() -> str:
        rt = Runtime()
        rt.eval(ELEMENTS)
        rt.step(2)
        rt.eval(redefinition, "<redefined>")
        return re.sub(r"\bs\d+\b|__v\d+|__k_plan\d+|__thunk\d+", "x", rt.generated_source())

    got = shown()
    assert chunks["incremental"] == 1
    with monkeypatch.context() as m:
        full_only(m)
        want = shown()
    assert got == want  # but for the numbers of the locals
    assert "<redefined>:" in got


def _many_plans(n: int) -> str:
    out = ["(define-input gain 1.0)", "(define-signal level (* gain 2.0))"]
    out.append("(define-signal low (< gain 0.5))")
    for i in range(n):
        out.append(
            f"(define-register n{i} 0)\n"
            f"(define-action (a{i} (until 0)) (terminate-when (>= cycle until)) (* until 2))\n"
            f"(define-plan (p{i})\n  (while (< n{i} 1000000)\n    (a{i} (+ cycle {1 + i % 5}))\n"
            f"    (sleep {10 * (1 + i % 7)})\n    (set! n{i} (+ n{i} 1))))\n(start (p{i}))"
        )
    return "\n".join(out) + "\n"


def _a_redefinition(rnd, n: int) -> str:
    forms = [
        lambda i: (
            f"(define-plan (p{i})\n  (while (< n{i} 1000000)\n    (a{i} (+ cycle "
            f"{rnd.randint(1, 5)}))\n    (sleep {rnd.randint(1, 9) * 10})\n"
            f"    (set! n{i} (+ n{i} {rnd.randint(1, 4)}))))"
        ),
        lambda i: (
            f"(define-plan (p{i})\n  (while (< n{i} (* level 100))\n    (a{i} (+ cycle 2))\n"
            f"    (sleep 20)\n    (when low (set! n{i} (+ n{i} 7)))\n"
            f"    (set! n{i} (+ n{i} 1))))"
        ),
        lambda i: (
            f"(define-action (a{i} (until 0)) (terminate-when (>= cycle (+ until "
            f"{rnd.randint(0, 3)}))) (* until 2))"
        ),
        lambda i: (
            f"(define-plan (p{i})\n  (while #t\n    (a{i} (+ cycle 1))\n    (sleep 30)\n"
            f"    (set! n{(i + 1) % n} (+ n{(i + 1) % n} 1))))"
        ),
        lambda i: f"(define-signal level (* gain {rnd.randint(1, 5)}.0))",
        lambda i: (
            f"(define-plan (p{i})\n  (while (< n{i} 1000000)\n    (p{(i + 3) % n})\n    (sleep 10)))"
        ),
    ]
    return rnd.choice(forms)(rnd.randrange(n))


@pytest.mark.slow  # a long computation: in CI, not in the fast tier
@pytest.mark.parametrize("seed", [9, 21])
def test_random_redefinitions_of_many_elements_against_the_full_relink(monkeypatch, chunks, seed):
    import random

    monkeypatch.setattr(assemble, "ECHUNK", 20)
    rnd = random.Random(seed)
    steps: list = [3]
    for _ in range(25):  # one or two definitions at a time, then a few cycles
        rnd.randrange(60)  # (seed 9's sequence once lost a group's own loads and aliases)
        count = rnd.choice([1, 1, 1, 2])
        steps.append("\n".join(_a_redefinition(rnd, 60) for _ in range(count)))
        steps.append(rnd.randint(1, 6))
    against_full(monkeypatch, _many_plans(60), steps, {"gain": 0.4}, ("p0", "p1", "p5"))
    assert chunks["incremental"] >= 20


GROUPED = """
(define-input range 900.0)
(define-output base (if (< range 800.0) (rt-vector 1.2 150.0) (rt-vector -0.8 400.0)))
"""


def test_a_new_definition_reading_a_groups_field_reads_it_and_does_not_take_it(monkeypatch, chunks):
    # `(rt-vector-rotation base)` is base's own node: the new definition read it, and it
    # was in the network twice (the C back end's `s26` defined twice), owned by the probe
    steps = [
        2,
        "(define-signal probe (> (rt-vector-rotation base) 0.3))",
        2,
        "(define-signal probe (> 2 1))",  # the probe stops reading base: base stays whole
        2,
        "(define-signal probe (< (rt-vector-translation base) 200.0))",
        2,
    ]
    rt = against_full(monkeypatch, GROUPED, steps, inputs={"range": 700.0})
    # base's fields are base's: reading one is reading another definition's node, which
    # the full relink does (it took the incremental path, with the node twice, before)
    assert "probe read an unnamed node of another definition" in chunks.why
    live = Runtime()
    live.eval(GROUPED)
    live.step()
    live.eval("(define-signal probe (> (rt-vector-rotation base) 0.3))")
    nodes = live.step_function.network.nodes
    assert len(nodes) == len({id(n) for n in nodes})
    fresh = Runtime()
    fresh.eval(GROUPED)
    fresh.eval("(define-signal probe (> (rt-vector-rotation base) 0.3))")
    assert live.generated_source() == fresh.generated_source()
    nodes = rt.step_function.network.nodes
    assert len(nodes) == len({id(n) for n in nodes})
    assert rt.value("probe") is True and rt.value("base").values == (1.2, 150.0)

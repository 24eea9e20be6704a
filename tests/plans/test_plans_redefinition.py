"""SPEC §4 and §8: redefining actions and plans while plans run, through the Runtime
API, by define-action, define-plan and (define-signal name (action ...) / (plan ...)).
Each test traces before and after the redefinition; the new definition takes effect
at the next cycle boundary."""

from __future__ import annotations

import pytest
from plans_helpers import F, T, steps

from grl import Runtime

CALLER = """
(define-register r 0)
(define-action (a (x 0)) (* x 1))
(define-signal ra (running? a))
(define-signal mv (motor-vector a))
(define-plan (p) (a 5) (set! r 1))
(start (p))
"""


@pytest.mark.parametrize(
    "redefine",
    [
        "(define-action (a (x 0)) (* x 100))",
        "(define-signal a (action (x 0) (* x 100)))",
    ],
)
def test_redefining_a_called_action_keeps_its_trigger_and_arguments(redefine):
    # p calls a (x = 5) in cycle 0; a runs until stopped, p waits
    rt = Runtime()
    rt.eval(CALLER)
    before = steps(rt, ["p", "ra", "mv"], 3)
    assert before["ra"] == [F, T, T]
    assert before["mv"] == [0, 5, 5]
    rt.eval(redefine)
    after = steps(rt, ["p", "ra", "mv"], 3)
    assert after["ra"] == [T, T, T]  # still triggered
    assert after["mv"] == [500, 500, 500]  # the new motor vector, the old x = 5
    assert after["p"] == [T, T, T]
    assert rt.plan_state("p").startswith("p: waiting for a")


@pytest.mark.parametrize(
    "redefine",
    [
        "(define-action (a (x 0)) (terminate-when #t) x)",
        "(define-signal a (action (x 0) (terminate-when #t) x))",
    ],
)
def test_a_redefined_action_that_now_terminates_lets_its_caller_move_on(redefine):
    rt = Runtime()
    rt.eval(CALLER)
    steps(rt, ["p"], 3)
    rt.eval(redefine)
    # cycle 3: a terminates (self-update); 4: p sees it clear, moves on;
    # 5: (set! r 1), last state; 6: idle, r = 1
    after = steps(rt, ["p", "ra", "r"], 4)
    assert after["ra"] == [T, F, F, F]
    assert after["p"] == [T, T, T, F]
    assert after["r"] == [0, 0, 0, 1]


def test_arguments_are_matched_by_name_across_a_redefinition():
    rt = Runtime()
    rt.eval("(define-action (a (x 0)) x)\n(define-signal mv (motor-vector a))")
    rt.start("a", 5)
    steps(rt, ["mv"], 2)
    rt.eval("(define-action (a (y 7) (x 0)) (+ (* x 10) y))")  # x kept, y is new
    assert steps(rt, ["mv"], 1)["mv"] == [57]
    assert rt.running("a")


def test_redefining_an_action_nobody_triggered_leaves_it_idle():
    rt = Runtime()
    rt.eval("(define-action (a) 1)\n(define-signal ra (running? a))")
    steps(rt, ["ra"], 2)
    rt.eval("(define-action (a) 2)")
    assert steps(rt, ["ra"], 2)["ra"] == [F, F]


LOOP = """
(define-register r 0)
(define-plan (p (k 1)) (while #t (set! r (+ r k))))
(start (p 2))
"""


@pytest.mark.parametrize(
    "redefine",
    [
        "(define-plan (p (k 1)) (set! r (* k 100)) (while #t (set! r (+ r 1))))",
        "(define-signal p (plan (set! r 200) (while #t (set! r (+ r 1)))))",
    ],
)
def test_redefining_a_running_plan_restarts_it_at_its_entry(redefine):
    # before: 0 test, 1 r := 2, 2 test, 3 r := 4
    # after (cycle 4 on): 4 entry: r := k * 100 with the current k = 2; 5 test; 6 r += 1
    rt = Runtime()
    rt.eval(LOOP)
    before = steps(rt, ["p", "r"], 4)
    assert before["r"] == [0, 0, 2, 2]
    assert rt.plan_state("p") == "p: testing the loop (while loop, line 3)"
    rt.eval(redefine)
    assert rt.running("p")  # the trigger stays set
    after = steps(rt, ["p", "r"], 4)
    assert after["p"] == [T, T, T, T]
    assert after["r"] == [4, 200, 200, 201]


def test_a_redefined_plan_keeps_its_current_arguments():
    rt = Runtime()
    rt.eval(LOOP)
    steps(rt, ["p"], 2)
    rt.eval("(define-plan (p (k 9)) (set! r k) (wait #f))")  # a new initial: not used
    after = steps(rt, ["r"], 2)
    assert after["r"] == [2, 2]  # the entry's (set! r k) with the running k = 2


def test_redefining_a_plan_that_is_not_running_does_not_start_it():
    rt = Runtime()
    rt.eval("(define-register r 0)\n(define-plan (p) (set! r 1))")
    steps(rt, ["p"], 2)
    rt.eval("(define-plan (p) (set! r 2))")
    t = steps(rt, ["p", "r"], 2)
    assert t["p"] == [F, F]
    assert t["r"] == [0, 0]


def test_redefining_a_plan_mid_sleep_starts_it_afresh():
    rt = Runtime()
    rt.eval("""
(define-register r 0)
(define-plan (p) (sleep 100) (set! r 1))
(start (p))""")
    steps(rt, ["p"], 5)  # armed in cycle 0: deadline 100 ms
    rt.eval("(define-plan (p) (sleep 30) (set! r 2))")
    # cycle 5 (50 ms): arm, deadline 80 ms; 6-7 stay; 8 (80 ms) move on; 9 r := 2
    t = steps(rt, ["p", "r"], 6)
    assert t["p"] == [T, T, T, T, T, F]
    assert t["r"] == [0, 0, 0, 0, 0, 2]


def test_redefining_a_callee_plan_restarts_it_and_its_caller_keeps_waiting():
    rt = Runtime()
    rt.eval("""
(define-register r 0)
(define-register done 0)
(define-plan (q) (while #t (set! r (+ r 1))))
(define-plan (p) (q) (set! done 1))
(start (p))""")
    before = steps(rt, ["p", "q", "r"], 5)
    assert before["q"] == [F, T, T, T, T]
    rt.eval("(define-plan (q) (set! r -1))")
    # cycle 5: q starts again at its entry: r := -1, last state; 6: p sees q clear;
    # 7: (set! done 1); 8: idle
    after = steps(rt, ["p", "q", "r", "done"], 4)
    assert after["q"] == [T, F, F, F]
    assert after["r"] == [2, -1, -1, -1]
    assert after["p"] == [T, T, T, F]
    assert after["done"] == [0, 0, 0, 1]


def test_redefining_a_caller_plan_follows_the_new_callees():
    rt = Runtime()
    rt.eval("""
(define-action (a) 1)
(define-action (b) 2)
(define-signal ra (running? a))
(define-signal rb (running? b))
(define-plan (p) (a))
(start (p))""")
    steps(rt, ["p"], 2)
    rt.eval("(define-plan (p) (stop a) (b))")
    t = steps(rt, ["ra", "rb"], 3)
    # cycle 2: entry (stop a); 3: call b; 4: b runs
    assert t["ra"] == [T, F, F]
    assert t["rb"] == [F, F, T]


def test_redefinitions_of_one_plan_in_many_transactions():
    rt = Runtime()
    rt.eval("(define-register r 0)\n(define-plan (p) (set! r 1) (wait #f))\n(start (p))")
    for k in range(2, 6):
        steps(rt, ["r"], 2)
        rt.eval(f"(define-plan (p) (set! r {k}) (wait #f))")
    t = steps(rt, ["r"], 2)
    assert t["r"] == [4, 5]

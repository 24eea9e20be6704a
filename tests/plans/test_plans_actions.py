"""SPEC §8.2: actions — clauses, the trigger and argument registers, the self-update
rule, and an action as a behavior for arbitration."""

from __future__ import annotations

import pytest
from plans_helpers import F, T, run, steps

from grl import Runtime


def drive(rt: Runtime, names: list[str], inputs: list[dict]) -> dict[str, list]:
    """One cycle per entry of `inputs` (input name → value, set before the cycle)."""
    t = rt.trace(names)
    for row in inputs:
        for k, v in row.items():
            rt.set_input(k, v)
        rt.step()
    return {n: t.column(n) for n in names}


def test_the_defaults_an_action_is_idle_until_triggered_and_runs_until_stopped():
    t = run(
        """
(define-action (a) 7)
(define-signal ra (running? a))
(define-signal mv (motor-vector a))""",
        ["ra", "mv"],
        3,
    )
    assert t["ra"] == [F, F, F]
    assert t["mv"] == [7, 7, 7]


def test_initially_running():
    t = run(
        """
(define-action (a) (initially-running? #t) 7)
(define-signal ra (running? a))
(define-signal act (activation-level a))""",
        ["ra", "act"],
        3,
    )
    assert t["ra"] == [T, T, T]
    assert t["act"] == [T, T, T]


def test_initially_running_with_terminate_when_already_true_stops_after_cycle_0():
    # cycle 0: triggered and terminate-when holds: clear (from cycle 1)
    t = run(
        """
(define-action (a) (initially-running? #t) (terminate-when #t) 7)
(define-signal ra (running? a))""",
        ["ra"],
        3,
    )
    assert t["ra"] == [T, F, F]


def test_the_self_update_rule_cycle_by_cycle():
    # cycle  go done  triggered  self-update
    #   0    #f  #f   #f         -
    #   1    #t  #f   #f         trigger-when: set (from 2)
    #   2    #f  #f   #t         -
    #   3    #t  #t   #t         terminate-when: clear (from 4)
    #   4    #f  #t   #f         -
    #   5    #t  #t   #f         not triggered, trigger-when holds: set (from 6)
    #   6    #f  #f   #t         -
    rt = Runtime()
    rt.eval("""
(define-input go #f)
(define-input done #f)
(define-action (a) (trigger-when go) (terminate-when done) 0)
(define-signal ra (running? a))""")
    rows = [(F, F), (T, F), (F, F), (T, T), (F, T), (T, T), (F, F)]
    t = drive(rt, ["ra"], [{"go": g, "done": d} for g, d in rows])
    assert t["ra"] == [F, F, T, T, F, F, T]


def test_a_triggered_action_is_cleared_by_terminate_when_not_by_trigger_when_going_false():
    rt = Runtime()
    rt.eval("""
(define-input go #f)
(define-action (a) (trigger-when go) 0)
(define-signal ra (running? a))""")
    t = drive(rt, ["ra"], [{"go": T}, {"go": F}, {"go": F}])
    assert t["ra"] == [F, T, T]  # no terminate-when: runs until stopped


def test_clauses_and_motor_vector_see_the_argument_registers():
    # started from the host with x = 4: terminate-when (> x 3) clears it in cycle 0
    rt = Runtime()
    rt.eval("""
(define-action (a (x 1)) (terminate-when (> x 3)) (* x 2))
(define-signal ra (running? a))
(define-signal mv (motor-vector a))""")
    t = steps(rt, ["ra", "mv"], 1)
    assert t["mv"] == [2]
    rt.start("a", 4)
    t = steps(rt, ["ra", "mv"], 2)
    assert t["ra"] == [T, F]
    assert t["mv"] == [8, 8]  # the arguments stay as last set


def test_an_action_is_a_behavior_for_arbitration():
    t = run(
        """
(define-action (a) (initially-running? #t) (rt-vector 0.5 100.0))
(define-signal b a)
(define-signal rot (rt-vector-rotation (motor-vector b)))""",
        ["b", "rot"],
        1,
    )
    assert t["rot"] == [0.5]
    assert t["b"][0].values[0] is True  # the group's activation is the trigger


def test_the_anonymous_action_form():
    t = run(
        """
(define-input go #f)
(define-signal a (action (x 3) (initially-running? #t) (terminate-when (>= cycle 1)) (+ x 1)))
(define-signal ra (running? a))
(define-signal mv (motor-vector a))""",
        ["ra", "mv"],
        3,
    )
    assert t["ra"] == [T, T, F]
    assert t["mv"] == [4, 4, 4]


def test_an_anonymous_action_with_no_argument_and_a_motor_vector_form():
    t = run(
        """
(define-signal a (action (trigger-when (= cycle 1)) (rt-vector 1.0 2.0)))
(define-signal ra (running? a))
(define-signal tr (rt-vector-translation (motor-vector a)))""",
        ["ra", "tr"],
        3,
    )
    assert t["ra"] == [F, F, T]
    assert t["tr"] == [2.0, 2.0, 2.0]


def test_an_anonymous_action_can_be_called_by_its_name():
    t = run(
        """
(define-register r 0)
(define-signal a (action (x 0) (terminate-when #t) x))
(define-plan (p) (a 5) (set! r 1))
(start (p))""",
        ["p", "r"],
        5,
    )
    assert t["p"] == [T, T, T, T, F]
    assert t["r"] == [0, 0, 0, 0, 1]


def test_re_triggering_a_running_action_overwrites_its_arguments():
    # cycle  p executes        a    x
    #   0    (start (a 1))     #f   0
    #   1    (set! r 1)        #t   1
    #   2    (start (a 2))     #t   1   a keeps running: unsynchronized
    #   3    idle              #t   2
    t = run(
        """
(define-register r 0)
(define-action (a (x 0)) x)
(define-signal ax (motor-vector a))
(define-signal ra (running? a))
(define-plan (p) (start (a 1)) (set! r 1) (start (a 2)))
(start (p))""",
        ["p", "ra", "ax"],
        4,
    )
    assert t["ra"] == [F, T, T, T]
    assert t["ax"] == [0, 1, 1, 2]
    assert t["p"] == [T, T, T, F]


def test_a_start_in_the_cycle_the_action_terminates_wins():
    # SPEC §7: the caller's new trigger beats the callee's own "finished".
    # cycle  q executes        a (committed)  a's self-update   commits
    #   0    while test        #f             -                 -
    #   1    (start (a))       #f             -                 a := #t
    #   2    (start (a))       #t             terminate: #f     #f, then q's #t: #t
    #   3    while test        #t             terminate: #f     #f
    #   4    (start (a))       #f             -                 #t
    #   5    (start (a))       #t             terminate: #f     q's #t wins
    #   6    while test        #t             terminate: #f     #f
    t = run(
        """
(define-action (a) (terminate-when #t) 0)
(define-signal ra (running? a))
(define-plan (q) (while #t (start (a)) (start (a))))
(start (q))""",
        ["ra"],
        8,
    )
    assert t["ra"] == [F, F, T, T, F, T, T, F]


def test_a_plan_started_in_the_cycle_it_completes_runs_again_from_its_entry():
    # cycle  q executes                      p executes
    #   0-1  (wait (>= cycle 2)): stay       (wait (>= cycle 2)): stay
    #   2    wait passes                     wait passes
    #   3    (set! n (+ n 1)): last state    (start (q)): last state; q's #t wins
    #   4    entry again: wait passes        idle
    #   5    (set! n (+ n 1)): last state
    #   6    idle                                                     n = 2
    t = run(
        """
(define-register n 0)
(define-plan (q) (wait (>= cycle 2)) (set! n (+ n 1)))
(define-plan (p) (wait (>= cycle 2)) (start (q)))
(start (q))
(start (p))""",
        ["q", "p", "n"],
        8,
    )
    assert t["q"] == [T, T, T, T, T, T, F, F]
    assert t["p"] == [T, T, T, T, F, F, F, F]
    assert t["n"] == [0, 0, 0, 0, 1, 1, 2, 2]


def test_a_caller_defined_before_its_callee_still_beats_the_callees_completion():
    # as above, with the caller p defined before the callee q: p's (start (q)) in
    # cycle 3 still wins over q's own completion in cycle 3 (SPEC §7: self-writes first)
    t = run(
        """
(define-register n 0)
(define-plan (p) (wait (>= cycle 2)) (start (q)))
(define-plan (q) (wait (>= cycle 2)) (set! n (+ n 1)))
(start (q))
(start (p))""",
        ["q", "p", "n"],
        8,
    )
    assert t["q"] == [T, T, T, T, T, T, F, F]
    assert t["n"] == [0, 0, 0, 0, 1, 1, 2, 2]


@pytest.mark.parametrize("order", ["caller first", "callee first"])
def test_a_callers_arguments_beat_the_callees_own_set_of_them(order):
    # cycle  q executes        p executes            q's x
    #   0    (set! x 7)        (wait #t)             1
    #   1    (set! x 8)        (start (q 50))        7; 8 and 50 written: 50 wins
    #   2    (set! r x)                              50
    #   3    ...                                           r = 50
    p = "(define-plan (p) (wait #t) (start (q 50)))"
    q = "(define-plan (q (x 0)) (set! x 7) (set! x 8) (set! r x) (wait #f))"
    defs = "\n".join([p, q] if order == "caller first" else [q, p])
    t = run(
        f"""
(define-register r 0)
{defs}
(start (q 1))
(start (p))""",
        ["r"],
        4,
    )
    assert t["r"] == [0, 0, 0, 50]

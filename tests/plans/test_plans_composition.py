"""SPEC §7 and §8.3: plans running together — shared actions and the commit order,
fork/join, plans calling plans, loops over calls, and stopping a plan mid-call."""

from __future__ import annotations

from plans_helpers import F, T, run, steps


def test_parallel_plans_sharing_an_action_last_writer_by_definition_order():
    # p1 and p2 both start a in cycle 0: p2 is defined later, its arguments win,
    # whatever the order of the top-level starts
    t = run(
        """
(define-action (a (x 0)) x)
(define-signal ax (motor-vector a))
(define-signal ra (running? a))
(define-plan (p1) (start (a 1)))
(define-plan (p2) (start (a 2)))
(start (p2))
(start (p1))""",
        ["p1", "p2", "ra", "ax"],
        3,
    )
    assert t["ra"] == [F, T, T]
    assert t["ax"] == [0, 2, 2]


def test_a_redefinition_keeps_the_order_of_first_definition():
    t = run(
        """
(define-action (a (x 0)) x)
(define-signal ax (motor-vector a))
(define-plan (p1) (start (a 1)))
(define-plan (p2) (start (a 2)))
(define-plan (p1) (start (a 10)))
(start (p1))
(start (p2))""",
        ["ax"],
        2,
    )
    assert t["ax"] == [0, 2]


def test_a_stop_and_a_start_in_the_same_cycle_the_later_plan_wins():
    # p1 (defined first) stops a while p2 starts it: p2 wins; swapped, p1's stop wins
    t = run(
        """
(define-action (a) (initially-running? #t) 0)
(define-action (b) (initially-running? #t) 0)
(define-signal ra (running? a))
(define-signal rb (running? b))
(define-plan (p1) (stop a) (start (b)))
(define-plan (p2) (start (a)) (stop b))
(start (p1))
(start (p2))""",
        ["ra", "rb"],
        3,
    )
    # cycle 0: p1 stops a, p2 starts a: #t; cycle 1: p1 starts b, p2 stops b: #f
    assert t["ra"] == [T, T, T]
    assert t["rb"] == [T, T, F]


def test_two_plans_setting_one_register_last_writer_by_definition_order():
    t = run(
        """
(define-register r 0)
(define-plan (p1) (set! r 1))
(define-plan (p2) (set! r 2))
(start (p2))
(start (p1))""",
        ["r"],
        2,
    )
    assert t["r"] == [0, 2]


def test_fork_and_join_with_start_and_wait_action():
    # a terminates when cycle >= 2 (clear from 3), b when cycle >= 4 (clear from 5)
    # cycle  p executes
    #   0    (start (a))
    #   1    (start (b))
    #   2    (wait-action a): set, stay
    #   3    (wait-action a): clear, move on
    #   4    (wait-action b): set, stay
    #   5    (wait-action b): clear, move on
    #   6    (set! r 1), last state
    #   7    idle                       r = 1
    t = run(
        """
(define-register r 0)
(define-action (a) (terminate-when (>= cycle 2)) 0)
(define-action (b) (terminate-when (>= cycle 4)) 0)
(define-signal ra (running? a))
(define-signal rb (running? b))
(define-plan (p) (start (a)) (start (b)) (wait-action a) (wait-action b) (set! r 1))
(start (p))""",
        ["p", "ra", "rb", "r"],
        8,
    )
    assert t["ra"] == [F, T, T, F, F, F, F, F]
    assert t["rb"] == [F, F, T, T, T, F, F, F]
    assert t["p"] == [T] * 7 + [F]
    assert t["r"] == [0] * 7 + [1]


def test_fork_join_of_two_plans_running_in_parallel():
    # q1 and q2 count in parallel; p joins them
    t = run(
        """
(define-register n1 0)
(define-register n2 0)
(define-register done 0)
(define-plan (q1) (set! n1 1) (set! n1 2))
(define-plan (q2) (set! n2 1) (set! n2 2) (set! n2 3))
(define-plan (p) (start (q1)) (start (q2)) (wait-action q1) (wait-action q2) (set! done 1))
(start (p))""",
        ["q1", "q2", "n1", "n2", "done"],
        8,
    )
    # cycle  p            q1         q2
    #   0    start q1
    #   1    start q2     n1 := 1
    #   2    wait q1      n1 := 2    n2 := 1
    #   3    wait q1 ok              n2 := 2
    #   4    wait q2                 n2 := 3
    #   5    wait q2 ok
    #   6    done := 1
    assert t["q1"] == [F, T, T, F, F, F, F, F]
    assert t["q2"] == [F, F, T, T, T, F, F, F]
    assert t["n1"] == [0, 0, 1, 2, 2, 2, 2, 2]
    assert t["n2"] == [0, 0, 0, 1, 2, 3, 3, 3]
    assert t["done"] == [0] * 7 + [1]


def test_a_plan_calling_a_plan_calling_an_action_with_arguments():
    # cycle  p              q                     a
    #   0    call q 10
    #   1    wait q         call a (+ y 1) = 11
    #   2    wait q         wait a                runs, terminates
    #   3    wait q         wait a: clear, on
    #   4    wait q         (set! r y), last
    #   5    wait q: clear
    #   6    (set! r 99)
    #   7    idle                                           r = 99
    t = run(
        """
(define-register r 0)
(define-action (a (x 0)) (terminate-when #t) x)
(define-signal ax (motor-vector a))
(define-signal ra (running? a))
(define-plan (q (y 0)) (a (+ y 1)) (set! r y))
(define-plan (p) (q 10) (set! r 99))
(start (p))""",
        ["p", "q", "ra", "ax", "r"],
        8,
    )
    assert t["p"] == [T] * 7 + [F]
    assert t["q"] == [F, T, T, T, T, F, F, F]
    assert t["ra"] == [F, F, T, F, F, F, F, F]
    assert t["ax"] == [0, 0, 11, 11, 11, 11, 11, 11]
    assert t["r"] == [0, 0, 0, 0, 0, 10, 10, 99]


def test_a_call_may_name_a_plan_and_an_action_defined_later():
    t = run(
        """
(define-register r 0)
(define-plan (p) (q 4) (set! r (+ r 1)))
(define-plan (q (k 0)) (a k) (set! r k))
(define-action (a (x 0)) (terminate-when #t) x)
(start (p))""",
        ["r"],
        9,
    )
    assert t["r"][-1] == 5


def test_a_while_loop_over_an_action_call():
    # each iteration: test (1) + call (3: fire, wait set, wait clear) + set! (1) = 5
    # cycle  p executes
    #   0    test (< i 2): enter
    #   1-3  (a i): fire with x = 0, wait, wait
    #   4    (set! i 1)
    #   5    test: enter
    #   6-8  (a i): fire with x = 1, wait, wait
    #   9    (set! i 2)
    #  10    test: leave, the last state
    #  11    idle
    t = run(
        """
(define-action (a (x 0)) (terminate-when #t) (* x 10))
(define-signal ra (running? a))
(define-signal ax (motor-vector a))
(define-register seen 0)
(define-plan (p) (let ((i 0)) (while (< i 2) (a i) (set! i (+ i 1)))))
(start (p))""",
        ["p", "ra", "ax"],
        13,
    )
    # the let binding takes cycle 0, so everything above is one cycle later
    assert t["ra"] == [F, F, F, T, F, F, F, F, T, F, F, F, F]
    assert t["ax"] == [0, 0, 0, 0, 0, 0, 0, 0, 10, 10, 10, 10, 10]
    assert t["p"] == [T] * 12 + [F]


def test_stopping_a_plan_mid_call_stops_its_callee_but_not_what_it_started():
    from grl import Runtime

    rt = Runtime()
    rt.eval("""
(define-action (a) 1)
(define-action (b) 2)
(define-signal ra (running? a))
(define-signal rb (running? b))
(define-plan (p) (start (b)) (a))
(start (p))""")
    before = steps(rt, ["p", "ra", "rb"], 4)
    assert rt.plan_state("p").startswith("p: waiting for a")
    rt.stop("p")
    # cycle 4: p's trigger is clear, p was waiting in a call: p goes idle and clears
    # a's trigger; b, only started, runs on
    after = steps(rt, ["p", "ra", "rb"], 3)
    assert before["p"] == [T, T, T, T]
    assert after["p"] == [F, F, F]
    assert after["ra"] == [T, F, F]
    assert after["rb"] == [T, T, T]
    assert rt.plan_state("p") == "p: idle"


def test_stop_in_a_plan_of_a_plan_mid_call_stops_the_chain_one_level_per_cycle():
    # p calls q calls a; r's wait passes in cycle 3
    # cycle 4: r: (stop p); 5: p idle, clears q's trigger; 6: q idle, clears a's
    t = run(
        """
(define-action (a) 1)
(define-signal ra (running? a))
(define-plan (q) (a))
(define-plan (p) (q))
(define-plan (r) (wait (>= cycle 3)) (stop p))
(start (p))
(start (r))""",
        ["p", "q", "ra"],
        9,
    )
    assert t["p"] == [T, T, T, T, T, F, F, F, F]
    assert t["q"] == [F, T, T, T, T, T, F, F, F]
    assert t["ra"] == [F, F, T, T, T, T, T, F, F]


def test_a_stopped_plan_started_again_begins_at_its_entry():
    from grl import Runtime

    rt = Runtime()
    rt.eval("""
(define-register r 0)
(define-plan (p) (set! r 1) (wait #f))
(start (p))""")
    steps(rt, ["p"], 3)
    rt.stop("p")
    rt.step()  # p goes idle
    rt.eval("(define-register r 0)")  # same register, same value: nothing changes
    rt.eval("(stop p)")  # stopping what is not running: nothing changes
    steps(rt, ["p"], 1)
    rt.start("p")
    t = steps(rt, ["p", "r"], 2)
    assert t["p"] == [T, T]
    assert rt.plan_state("p").startswith("p: waiting")


def test_stopping_a_plan_waiting_on_a_wait_action_leaves_the_action_running():
    from grl import Runtime

    rt = Runtime()
    rt.eval("""
(define-action (a) 1)
(define-signal ra (running? a))
(define-plan (p) (start (a)) (wait-action a))
(start (p))""")
    steps(rt, ["p"], 3)
    rt.stop("p")
    t = steps(rt, ["p", "ra"], 2)
    assert t["p"] == [F, F]
    assert t["ra"] == [T, T]


def test_a_plan_can_stop_itself():
    # 0 (set! r 1); 1 (stop p): p's trigger clear from 2; 2 p goes idle, the
    # (set! r 2) never runs
    t = run(
        """
(define-register r 0)
(define-plan (p) (set! r 1) (stop p) (set! r 2))
(start (p))""",
        ["p", "r"],
        5,
    )
    assert t["p"] == [T, T, F, F, F]
    assert t["r"] == [0, 1, 1, 1, 1]


def test_calling_a_plan_that_is_already_running_waits_for_it_and_sets_its_arguments():
    # q was started with k = 1 and counts up to 3 by k; p calls it with k = 10 in
    # cycle 0: q goes on from where it is, with the new k, and p waits for it
    t = run(
        """
(define-register n 0)
(define-register done 0)
(define-plan (q (k 0)) (while (< n 3) (set! n (+ n k))))
(define-plan (p) (q 10) (set! done 1))
(start (q 1))
(start (p))""",
        ["q", "n", "done"],
        6,
    )
    # q: 0 test (n = 0), 1 n := 0 + 10 (k is 10 from cycle 1), 2 test: leave, last
    assert t["n"] == [0, 0, 10, 10, 10, 10]
    assert t["q"] == [T, T, T, F, F, F]
    # p: 0 call, 1-2 wait (q set), 3 wait (clear), 4 (set! done 1)
    assert t["done"] == [0, 0, 0, 0, 0, 1]

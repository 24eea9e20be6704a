"""SPEC §8.3: every row of the plan table, cycle-exact.

Each test notes, cycle by cycle, which state the plan executes; the assertions are on
the trace (the values computed in step 2 of each cycle, SPEC §7), so a register set in
cycle k shows from cycle k + 1 and a plan that completes in cycle k shows as not
running from cycle k + 1. `ra` is `(running? a)`.
"""

from __future__ import annotations

import pytest
from plans_helpers import F, T, run

from grl import Runtime


def test_the_worked_example_of_spec_8_3():
    # cycle  p executes                         p   a   r
    #   0    fire: a's trigger := #t            #t  #f  0
    #   1    wait: a's trigger set, stay        #t  #t  0   (a clears it: terminate-when)
    #   2    wait: a's trigger clear, move on   #t  #f  0
    #   3    (set! r 1), last state             #t  #f  0
    #   4    idle                               #f  #f  1
    t = run(
        """
(define-register r 0)
(define-action (a) (terminate-when #t) 0)
(define-plan (p) (a) (set! r 1))
(start (p))
(define-signal ra (running? a))
(define-signal rp (running? p))
(define-signal act (activation-level a))""",
        ["p", "rp", "ra", "act", "r"],
        5,
    )
    assert t["p"] == [T, T, T, T, F]
    assert t["rp"] == t["p"]  # a plan's value as a signal is whether it runs
    assert t["ra"] == [F, T, F, F, F]
    assert t["act"] == t["ra"]  # an action's activation is its trigger
    assert t["r"] == [0, 0, 0, 0, 1]


def test_scheme_runs_its_code_once_in_the_cycle_it_is_reached():
    # cycle  p executes
    #   0    (scheme (note 1))            1 state, 1 cycle
    #   1    (scheme (note 2) (note 3))   last state
    #   2    idle: nothing runs
    rt = Runtime()
    log: list[tuple[int, int]] = []
    rt.define("note", lambda x: log.append((rt.cycle, x)))
    t = run(
        """
(define-plan (p) (scheme (note 1)) (scheme (note 2) (note 3)))
(start (p))""",
        ["p"],
        4,
        rt=rt,
    )
    assert log == [(0, 1), (1, 2), (1, 3)]
    assert t["p"] == [T, T, F, F]


def test_scheme_can_set_a_global_of_the_scheme_layer():
    rt = Runtime()
    run(
        """
(define n 0)
(define-plan (p) (scheme (set! n (+ n 1))) (scheme (set! n (* n 10))))
(start (p))""",
        ["p"],
        1,
        rt=rt,
    )
    assert rt.eval("n") == 1
    rt.step(3)
    assert rt.eval("n") == 10


def test_a_call_of_an_action_already_done_costs_three_plan_cycles():
    # cycle  p executes                      a
    #   0    (set! r 1)                      #f
    #   1    call: a's trigger := #t         #f
    #   2    wait: a set, stay               #t   (terminates at once)
    #   3    wait: a clear, move on          #f
    #   4    (set! r 2), last state
    #   5    idle                                 r = 2
    t = run(
        """
(define-register r 0)
(define-action (a) (terminate-when #t) 0)
(define-signal ra (running? a))
(define-plan (p) (set! r 1) (a) (set! r 2))
(start (p))""",
        ["p", "ra", "r"],
        6,
    )
    assert t["r"] == [0, 1, 1, 1, 1, 2]
    assert t["ra"] == [F, F, T, F, F, F]
    assert t["p"] == [T, T, T, T, T, F]


def test_a_call_waits_as_long_as_the_callee_runs():
    # a terminates when cycle >= 4: its trigger is clear from cycle 5 on
    # cycle 0 fire, 1-4 wait (set), 5 wait (clear: move on), 6 set!, 7 idle
    t = run(
        """
(define-register r 0)
(define-action (a) (terminate-when (>= cycle 4)) 0)
(define-plan (p) (a) (set! r 1))
(start (p))""",
        ["p", "r"],
        8,
    )
    assert t["p"] == [T] * 7 + [F]
    assert t["r"] == [0] * 7 + [1]


def test_start_takes_one_cycle_and_does_not_wait():
    # cycle  p executes                 a    r
    #   0    (start (a)): trigger       #f   0
    #   1    (set! r 1), last state     #t   0
    #   2    idle                       #t   1   a runs on: nobody stops it
    t = run(
        """
(define-register r 0)
(define-action (a) 0)
(define-signal ra (running? a))
(define-plan (p) (start (a)) (set! r 1))
(start (p))""",
        ["p", "ra", "r"],
        4,
    )
    assert t["p"] == [T, T, F, F]
    assert t["ra"] == [F, T, T, T]
    assert t["r"] == [0, 0, 1, 1]


def test_stop_takes_one_cycle():
    # cycle  p executes                 a
    #   0    (start (a))                #f
    #   1    (stop a)                   #t
    #   2    (set! r 1), last state     #f
    #   3    idle                       #f   r = 1
    t = run(
        """
(define-register r 0)
(define-action (a) 0)
(define-signal ra (running? a))
(define-plan (p) (start (a)) (stop a) (set! r 1))
(start (p))""",
        ["p", "ra", "r"],
        5,
    )
    assert t["ra"] == [F, T, F, F, F]
    assert t["r"] == [0, 0, 0, 1, 1]
    assert t["p"] == [T, T, T, F, F]


def test_stop_of_something_not_running_is_a_one_cycle_no_op():
    # cycle 0 (stop a): a is not running; 1 (set! r 1); 2 idle
    t = run(
        """
(define-register r 0)
(define-action (a) 0)
(define-plan (q) (wait #f))
(define-signal ra (running? a))
(define-plan (p) (stop a) (stop q) (set! r 1))
(start (p))""",
        ["p", "q", "ra", "r"],
        4,
    )
    assert t["ra"] == [F, F, F, F]
    assert t["q"] == [F, F, F, F]
    assert t["r"] == [0, 0, 0, 1]


def test_wait_action_waits_until_the_trigger_is_clear():
    # a terminates when cycle >= 3: set in cycles 1-3, clear from 4
    # cycle  p executes
    #   0    (start (a))
    #   1-3  (wait-action a): set, stay
    #   4    (wait-action a): clear, move on
    #   5    (set! r 1), last state
    #   6    idle                          r = 1
    t = run(
        """
(define-register r 0)
(define-action (a) (terminate-when (>= cycle 3)) 0)
(define-signal ra (running? a))
(define-plan (p) (start (a)) (wait-action a) (set! r 1))
(start (p))""",
        ["p", "ra", "r"],
        7,
    )
    assert t["ra"] == [F, T, T, T, F, F, F]
    assert t["p"] == [T, T, T, T, T, T, F]
    assert t["r"] == [0] * 6 + [1]


def test_wait_action_of_something_not_running_takes_one_cycle():
    # cycle 0 (wait-action a): clear, move on; 1 (set! r 1); 2 idle
    t = run(
        """
(define-register r 0)
(define-action (a) 0)
(define-plan (p) (wait-action a) (set! r 1))
(start (p))""",
        ["p", "r"],
        3,
    )
    assert t["p"] == [T, T, F]
    assert t["r"] == [0, 0, 1]


def test_sleep_50_ms_at_10_ms_per_cycle():
    # time = cycle * 10 ms
    # cycle  time  p executes
    #   0     0    (sleep 50) arm: deadline := 0 + 50
    #   1-4  10-40 (sleep 50) wait: time < 50, stay
    #   5    50    (sleep 50) wait: time >= 50, move on
    #   6    60    (set! r 1), last state
    #   7    70    idle                       r = 1
    t = run(
        """
(define-register r 0)
(define-plan (p) (sleep 50) (set! r 1))
(start (p))""",
        ["p", "r"],
        8,
    )
    assert t["p"] == [T] * 7 + [F]
    assert t["r"] == [0] * 7 + [1]


@pytest.mark.parametrize("start", range(0, 120, 7))
def test_sleep_lasts_the_same_wherever_it_starts(start):
    # armed in cycle `start`, the deadline is start * 10 + 50 ms; the wait passes in
    # cycle start + 5 whatever the rounding of cycle * dt * 1000 (0.35 * 1000 and
    # 0.40 * 1000 are not 50 ms apart in floating point)
    t = run(
        f"""
(define-register done -1)
(define-plan (p) (wait (>= cycle {start})) (sleep 50) (set! done cycle))
(start (p))""",
        ["done"],
        start + 10,
    )
    # wait passes in cycle start, arm in start + 1, the wait passes in start + 6,
    # the set! in start + 7 (visible from start + 8)
    assert t["done"][start + 8] == start + 7


def test_sleep_reads_its_duration_when_it_is_armed():
    # (sleep (* k 10)) with k = 3: 30 ms, cycles 0 (arm), 1-2 (stay), 3 (move on)
    t = run(
        """
(define-register r 0)
(define-plan (p (k 0)) (sleep (* k 10)) (set! r 1))
(start (p 3))""",
        ["p", "r"],
        6,
    )
    assert t["p"] == [T, T, T, T, T, F]
    assert t["r"] == [0] * 5 + [1]


def test_sleep_0_takes_two_cycles():
    t = run(
        """
(define-register r 0)
(define-plan (p) (sleep 0) (set! r 1))
(start (p))""",
        ["p", "r"],
        4,
    )
    assert t["p"] == [T, T, T, F]  # arm, wait (passes), set!
    assert t["r"] == [0, 0, 0, 1]


def test_wait_tests_once_per_cycle():
    # cycle 0-2 (wait (>= cycle 3)): false, stay; 3 true, move on; 4 (set! r 1); 5 idle
    t = run(
        """
(define-register r 0)
(define-plan (p) (wait (>= cycle 3)) (set! r 1))
(start (p))""",
        ["p", "r"],
        6,
    )
    assert t["p"] == [T, T, T, T, T, F]
    assert t["r"] == [0, 0, 0, 0, 0, 1]


def test_wait_already_true_takes_one_cycle():
    t = run(
        """
(define-register r 0)
(define-plan (p) (wait #t) (set! r 1))
(start (p))""",
        ["p", "r"],
        3,
    )
    assert t["p"] == [T, T, F]
    assert t["r"] == [0, 0, 1]


def test_set_of_a_register_is_visible_from_the_next_cycle():
    # cycle 0 (set! r 1); 1 (set! q r): reads r = 1; 2 idle
    t = run(
        """
(define-register r 0)
(define-register q 0)
(define-plan (p) (set! r 1) (set! q r))
(start (p))""",
        ["p", "r", "q"],
        3,
    )
    assert t["r"] == [0, 1, 1]
    assert t["q"] == [0, 0, 1]


def test_set_reads_the_committed_value_in_the_cycle_it_runs():
    # (set! r (+ r 1)) twice: 0 → 1 → 2, one cycle each
    t = run(
        """
(define-register r 0)
(define-plan (p) (set! r (+ r 1)) (set! r (+ r 1)))
(start (p))""",
        ["r"],
        3,
    )
    assert t["r"] == [0, 1, 2]


def test_set_of_a_let_variable():
    # cycle 0 bind v := 3; 1 (set! v 4); 2 (set! r v) reads 4; 3 idle, r = 4
    t = run(
        """
(define-register r 0)
(define-plan (p) (let ((v 3)) (set! v (+ v 1)) (set! r v)))
(start (p))""",
        ["p", "r"],
        4,
    )
    assert t["p"] == [T, T, T, F]
    assert t["r"] == [0, 0, 0, 4]


def test_set_of_a_plan_argument():
    # started with x = 7: cycle 0 (set! x 8); 1 (set! r x) reads 8; 2 idle
    t = run(
        """
(define-register r 0)
(define-plan (p (x 5)) (set! x (+ x 1)) (set! r x))
(start (p 7))""",
        ["p", "r"],
        3,
    )
    assert t["p"] == [T, T, F]
    assert t["r"] == [0, 0, 8]


def test_a_let_variable_shadows_a_register_of_the_same_name():
    t = run(
        """
(define-register r 0)
(define-register q 0)
(define-plan (p) (let ((r 5)) (set! r 6) (set! q r)))
(start (p))""",
        ["r", "q"],
        5,
    )
    assert t["r"] == [0] * 5  # the global register was never written
    assert t["q"] == [0, 0, 0, 6, 6]


def test_begin_has_no_state_of_its_own():
    # (begin) takes no cycle; (begin (set! r 1) (set! r 2)) takes two
    # cycle 0 (set! r 1); 1 (set! r 2), last state; 2 idle
    t = run(
        """
(define-register r 0)
(define-plan (p) (begin) (begin (set! r 1) (set! r 2)) (begin))
(start (p))""",
        ["p", "r"],
        4,
    )
    assert t["p"] == [T, T, F, F]
    assert t["r"] == [0, 1, 2, 2]


def test_an_empty_plan_completes_in_its_first_cycle():
    t = run(
        """
(define-plan (p))
(define-plan (q) (begin))
(start (p))
(start (q))""",
        ["p", "q"],
        3,
    )
    assert t["p"] == [T, F, F]
    assert t["q"] == [T, F, F]


def test_while_tests_at_the_top_of_each_iteration():
    # cycle  p executes
    #   0    test (< r 2): r = 0, enter
    #   1    (set! r (+ r 1))          → 1
    #   2    test: r = 1, enter
    #   3    (set! r (+ r 1))          → 2
    #   4    test: r = 2, leave: the last state
    #   5    idle
    t = run(
        """
(define-register r 0)
(define-plan (p) (while (< r 2) (set! r (+ r 1))))
(start (p))""",
        ["p", "r"],
        6,
    )
    assert t["p"] == [T, T, T, T, T, F]
    assert t["r"] == [0, 0, 1, 1, 2, 2]


def test_while_tests_only_at_the_top():
    # the body makes the test false in its first form, the second form still runs
    # cycle 0 test; 1 (set! r 5); 2 (set! q 1); 3 test: r = 5, leave; 4 idle
    t = run(
        """
(define-register r 0)
(define-register q 0)
(define-plan (p) (while (< r 1) (set! r 5) (set! q 1)))
(start (p))""",
        ["p", "r", "q"],
        5,
    )
    assert t["p"] == [T, T, T, T, F]
    assert t["q"] == [0, 0, 0, 1, 1]


def test_while_false_at_once_takes_one_cycle():
    t = run(
        """
(define-register r 0)
(define-plan (p) (while #f (set! r 9)) (set! r 1))
(start (p))""",
        ["p", "r"],
        3,
    )
    assert t["p"] == [T, T, F]
    assert t["r"] == [0, 0, 1]


def test_while_with_an_empty_body_tests_once_per_cycle():
    # cycles 0-2 test true; 3 test false (cycle = 3), leave; 4 (set! r 1); 5 idle
    t = run(
        """
(define-register r 0)
(define-plan (p) (while (< cycle 3)) (set! r 1))
(start (p))""",
        ["p", "r"],
        6,
    )
    assert t["p"] == [T, T, T, T, T, F]
    assert t["r"] == [0, 0, 0, 0, 0, 1]


def test_if_tests_once_then_runs_one_branch():
    # cycle 0 test (= r 0): true; 1 (set! r 1); 2 test (= r 0): false; 3 (set! r 20)
    t = run(
        """
(define-register r 0)
(define-plan (p)
  (if (= r 0) (set! r 1) (set! r 2))
  (if (= r 0) (set! r 10) (set! r 20)))
(start (p))""",
        ["p", "r"],
        5,
    )
    assert t["p"] == [T, T, T, T, F]
    assert t["r"] == [0, 0, 1, 1, 20]


def test_if_without_alternative_costs_only_its_test_when_false():
    t = run(
        """
(define-register r 0)
(define-plan (p) (if #f (set! r 9)) (set! r 1))
(start (p))""",
        ["p", "r"],
        3,
    )
    assert t["p"] == [T, T, F]
    assert t["r"] == [0, 0, 1]


def test_when_and_unless():
    # 0 when test: true; 1 (set! r 1); 2 (set! r 2); 3 unless test (r = 2): run body;
    # 4 (set! r 10); 5 (set! r 20); 6 when #f: skip, last state; 7 idle
    t = run(
        """
(define-register r 0)
(define-plan (p)
  (when (= r 0) (set! r 1) (set! r 2))
  (unless (= r 0) (set! r 10) (set! r 20))
  (when #f (set! r 99)))
(start (p))""",
        ["p", "r"],
        8,
    )
    assert t["r"] == [0, 0, 1, 2, 2, 10, 20, 20]
    assert t["p"] == [T] * 7 + [F]


def test_unless_true_skips_its_body():
    t = run(
        """
(define-register r 0)
(define-plan (p) (unless #t (set! r 9)) (set! r 1))
(start (p))""",
        ["p", "r"],
        3,
    )
    assert t["r"] == [0, 0, 1]


def test_let_initializers_all_read_the_same_cycle():
    # cycle 0 bind a := cycle, b := cycle (both 0); 1 (set! q (- b a)); 2 idle
    t = run(
        """
(define-register q -1)
(define-register s -1)
(define-plan (p) (let ((a cycle) (b cycle)) (set! q (- b a)) (set! s b)))
(start (p))""",
        ["p", "q", "s"],
        4,
    )
    assert t["p"] == [T, T, T, F]
    assert t["q"] == [-1, -1, 0, 0]
    assert t["s"] == [-1, -1, -1, 0]


def test_let_takes_one_state_plus_its_body():
    # cycle 0 (set! r 1); 1 bind a := r, b := r + 1; 2 (set! q (+ a b)); 3 idle
    t = run(
        """
(define-register r 0)
(define-register q 0)
(define-plan (p) (set! r 1) (let ((a r) (b (+ r 1))) (set! q (+ a b))))
(start (p))""",
        ["p", "q"],
        4,
    )
    assert t["p"] == [T, T, T, F]
    assert t["q"] == [0, 0, 0, 3]


def test_let_star_with_two_bindings_takes_two_states():
    # cycle 0 bind a := cycle (0); 1 bind b := cycle (1); 2 (set! q (- b a)); 3 idle
    t = run(
        """
(define-register q -1)
(define-plan (p) (let* ((a cycle) (b cycle)) (set! q (- b a))))
(start (p))""",
        ["p", "q"],
        4,
    )
    assert t["p"] == [T, T, T, F]
    assert t["q"] == [-1, -1, -1, 1]


def test_let_star_initializers_see_the_earlier_ones():
    # 0 bind a := r (1); 1 bind b := a + 1 (2); 2 (set! q (+ a b)); 3 idle
    t = run(
        """
(define-register r 1)
(define-register q 0)
(define-plan (p) (let* ((a r) (b (+ a 1))) (set! q (+ a b))))
(start (p))""",
        ["p", "q"],
        4,
    )
    assert t["q"] == [0, 0, 0, 3]


def test_a_let_inside_a_while_binds_afresh_each_iteration():
    # iteration: test, bind v := r, (set! r (+ v 10)): 3 cycles
    t = run(
        """
(define-register r 0)
(define-plan (p) (while (< r 20) (let ((v r)) (set! r (+ v 10)))))
(start (p))""",
        ["p", "r"],
        8,
    )
    assert t["r"] == [0, 0, 0, 10, 10, 10, 20, 20]
    assert t["p"] == [T, T, T, T, T, T, T, F]


def test_plan_arguments_default_to_their_initial_values_and_bare_ones_to_0():
    t = run(
        """
(define-register r -1)
(define-plan (p (x 5) y) (set! r (+ x y)))
(start (p 5 0))
(define-plan (q (x 5) y) (wait #t))""",
        ["r"],
        2,
    )
    assert t["r"] == [-1, 5]


def test_running_p_is_a_signal_usable_in_other_signals():
    # q waits until p is no longer running; p runs cycles 0-1. q is declared: a
    # signal expression names only what is defined (or declared) before it
    t = run(
        """
(define-register r 0)
(define-plan (p) (set! r 1) (set! r 2))
(define-signal q)
(define-signal both (and (running? p) (running? q)))
(define-plan (q) (wait (not (running? p))) (set! r 3))
(start (p))
(start (q))""",
        ["p", "q", "both", "r"],
        5,
    )
    assert t["p"] == [T, T, F, F, F]
    # q: 0-1 stay (p runs), 2 move on, 3 (set! r 3), 4 idle
    assert t["q"] == [T, T, T, T, F]
    assert t["both"] == [T, T, F, F, F]
    assert t["r"] == [0, 1, 2, 2, 3]


def test_a_let_variable_has_the_type_and_shape_of_its_initializer():
    # a vector, a boolean signal and a symbol: each let variable holds what its
    # initializer gives, so what reads it (vector-ref, a boolean register, eq?) links
    t = run(
        """
(define-input x 5)
(define-register first 0)
(define-register big #f)
(define-register left #f)
(define-plan (p)
  (let ((v (vector 7 8)) (b (> x 3)) (s 'left))
    (set! first (vector-ref v 0))
    (set! big b)
    (set! left (eq? s 'left))))
(start (p))""",
        ["first", "big", "left"],
        5,
    )
    assert t["first"] == [0, 0, 7, 7, 7]
    assert t["big"] == [F, F, F, T, T]
    assert t["left"] == [F, F, F, F, T]


def test_a_let_star_variable_built_from_a_vector_signal():
    t = run(
        """
(define-input sonar (make-vector 4 1.0))
(define-action (go (v (vector 0.0 0.0))) v)
(define-signal mv (motor-vector go))
(define-plan (p) (let* ((v (vector-region sonar 1 2)) (w (* v 2))) (go w)))
(start (p))""",
        ["mv"],
        4,
    )
    assert [list(m) for m in t["mv"]] == [[0.0, 0.0]] * 3 + [[2.0, 2.0]]

"""SPEC §6: state elements and the clock, cycle by cycle, through the Runtime API.

Each case is a program, the signals to trace and the expected column per signal,
cycle 0 first. The values are those computed in step 2 of each cycle (SPEC §7).
"""

from __future__ import annotations

import pytest

from grl import Runtime
from grl.errors import LinkError


def trace(src: str, names: list[str], cycles: int, dt: float = 0.01) -> dict[str, list]:
    rt = Runtime(dt=dt)
    rt.eval(src)
    t = rt.trace(names)
    rt.step(cycles)
    return {n: t.column(n) for n in names}


def test_integrator_of_one_is_exactly_k_times_dt():
    # cycle: 0    1     2     3     4     5     6     7     8     9
    # i:     0.0  0.01  0.02  0.03  0.04  0.05  0.06  0.07  0.08  0.09
    got = trace("(define-signal i (integrator 1 0.0))", ["i"], 10)
    assert got["i"] == [0.0, 0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09]


def test_integrator_stays_exact_over_many_cycles():
    got = trace("(define-signal i (integrator 1 0.0))", ["i"], 1000)
    assert got["i"] == [k * 0.01 for k in range(1000)]


def test_integrator_starts_at_init_and_sums_earlier_cycles_only():
    # x = cycle: i(k) = 5 + sum_{j<k} j * 0.5
    got = trace("(define-signal i (integrator cycle 5))", ["i"], 5, dt=0.5)
    assert got["i"] == [5, 5.0, 5.5, 6.5, 8.0]


def test_integrator_of_a_vector_is_element_wise():
    rt = Runtime()
    rt.eval(
        "(define-input v (vector 1.0 -2.0))\n(define-signal i (integrator v (vector 0.0 10.0)))"
    )
    rt.step(3)
    assert rt.value("i").tolist() == [0.02, 9.96]


@pytest.mark.parametrize(
    ("src", "expected"),
    [
        # cycle:                                         0   1  2  3  4
        ("(define-signal p (previous cycle -1))", [-1, 0, 1, 2, 3]),
        ("(define-signal p (previous (* 10 cycle) 7))", [7, 0, 10, 20, 30]),
        ("(define-signal p (previous (odd? cycle) #t))", [True, False, True, False, True]),
    ],
)
def test_previous_is_init_in_cycle_0_then_last_cycles_value(src, expected):
    assert trace(src, ["p"], 5)["p"] == expected


def test_previous_of_previous_delays_two_cycles():
    got = trace("(define-signal p (previous (previous cycle 0) 0))", ["p"], 5)
    assert got["p"] == [0, 0, 0, 1, 2]


def test_latch_is_transparent_while_the_gate_is_true_and_holds_otherwise():
    # cycle: 0   1   2  3  4  5  6  7
    # gate:  #f  #f  #t #t #f #f #t #f
    # l:     99  99  2  3  3  3  6  6
    src = """(define-signal gate (case cycle ((2 3 6) #t) (else #f)))
(define-signal l (latch (* 1 cycle) gate 99))"""
    got = trace(src, ["gate", "l"], 8)
    assert got["gate"] == [False, False, True, True, False, False, True, False]
    assert got["l"] == [99, 99, 2, 3, 3, 3, 6, 6]


def test_latch_open_in_cycle_0_passes_the_value_at_once():
    got = trace("(define-signal l (latch (+ cycle 100) (< cycle 2) 0))", ["l"], 4)
    assert got["l"] == [100, 101, 101, 101]


def test_rising_and_falling_edges_in_the_right_cycles():
    # cycle:   0   1   2   3   4   5   6
    # b:       #f  #t  #t  #f  #t  #f  #f
    # rising:  #f  #t  #f  #f  #t  #f  #f
    # falling: #f  #f  #f  #t  #f  #t  #f
    src = """(define-signal b (case cycle ((1 2 4) #t) (else #f)))
(define-signal r (rising-edge b))
(define-signal f (falling-edge b))"""
    got = trace(src, ["b", "r", "f"], 7)
    assert got["r"] == [False, True, False, False, True, False, False]
    assert got["f"] == [False, False, False, True, False, True, False]


def test_b_true_from_the_start_has_a_rising_edge_in_cycle_0():
    # before cycle 0, b counts as #f
    src = """(define-signal b (< cycle 2))
(define-signal r (rising-edge b))
(define-signal f (falling-edge b))"""
    got = trace(src, ["r", "f"], 4)
    assert got["r"] == [True, False, False, False]
    assert got["f"] == [False, False, True, False]


def test_edges_of_a_vector_are_element_wise():
    rt = Runtime()
    rt.eval("(define-input s (vector 1 9))\n(define-signal r (rising-edge (< s 5)))")
    rt.step()
    assert rt.value("r").tolist() == [True, False]
    rt.set_input("s", [1, 1])
    rt.step()
    assert rt.value("r").tolist() == [False, True]


@pytest.mark.parametrize(
    ("init", "expected"),
    [
        # cycle:  0   1   2   3   4   5   6   7
        # b:      #f  #t  #t  #f  #t  #f  #f  #t
        ("#f", [False, True, True, True, False, False, False, True]),
        ("#t", [True, False, False, False, True, True, True, False]),
    ],
)
def test_toggle_flips_in_the_cycle_of_each_rising_edge(init, expected):
    src = f"""(define-signal b (case cycle ((1 2 4 7) #t) (else #f)))
(define-signal t (toggle b {init}))"""
    assert trace(src, ["t"], 8)["t"] == expected


def test_toggle_with_b_true_in_cycle_0_flips_at_once():
    # init xor the rising edge in cycle 0
    assert trace("(define-signal t (toggle #t #f))", ["t"], 3)["t"] == [True, True, True]
    got = trace("(define-signal t (toggle (>= cycle 0) #t))", ["t"], 3)
    assert got["t"] == [False, False, False]


def test_true_time_counts_from_the_first_cycle_of_each_run_of_true_cycles():
    # cycle: 0    1    2    3    4    5    6    7
    # b:     #f   #t   #t   #t   #f   #t   #t   #f
    # tt:    0.0  0.0  0.5  1.0  0.0  0.0  0.5  0.0
    src = """(define-signal b (case cycle ((1 2 3 5 6) #t) (else #f)))
(define-signal tt (true-time b))"""
    assert trace(src, ["tt"], 8, dt=0.5)["tt"] == [0.0, 0.0, 0.5, 1.0, 0.0, 0.0, 0.5, 0.0]


def test_true_time_is_time_now_minus_time_at_the_start_of_the_run():
    got = trace("(define-signal tt (true-time (>= cycle 3)))", ["tt"], 6)
    assert got["tt"] == [0.0, 0.0, 0.0, 0.0, 4 * 0.01 - 3 * 0.01, 5 * 0.01 - 3 * 0.01]


def test_time_dt_and_cycle():
    src = "(define-signal t time)\n(define-signal d dt)\n(define-signal c cycle)"
    got = trace(src, ["t", "d", "c"], 4, dt=0.25)
    assert got == {"t": [0.0, 0.25, 0.5, 0.75], "d": [0.25] * 4, "c": [0, 1, 2, 3]}
    assert all(type(c) is int for c in got["c"])


def test_time_dt_and_cycle_can_be_read_and_traced_by_name():
    rt = Runtime(dt=0.1)
    rt.eval("(define-signal x 1)")
    t = rt.trace(["cycle", "time", "dt"])
    rt.step(3)
    assert t.rows == [(0, 0.0, 0, 0.0, 0.1), (1, 0.1, 1, 0.1, 0.1), (2, 0.2, 2, 0.2, 0.1)]
    assert (rt.value("cycle"), rt.value("time"), rt.value("dt")) == (2, 0.2, 0.1)


def test_registers_hold_their_initial_value():
    assert trace("(define-register r 4)", ["r"], 3)["r"] == [4, 4, 4]


@pytest.mark.parametrize(
    ("src", "words"),
    [
        ("(define-signal p (previous cycle #f))", ["previous", "cycle", "number", "#f"]),
        ("(define-signal p (latch 1.5 (odd? cycle) #f))", ["latch", "#f"]),
        ("(define-signal p (integrator (odd? cycle) 0))", ["integrator", "bool"]),
        (
            "(define-input s (vector 1 2))\n(define-signal p (previous s 0))",
            ["previous", "s", "vector of 2", "scalar"],
        ),
        (
            "(define-input s (vector 1 2))\n(define-signal p (toggle (< s 1) #f))",
            ["toggle", "vector"],
        ),
    ],
)
def test_a_state_element_whose_input_does_not_fit_its_initial_value_is_refused(src, words):
    # SPEC §6 writes init in every signature; one of another type is a type clash
    with pytest.raises(LinkError) as e:
        Runtime().eval("\n" + src)
    for w in words:
        assert w in e.value.sentence()
    assert e.value.span is not None and e.value.span.line >= 2


def test_an_integrator_of_infinity_is_infinite_not_nan():
    rt = Runtime()
    rt.eval(
        "(define-input x 0.0)\n(define-input v (vector 0.0 1.0))\n(define-signal i (integrator x 0.0))\n"
        "(define-signal j (integrator v (vector 0.0 0.0)))"
    )
    rt.set_input("x", float("inf"))
    rt.set_input("v", [float("inf"), 1.0])
    rt.step(3)
    assert rt.value("i") == float("inf")
    assert rt.value("j").tolist() == [float("inf"), 0.02]

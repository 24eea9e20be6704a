"""A sleeping plan's code is skipped until its wake time (issue 28): the cycles a plan
takes are those of docs/plans.md whatever stops, starts, redefines or rewinds it while
it sleeps, and the same as the naive code, which tests every plan's deadline in every
cycle (the `sleep-wait` state kind without `asleep`), over random programs."""

from __future__ import annotations

import contextlib
import random

import pytest
from plans_helpers import run, steps

import grl.runtime.relinking as relinking
from grl import Runtime
from grl.compiler import assemble
from grl.compiler.change import Fallback
from grl.errors import GrlError
from grl.plans import vocabulary

PLAN = """(define-register r 0)
(define-plan (p) (set! r (+ r 1)) (sleep 50) (set! r (+ r 10)))
(start (p))
"""
# cycle 0: r := 1; 1: arm (deadline 60 ms); 2-5: sleeping; 6: 60 >= 60, move on;
# 7: r := 11, the plan completes (r is 11 and p clear from cycle 8)


@contextlib.contextmanager
def naive():
    """The plan code as it was: no wake time, every sleep's deadline tested every cycle."""
    kind = vocabulary.KINDS["sleep-wait"]
    vocabulary.KINDS["sleep-wait"] = kind._replace(asleep=False)
    try:
        yield
    finally:
        vocabulary.KINDS["sleep-wait"] = kind


def test_a_sleep_lasts_its_cycles_and_the_code_says_where_it_is_skipped():
    got = run(PLAN, ["r", "p"], 11)
    assert got["r"] == [0, 1, 1, 1, 1, 1, 1, 1, 11, 11, 11]
    assert got["p"] == [True] * 8 + [False] * 3
    rt = Runtime(dt=0.01)
    rt.eval(PLAN)
    guard = [x for x in rt.generated_source().splitlines() if "awake, or stopped" in x]
    assert len(guard) == 1 and guard[0].strip().startswith("if __now >= __st[")
    assert "# p: awake, or stopped" in guard[0]


def test_a_plan_stopped_in_its_sleep_and_started_again_before_the_deadline_starts_over():
    rt = Runtime(dt=0.01)
    rt.eval(PLAN)
    first = steps(rt, ["r"], 4)  # 0: r := 1, 1: arm, 2-3: sleeping
    rt.stop("p")
    stopped = steps(rt, ["r", "p"], 2)  # goes idle in cycle 4
    assert rt.plan_state("p") == "p: idle"
    rt.start("p")  # well before the old deadline (60 ms): from its entry
    again = steps(rt, ["r"], 10)
    assert first["r"] == [0, 1, 1, 1] and stopped["r"] == [1, 1]
    # 6: r := 2; 7: arm at 70 ms (deadline 120); 8-11 sleeping; 12 moves on; 13: r := 12
    assert again["r"] == [1, 2, 2, 2, 2, 2, 2, 2, 12, 12]


def test_a_stop_and_a_start_between_two_cycles_let_the_sleep_go_on():
    rt = Runtime(dt=0.01)
    rt.eval(PLAN)
    steps(rt, ["r"], 4)
    rt.stop("p")
    rt.start("p")  # the plan never sees its trigger clear
    got = steps(rt, ["r"], 7)
    assert got["r"] == [1, 1, 1, 1, 11, 11, 11]  # as if nothing happened: r := 11 in 7


def test_another_plan_stopping_and_starting_a_sleeping_plan():
    src = PLAN.replace("(start (p))", "") + (
        "(define-plan (boss) (start (p)) (sleep 20) (stop p) (start (p)))\n(start (boss))\n"
    )
    # boss: 0 start p; 1 arm; 2, 3 sleep; 4 stop p; 5 start p
    # p: 1 r := 1; 2 arm; 3, 4 sleeping; 5 idle (stopped); 6 its entry again: r := 2 ...
    got = run(src, ["r", "p"], 9)
    assert got["r"] == [0, 0, 1, 1, 1, 1, 1, 2, 2]
    assert got["p"] == [False, True, True, True, True, False, True, True, True]


def test_a_sleep_goes_on_across_a_redefinition_of_something_else():
    src = PLAN + "(define-action (a) (terminate-when #t) 0)\n"
    rt = Runtime(dt=0.01)
    rt.eval(src)
    got = steps(rt, ["r"], 4)["r"]
    rt.eval("(define-action (a) (terminate-when #f) 1)")  # p sleeps on, same deadline
    got += steps(rt, ["r"], 6)["r"]
    assert got == [0, 1, 1, 1, 1, 1, 1, 1, 11, 11]


def test_a_plan_redefined_while_it_sleeps_starts_at_its_entry_with_a_wake_time_anew():
    rt = Runtime(dt=0.01)
    rt.eval(PLAN)
    got = steps(rt, ["r"], 4)["r"]  # sleeping until 60 ms
    rt.eval("(define-plan (p) (set! r (+ r 100)) (sleep 500) (set! r 0))")
    got += steps(rt, ["r"], 6)["r"]
    assert got == [0, 1, 1, 1, 1, 101, 101, 101, 101, 101]
    assert rt.plan_state("p").startswith("p: sleeping")


def _refuse(linker, table):
    raise Fallback("full relinks only")


def small_groups(monkeypatch) -> None:
    """Small chunk and group functions, so that a short program's redefinition of a plan
    takes the incremental path (as tests/compiler/test_incremental.py's `chunks`)."""
    monkeypatch.setattr(assemble, "CHUNK", 3)
    monkeypatch.setattr(assemble, "ECHUNK", 12)


@pytest.mark.parametrize("path", ["incremental", "full"])
def test_a_plan_with_two_sleeps_redefined_in_the_second_starts_at_its_entry(path, monkeypatch):
    small_groups(monkeypatch)
    rt = Runtime(dt=0.01)
    rt.eval("(define-register r 0)\n")
    rt.eval("(define-plan (p) (sleep 10) (set! r 1) (sleep 500) (set! r 0))\n(start (p))")
    got = steps(rt, ["r"], 6)["r"]  # 0 arm; 1 move on; 2 r := 1; 3 arm until 530 ms
    assert rt.plan_state("p").startswith("p: sleeping")
    if path == "full":  # the runtime's relink refuses: the full relink (as tests/compiler)
        monkeypatch.setattr(relinking, "relink", _refuse)
    rt.eval("(define-plan (p) (set! r (+ r 5)) (sleep 20) (set! r 7) (sleep 30))")
    assert bool(rt.step_function.incremental) == (path == "incremental")
    got += steps(rt, ["r"], 6)["r"]
    # 6: r := 6; 7 arm until 90 ms; 8 stays; 9 moves on; 10 r := 7
    assert got == [0, 0, 0, 1, 1, 1, 1, 6, 6, 6, 6, 7]


def test_rewinding_into_a_sleep_runs_it_again_cycle_for_cycle():
    rt = Runtime(dt=0.01)
    rt.keep_history(10.0)
    rt.eval(PLAN)
    first = steps(rt, ["r"], 11)["r"]
    rt.rewind(7)  # to cycle 4, in the middle of the sleep
    assert rt.plan_state("p").startswith("p: sleeping")
    assert steps(rt, ["r"], 7)["r"] == first[4:]
    rt.rewind(10)  # to cycle 1: the sleep not armed yet
    assert steps(rt, ["r"], 10)["r"] == first[1:]


def test_a_wait_on_an_input_that_changes_only_sometimes():
    rt = Runtime(dt=0.01)
    rt.eval(
        "(define-input k 0)\n(define-register r 0)\n"
        "(define-plan (p) (while #t (wait (> k 3)) (set! r (+ r 1)) (sleep 20)))\n"
        "(start (p))"
    )
    got = []
    for k in [0, 0, 5, 5, 5, 5, 5, 1, 1, 1, 7, 7, 7, 7, 7, 7, 7]:
        rt.set_input("k", k)
        got += steps(rt, ["r"], 1)["r"]
    # 2: k > 3, pass; 3: r := 1; 4 arm; 5, 6 sleep; 7 moves on (k is 1); waits to 10
    assert got == [0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 2]


@pytest.mark.parametrize("ms, cycles", [(0, 2), (-5, 2), (10, 2), (15, 3), (1e9, 40)])
def test_sleeps_of_every_length(ms, cycles):
    src = f"(define-plan (p) (sleep {ms}))\n(start (p))"
    got = run(src, ["p"], 40)["p"]
    assert got.count(True) == min(cycles, 40)


# --- against the naive code, over random programs ------------------------------------


def _body(rng: random.Random, i: int, n: int) -> str:
    forms = []
    for _ in range(rng.randint(1, 5)):
        x = rng.random()
        if x < 0.35:
            forms.append(f"(sleep {rng.choice([0, 5, 10, 20, 25, 47.5, -3, 60])})")
        elif x < 0.55:
            forms.append(f"(set! r{i} (+ r{i} 1))")
        elif x < 0.65:
            forms.append(f"(wait (> k {rng.randint(0, 4)}))")
        elif x < 0.75:
            forms.append(f"(a{i} {rng.randint(1, 4)})")
        elif x < 0.85:
            forms.append(f"(start (p{rng.randrange(n)}))")
        elif x < 0.95:
            forms.append(f"(stop p{rng.randrange(n)})")
        else:
            forms.append(f"(when (> r{i} 2) (sleep 15) (set! r{i} 0))")
    inner = " ".join(forms)
    return f"(while #t {inner})" if rng.random() < 0.7 else inner


def _plan(rng: random.Random, i: int, n: int) -> str:
    return f"(define-plan (p{i}) {_body(rng, i, n)})\n"


def _program(rng: random.Random, n: int) -> str:
    out = ["(define-input k 0)\n"]
    for i in range(n):
        out.append(f"(define-register r{i} 0)\n")
        out.append(
            f"(define-action (a{i} (d 0)) (terminate-when (>= (true-time (running? a{i})) "
            f"(* d 0.01))) 0)\n"
        )
    out += [_plan(rng, i, n) for i in range(n)]
    out += [f"(start (p{i}))\n" for i in range(n) if rng.random() < 0.7]
    return "".join(out)


def _seen(rt: Runtime, n: int) -> list:
    out: list = [rt.cycle]
    for i in range(n):
        try:
            out.append(rt.value(f"r{i}"))
        except GrlError as e:  # no cycle run yet
            out.append(str(e))
        out += [rt.running(f"p{i}"), rt.plan_state(f"p{i}")]
    return out


@pytest.mark.parametrize("seed", range(12))
def test_random_programs_run_as_the_naive_code_does(seed, monkeypatch):
    if seed % 2:  # a plan's redefinition: the incremental path
        small_groups(monkeypatch)
    rng = random.Random(seed)
    n = rng.randint(1, 4)
    dt = rng.choice([0.01, 0.005, 0.02])
    program = _program(rng, n)
    fast, slow = Runtime(dt=dt), Runtime(dt=dt)
    for rt in (fast, slow):
        rt.keep_history(5.0)
    fast.eval(program)
    with naive():
        slow.eval(program)
    if "(sleep" in program:
        assert "awake, or stopped" in fast.generated_source()
        assert "awake, or stopped" not in slow.generated_source()
    for step in range(150):
        x = rng.random()
        if x < 0.06:
            name = f"p{rng.randrange(n)}"
            for rt in (fast, slow):
                rt.stop(name)
        elif x < 0.12:
            name = f"p{rng.randrange(n)}"
            for rt in (fast, slow):
                rt.start(name)
        elif x < 0.2:
            k = rng.randint(0, 5)
            for rt in (fast, slow):
                rt.set_input("k", k)
        elif x < 0.23:
            text = _plan(rng, rng.randrange(n), n)
            fast.eval(text)
            with naive():
                slow.eval(text)
        elif x < 0.26 and fast.cycle > 3:
            back = rng.randint(1, 3)
            for rt in (fast, slow):
                rt.rewind(back)
        else:
            for rt in (fast, slow):
                rt.step()
        assert _seen(fast, n) == _seen(slow, n), (seed, step, program)


@pytest.mark.slow
def test_a_plan_that_has_woken_runs_when_time_starts_again_from_zero():
    # rt.run(hz=...) counts its time from its own start: after 0.6 s of simulated
    # steps the plan has woken (at 0.5 s) and waits for go; in real time from 0 it
    # must still see go at once, as the naive code does
    src = "(define-input go #f)\n(define-register r 0)\n"
    src += "(define-plan (p) (sleep 500) (wait go) (set! r 1))\n(start (p))"
    got = []
    for ctx in (contextlib.nullcontext(), naive()):
        rt = Runtime(dt=0.01)
        with ctx:
            rt.eval(src)
        rt.step(60)
        assert rt.plan_state("p").startswith("p: waiting")
        rt.set_input("go", True)
        rt.run(cycles=5, hz=100)
        got.append(rt.value("r"))
    assert got == [1, 1]

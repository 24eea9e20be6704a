"""The runtime's history (issue 26): every past cycle computed again exactly, through the
public API: `Runtime.keep_history`, `History.at`/`why`/`whatif`, `Runtime.rewind`, and the
simulator's `Simulation.rewind`, checked against traces of the same runs."""

from __future__ import annotations

from pathlib import Path

import pytest

from grl import GrlError, Runtime
from grl.reader import write_string
from grl.sim import Simulation, load_world

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

COUNTER = """
(define-input x 1.0)
(define-register r 0)
(define-plan (count) (while #t (set! r (+ r 1)) (sleep 0.1)))
(define-signal y (* x r))
(define-output out (+ y 0.5))
(start (count))
"""


def counter(seconds: float = 10.0) -> Runtime:
    rt = Runtime(dt=0.05)
    rt.eval(COUNTER)
    rt.keep_history(seconds)
    return rt


def run(rt: Runtime, cycles: range, names=("y", "r", "out")) -> list[tuple]:
    rows = []
    for i in cycles:
        rt.set_input("x", float(i % 7))
        rt.step()
        rows.append((rt.cycle - 1, *(rt.value(n) for n in names)))
    return rows


def test_every_value_of_the_history_is_the_value_that_cycle_had_live():
    rt = counter()
    rows = run(rt, range(60))
    h = rt.history
    assert h.span() == (0, 59)
    for cycle, y, r, out in rows:
        assert (h.at(cycle, "y"), h.at(cycle, "r"), h.at(cycle, "out")) == (y, r, out)
        assert h.at(cycle, "(+ y r)") == y + r  # an expression over the signals
        assert h.at(cycle, "cycle") == cycle
    assert h.at(-1, "out") == rows[-2][3]  # -K: K cycles before the last


def test_a_cycle_out_of_the_history_names_the_range_kept():
    rt = counter(seconds=1.0)  # 20 cycles at dt 0.05
    run(rt, range(50))
    assert rt.history.span() == (30, 49)
    with pytest.raises(
        GrlError, match=r"cycle 3 is not in the history \(it keeps cycles 30 to 49\)"
    ):
        rt.history.at(3, "y")
    with pytest.raises(GrlError, match="no signal named nosuch at cycle 40"):
        rt.history.at(40, "nosuch")


def test_an_older_programs_cycles_are_computed_with_that_program():
    rt = counter()
    before = run(rt, range(10))
    rt.eval("(define-signal y (* 100 x r))")
    after = run(rt, range(10, 20))
    h = rt.history
    assert [h.at(c, "y") for c, *_ in before] == [y for _, y, _, _ in before]
    assert [h.at(c, "y") for c, *_ in after] == [y for _, y, _, _ in after]
    assert after[-1][1] == 100 * (19 % 7) * after[-1][2]


def test_the_history_stays_within_its_bound_over_a_hundred_thousand_cycles():
    rt = Runtime(dt=0.01)
    rt.eval("(define-input x 1.0)\n(define-register r 0)\n(define-signal y (+ x 1))")
    rt.keep_history(2.0)  # 200 cycles
    rt.step(100_000)
    h = rt.history
    assert len(h.frames) == h.capacity == 200
    assert h.span() == (99_800, 99_999)
    assert h.memory() < 200 * 2_000  # a small frame: bounded bytes per cycle


def test_rewind_then_the_same_program_gives_the_same_cycles_again():
    rt = counter()
    rows = run(rt, range(40))
    assert rt.rewind(15) == 25
    assert rt.cycle == 25 and rt.value("r") == rows[24][2]
    assert run(rt, range(25, 40)) == rows[25:]


def test_rewind_is_refused_beyond_the_history():
    rt = counter(seconds=1.0)
    run(rt, range(30))
    with pytest.raises(
        GrlError, match="cannot rewind 25 cycles to cycle 5: the history keeps cycles 10 to 29"
    ):
        rt.rewind(25)
    assert rt.cycle == 30  # nothing changed


def test_rewind_across_a_redefinition_runs_the_new_program_from_that_state():
    rt = counter()
    rows = run(rt, range(30))
    rt.eval("(define-signal y (* 3 x r))")
    run(rt, range(30, 35))
    assert rt.rewind(10) == 25
    assert rt.value("r") == rows[24][2]  # what cycle 24 computed, as value() shows it
    again = run(rt, range(25, 30))
    # the state is cycle 25's (the plan's counter r), the program the redefined one
    assert [r for _, _, r, _ in again] == [r for _, _, r, _ in rows[25:30]]
    assert [y for _, y, _, _ in again] == [
        3 * (i % 7) * r for i, (_, _, r, _) in zip(range(25, 30), again)
    ]


def test_the_simulator_rewinds_the_world_too_noise_and_all():
    from grl.sim.noise import noise_model

    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / "wander.grl"))
    sim = Simulation(rt, load_world("cluttered"), noise=noise_model(""), seed=4)
    sim.keep_history(30.0)

    def cycle() -> tuple:
        sim.step()
        r = sim.robot
        return (
            rt.cycle - 1,
            r.x,
            r.y,
            r.heading,
            r.odometer,
            tuple(rt.value("sonar")),
            rt.value("base"),
        )

    rows = [cycle() for _ in range(200)]
    assert sim.rewind(60) == 140
    assert (sim.robot.x, sim.robot.y) == rows[139][1:3]
    again = [cycle() for _ in range(60)]
    assert again == rows[140:]  # the same poses, sonar readings (noise too) and commands


def test_whatif_with_the_same_program_finds_no_difference_and_with_a_change_the_first():
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / "wander.grl"))
    sim = Simulation(rt, load_world("cluttered"))
    sim.keep_history(30.0)
    for _ in range(300):
        sim.step()
    same = rt.history.whatif()
    assert same.differs_at is None and same.first == 0 and same.last == 299
    assert same.lines()[-1] == "no difference: every output is the same in every cycle"
    blocked = [c for c in range(300) if rt.history.at(c, "blocked?")]
    rt.eval("(define-signal avoid (behavior blocked? (rt-vector away 0.0)))")
    changed = rt.history.whatif()
    # the changed avoid moves base only while it drives: the first blocked cycle in
    # which escape (the bumper) does not take over
    first = next(c for c in blocked if not rt.history.at(c, "bumper"))
    assert changed.differs_at == first
    assert changed.largest["base"] == 80.0
    assert "avoid" in changed.signals and "base" in changed.signals
    assert "open-loop" in changed.lines()[0]


def test_why_names_the_arbitrations_winner_and_its_rule():
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / "wander.grl"))
    sim = Simulation(rt, load_world("cluttered"))
    sim.keep_history(30.0)
    for _ in range(100):
        sim.step()
    h = rt.history
    for c in range(100):
        text = "\n".join(h.why("base", c))
        bumper, blocked = h.at(c, "bumper"), h.at(c, "blocked?")
        winner = "escape" if bumper else "avoid" if blocked else "wander"
        assert f"{winner} won: the first active of (escape avoid wander)" in text, text
        assert text.startswith(f"base = {write_string(h.at(c, 'base'))} at cycle {c}\n")
        assert (
            f"escape: {'active' if bumper else 'inactive'} (activation {'#t' if bumper else '#f'})"
            in text
        )


def test_why_of_a_plan_says_where_it_is_and_since_when():
    rt = counter()
    rt.eval("(define-plan (waiter) (wait (> x 5)) (set! r 100))\n(start (waiter))")
    running = []
    for i in range(30):  # x is 6 at cycles 6, 13, 20, 27
        run(rt, range(i, i + 1))
        running.append(rt.running("waiter"))
    stopped = running.index(False)  # the first cycle after which it was not running
    h = rt.history
    assert h.why("count")[0] == "count: plan, running after cycle 29 (since cycle 29)"
    assert h.why("count")[1].strip() == h.plan_state(29, "count")  # it moves every cycle
    assert h.why("waiter", 3) == [
        "waiter: plan, running after cycle 3 (since cycle 0)",
        f"  {h.plan_state(3, 'waiter')}",
        "  (the history begins at cycle 0)",
    ]
    assert stopped > 6 and all(running[:stopped]) and not any(running[stopped:])
    assert h.why("waiter", 10)[0] == (
        f"waiter: plan, not running after cycle 10 (since cycle {stopped})"
    )


def test_an_input_that_defines_no_signal_keeps_the_step_function():
    rt = counter()
    run(rt, range(5))
    step, generation = rt.step_function, rt.generation
    assert rt.eval("(+ 1 2)") == 3
    rt.eval("(define (helper x) (* x 2))")  # a Scheme procedure, not a signal
    assert rt.step_function is step and rt.generation == generation
    rt.eval("(stop count)")  # a request, written into the same program's state
    assert rt.step_function is step and not rt.running("count")
    rt.eval("(start (count))")
    assert rt.step_function is step and rt.running("count")
    run(rt, range(5, 8))
    assert {f.step for f in list(rt.history.frames)} == {step}  # one program in the history
    rt.eval("(define-signal y (* 2 x r))")
    assert rt.step_function is not step and rt.generation == generation + 1

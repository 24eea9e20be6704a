"""SPEC §8.3 and §10: starting and stopping plans from the host and at top level,
`running`, readable plan states, a failing plan state, the generated code, and
`grl run --trace` on a plan."""

from __future__ import annotations

import pytest
from plans_helpers import F, T, run, steps

from grl import Runtime
from grl.errors import RunError


def test_top_level_start_acts_from_cycle_0_when_nothing_has_run():
    t = run(
        """
(define-register r 0)
(define-plan (p (x 1) y) (set! r (+ x y)))
(start (p 3 4))""",
        ["p", "r"],
        3,
    )
    assert t["p"] == [T, F, F]
    assert t["r"] == [0, 7, 7]


def test_top_level_start_and_stop_act_from_the_next_cycle():
    rt = Runtime()
    rt.eval("(define-register r 0)\n(define-plan (p (x 0)) (set! r x) (wait #f))")
    first = steps(rt, ["p"], 2)
    rt.eval("(start (p 10))")
    assert rt.running("p")
    second = steps(rt, ["p", "r"], 3)
    rt.eval("(stop p)")
    third = steps(rt, ["p", "r"], 2)
    assert first["p"] == [F, F]
    assert second["p"] == [T, T, T]
    assert second["r"] == [0, 10, 10]
    assert third["p"] == [F, F]


def test_host_start_stop_and_running():
    rt = Runtime()
    rt.eval("""
(define-action (a (x 0)) x)
(define-signal mv (motor-vector a))
(define-plan (p) (wait #f))""")
    steps(rt, ["mv"], 1)
    assert not rt.running("a") and not rt.running("p")
    rt.start("a", 4)
    rt.start("p")
    assert rt.running("a") and rt.running("p")  # as committed now: for the next cycle
    t = steps(rt, ["a", "mv", "p"], 2)
    assert t["mv"] == [4, 4]
    assert t["p"] == [T, T]
    rt.start("a", 6)  # re-triggering overwrites the arguments
    assert steps(rt, ["mv"], 1)["mv"] == [6]
    rt.stop("a")
    rt.stop("a")  # no-op when not running
    rt.stop("p")
    t = steps(rt, ["p", "mv"], 1)
    assert not rt.running("a") and not rt.running("p")
    assert t["p"] == [F]
    assert rt.plan_state("p") == "p: idle"


def test_plan_state_describes_where_each_plan_is():
    rt = Runtime()
    rt.eval("""
(define-action (drive (d 0)) (terminate-when (>= cycle 3)) d)
(define-plan (patrol)
  (let ((i 0))
    (while (< i 2)
      (drive 10)
      (sleep 30)
      (set! i (+ i 1)))))
(start (patrol))""")
    assert rt.plan_state("patrol") == "patrol: starting at its entry"
    seen = []
    for _ in range(14):
        rt.step()
        seen.append(rt.plan_state("patrol"))
    # what comes next after each cycle: 0 binds i; 1 tests; 2 fires drive; 3 waits
    # (drive terminates in cycle 3); 4 sees it clear; 5 arms the sleep (50 + 30 ms);
    # 6-7 sleep; 8 the deadline is reached; 9 sets i; 10 tests again ...
    assert seen == [
        "patrol: testing the loop (while loop, line 5)",
        "patrol: calling drive (while loop, line 6)",
        "patrol: waiting for drive (while loop, line 6)",
        "patrol: waiting for drive (while loop, line 6)",
        "patrol: starting to sleep (while loop, line 7)",
        "patrol: sleeping (while loop, line 7)",
        "patrol: sleeping (while loop, line 7)",
        "patrol: sleeping (while loop, line 7)",
        "patrol: setting i (while loop, line 8)",
        "patrol: testing the loop (while loop, line 5)",
        "patrol: calling drive (while loop, line 6)",
        "patrol: waiting for drive (while loop, line 6)",
        "patrol: waiting for drive (while loop, line 6)",
        "patrol: starting to sleep (while loop, line 7)",
    ]


def test_a_plan_waiting_in_its_entry_state_says_so():
    rt = Runtime()
    rt.eval("(define-plan (p) (wait #f))\n(start (p))")
    rt.step()
    assert rt.plan_state("p") == "p: waiting (line 1)"


def test_a_failing_plan_state_commits_nothing_and_is_located():
    rt = Runtime()
    log = []
    rt.define("note", lambda: log.append(rt.cycle))
    rt.eval("""
(define-register r 0)
(define-plan (p)
  (set! r 1)
  (scheme (note) (error "boom" 1)))
(start (p))""")
    rt.step()
    with pytest.raises(RunError) as info:
        rt.step()
    e = info.value
    assert "p: running Scheme code (line 5)" in e.sentence() and "boom" in e.sentence()
    assert (e.span.line, e.span.col) == (5, 3)
    assert rt.cycle == 1 and rt.plan_state("p") == "p: running Scheme code (line 5)"
    rt.eval("(define-plan (p) (set! r 2))")  # fix it: the same cycle runs again
    t = steps(rt, ["r", "p"], 2)
    assert t["r"] == [1, 2]
    assert t["p"] == [T, F]


def test_plan_states_are_generated_into_the_step_function():
    rt = Runtime()
    rt.eval("""
(define-register r 0)
(define-action (a) (terminate-when #t) 0)
(define-plan (p) (a) (set! r 1))""")
    src = rt.generated_source()
    assert "# plan p" in src and "# action a" in src
    assert "p: waiting for a (line 4)" in src
    assert "p: calling a (line 4)" in src
    assert "p: setting r (line 4)" in src


def test_grl_run_traces_the_worked_example(grl_cli, tmp_path):
    src = tmp_path / "example.grl"
    src.write_text("""
(define-register r 0)
(define-action (a) (terminate-when #t) 0)
(define-plan (p) (a) (set! r 1))
(define-signal ra (running? a))
(start (p))
""")
    r = grl_cli("run", str(src), "--cycles", "5", "--trace", "p,ra,r")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        "cycle,time,p,ra,r",
        "0,0.0,#t,#f,0",
        "1,0.05,#t,#t,0",
        "2,0.1,#t,#f,0",
        "3,0.15,#t,#f,0",
        "4,0.2,#f,#f,1",
    ]


def test_grl_check_reports_a_recursive_plan_with_its_location(grl_cli, tmp_path):
    src = tmp_path / "loop.grl"
    src.write_text("\n(define-plan (p) (q))\n(define-plan (q)\n  (p))\n")
    r = grl_cli("check", str(src))
    assert r.returncode != 0
    assert f"{src}:4:3" in r.stderr
    assert "q -> p -> q" in r.stderr


def test_a_host_stop_and_start_between_two_cycles_cancel_out():
    # the plan never sees its trigger clear in a cycle: it goes on where it was
    rt = Runtime()
    rt.eval(
        "(define-register r 0)\n(define-plan (p) (wait (>= cycle 3)) (set! r cycle))\n(start (p))"
    )
    steps(rt, ["p"], 2)
    rt.stop("p")
    rt.start("p")
    t = steps(rt, ["p", "r"], 4)
    assert t["p"] == [T, T, T, F]
    assert t["r"] == [0, 0, 0, 4]  # the wait passed in cycle 3, the set! ran in 4


def test_the_example_of_docs_plans_md():
    rt = Runtime()
    rt.eval("""
(define-input odometer 0.0)
(define-action (drive-until (target 0.0))
  (terminate-when (>= odometer target))
  (rt-vector 0.0 300.0))
(define-plan (patrol (laps 2))
  (let ((i 0))
    (while (< i laps)
      (drive-until (+ odometer 1000.0))
      (sleep 500)
      (set! i (+ i 1)))))
(start (patrol 3))""")
    rt.step(3)
    assert rt.plan_state("patrol") == "patrol: waiting for drive-until (while loop, line 9)"
    odometer = 0.0
    while rt.running("patrol") and rt.cycle < 1000:
        odometer += 100.0  # 100 mm per cycle: 10 cycles per drive
        rt.set_input("odometer", odometer)
        rt.step()
    # per lap about 10 cycles of driving and 51 of sleep: 3 laps well within 300
    assert not rt.running("patrol") and rt.cycle < 300

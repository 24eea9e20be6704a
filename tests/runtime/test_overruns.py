"""Issue 23, "Overruns are told": a real-time cycle that takes longer than its period is
told once per program and rate, naming the signal that cost most; every one is counted;
finding the culprit commits nothing and runs no Scheme twice.

These run real-time loops of a few cycles (`Runtime.run(hz=...)`), so they are slow
tests; what they assert is what was told, never how long anything took."""

from __future__ import annotations

import logging
import re

import pytest

from grl import Runtime

pytestmark = pytest.mark.slow

HEAVY = """
(define-input big (make-vector 1000000 1.0))
(define-input front 3000.0)
(define-signal near (< front 500))
(define-signal bs (vector-reduce + 0 big))
(define-signal speed (if near 0.0 300.0))
"""
"""The issue's program: a million-element sum, a few milliseconds a cycle, which a
5 kHz rate cannot hold."""

TOLD = re.compile(r"^cycle (\d+) took ([\d.]+) ms at 5000 Hz: most of it in (\S+)$")


def told_by(rt: Runtime) -> list:
    out: list = []
    rt.on_overrun(out.append)
    return out


def test_an_overrun_is_told_once_with_the_signal_that_cost_most():
    rt = Runtime()
    rt.eval(HEAVY)
    told = told_by(rt)
    rt.run(cycles=5, hz=5000)
    assert len(told) == 1  # once, however many cycles overran
    m = TOLD.match(str(told[0]))
    assert m is not None, str(told[0])
    assert m.group(3) == "bs"
    assert told[0].culprit == "bs" and told[0].hz == 5000 and told[0].share >= 0.5
    assert rt.overruns.count >= 1 and rt.overruns.told == told[0]
    assert rt.overruns.last.cycle >= told[0].cycle
    assert rt.hz is None  # the run's rate was for the run only


def test_the_culprit_is_found_in_a_chunked_program_and_a_plan():
    # many signals (the step function in chunks and groups) and a plan whose state reads
    # the heavy one: the culprit is still named by its signal
    lines = [HEAVY, "(define-register total 0)"]
    lines += [f"(define-signal s{i} (+ front {i}))" for i in range(600)]
    lines += [
        "(define-signal prod (vector-reduce * 1 (make-vector 10 2)))",
        "(define-plan (count) (while #t (set! total (+ total 1))))",
        "(start (count))",
    ]
    rt = Runtime()
    rt.eval("\n".join(lines))
    told = told_by(rt)
    rt.run(cycles=3, hz=5000)
    assert [o.culprit for o in told] == ["bs"]


def test_the_second_run_commits_nothing():
    # a pure program's overrun cycle is computed again to time its signals: the state
    # afterwards is what the cycles alone make
    program = HEAVY + "(define-signal n (previous (+ n 1) 0))\n(define-signal i (integrator 1 0.0))"
    rt = Runtime()
    rt.eval(program.replace("(define-signal n", "(define-signal n)\n(define-signal n", 1))
    told = told_by(rt)
    rt.run(cycles=4, hz=5000)
    assert told and told[0].culprit == "bs"
    rt.step()
    assert rt.value("n") == 4  # 0, 1, 2, 3 in the real-time cycles, 4 now
    assert rt.cycle == 5


def test_scheme_that_runs_in_a_cycle_is_not_run_twice():
    # a lifted procedure (and so anything calling Scheme) may have side effects: the
    # cycle after the overrun, which runs anyway, is the one measured
    calls: list[float] = []

    def slow(x: float) -> float:
        calls.append(x)
        total = 0.0
        for k in range(200_000):  # a few tens of milliseconds of Python
            total += k * x
        return total

    rt = Runtime()
    rt.define("slow", slow)
    rt.eval(
        HEAVY.replace("(vector-reduce + 0 big)", "0.0") + "(define-signal work ((lift slow) front))"
    )
    told = told_by(rt)
    rt.run(cycles=4, hz=5000)
    assert len(calls) == 4  # once a cycle
    assert [o.culprit for o in told] == ["work"]
    assert str(told[0]).endswith("most of it in work (measured in the next cycle)")


def test_a_new_program_is_told_again_and_a_new_rate_too():
    rt = Runtime()
    rt.eval(HEAVY)
    told = told_by(rt)
    rt.run(cycles=2, hz=5000)
    rt.run(cycles=2, hz=5000)  # the same program at the same rate: not told again
    assert len(told) == 1
    rt.run(cycles=2, hz=10000)
    assert len(told) == 2 and told[1].hz == 10000
    rt.eval("(+ 1 2)")  # relinks, but defines nothing: the same program
    rt.run(cycles=2, hz=10000)
    assert len(told) == 2
    rt.eval("(define-signal speed (if near 0.0 200.0))")  # a redefinition: a new program
    rt.run(cycles=2, hz=10000)
    assert len(told) == 3 and told[2].culprit == "bs"


def test_a_host_loop_says_its_rate_and_plain_steps_are_not_timed():
    rt = Runtime()
    rt.eval(HEAVY)
    told = told_by(rt)
    rt.step(2)  # simulated time: no period to overrun
    assert not told and rt.overruns.count == 0
    rt.real_time(5000)  # a host's own loop (the REPL's) calls step()
    rt.step(2)
    assert [o.culprit for o in told] == ["bs"]
    rt.real_time(None)
    count = rt.overruns.count
    rt.step(2)
    assert rt.overruns.count == count


def test_an_overrun_of_the_host_is_not_blamed_on_a_signal():
    # the time went to an output callback, not to the program's signals
    import time

    rt = Runtime()
    rt.eval("(define-input front 3000.0)\n(define-output speed (if (< front 500) 0.0 300.0))")
    rt.on_output("speed", lambda v: time.sleep(0.05))
    told = told_by(rt)
    rt.run(cycles=2, hz=100)
    assert len(told) == 1 and told[0].culprit is None
    text = str(told[0])
    assert re.match(r"^cycle 0 took \d+ ms at 100 Hz, but its signals, computed again, took", text)
    assert "the time went elsewhere (the host's input sources or output callbacks" in text


def test_without_a_callback_it_is_a_warning_of_the_logger_grl(caplog):
    rt = Runtime()
    rt.eval(HEAVY)
    with caplog.at_level(logging.WARNING, logger="grl"):
        rt.run(cycles=2, hz=5000)
    warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 1 and TOLD.match(warnings[0]), warnings


def test_a_failing_callback_does_not_stop_the_run(caplog):
    rt = Runtime()
    rt.eval(HEAVY)

    def broken(o):
        raise RuntimeError("no display")

    rt.on_overrun(broken)
    with caplog.at_level(logging.WARNING, logger="grl"):
        stats = rt.run(cycles=3, hz=5000)
    assert stats["cycles"] == 3
    assert any("on_overrun callback" in r.getMessage() for r in caplog.records)


def test_real_time_refuses_a_bad_rate():
    rt = Runtime()
    with pytest.raises(ValueError, match="hz"):
        rt.real_time(0)


def test_grl_sim_realtime_tells_an_overrun_on_stderr(tmp_path):
    import subprocess
    import sys

    path = tmp_path / "heavy.grl"
    path.write_text(HEAVY + "(define-output base (rt-vector 0.0 speed))\n")
    r = subprocess.run(
        [sys.executable, "-m", "grl", "sim", str(path), "--realtime", "--dt", "0.0002"]
        + ["--cycles", "4"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    told = [line for line in r.stderr.splitlines() if line.startswith("cycle ")]
    assert len(told) == 1 and TOLD.match(told[0]), r.stderr
    assert "simulated 4 cycles" in r.stdout


def test_an_operator_a_host_added_is_not_run_twice():
    # a host's operator brings its own compute, the host's code: like a lifted procedure,
    # the cycle after the overrun is the one measured
    from grl.compiler import operators as ops

    calls: list[float] = []

    def slow_sum(x: float) -> float:
        calls.append(x)
        total = 0.0
        for k in range(200_000):  # a few tens of milliseconds of Python
            total += k * x
        return total

    ops.add(ops.Operator("slow-sum", (1, 1), ops.numeric("number"), compute=slow_sum))
    try:
        rt = Runtime()
        rt.eval(HEAVY.replace("(vector-reduce + 0 big)", "(slow-sum front)"))
        told = told_by(rt)
        rt.run(cycles=4, hz=5000)
    finally:
        ops.remove("slow-sum")
    assert len(calls) == 4  # once a cycle
    assert [o.culprit for o in told] == ["bs"]
    assert str(told[0]).endswith("most of it in bs (measured in the next cycle)")

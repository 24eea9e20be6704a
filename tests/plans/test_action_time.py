"""An action that knows how long it has been running (issue 16): the docs' own
example, `(true-time (running? go-to))`, lasts two seconds at every call."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from grl import Runtime
from grl.sim import Simulation, load_world

ROOT = Path(__file__).resolve().parents[2]


def runs_of(values: list[bool], times: list[float]) -> list[float]:
    """The lengths (in seconds) of the runs of true values."""
    out, start = [], None
    for v, t in zip(values, times):
        if v and start is None:
            start = t
        elif not v and start is not None:
            out.append(round(t - start, 6))
            start = None
    return out


def docs_redefinition() -> str:
    """The define-action typed at the prompt in docs/repl.md's transcript."""
    text = (ROOT / "docs" / "repl.md").read_text()
    m = re.search(r"grl> (\(define-action \(go-to.*?)\nredefined go-to\n", text, re.S)
    assert m, "docs/repl.md has no go-to redefinition"
    return "\n".join(line.removeprefix("...   ") for line in m.group(1).splitlines())


def test_the_docs_redefinition_turns_for_two_seconds_at_each_of_three_calls():
    rt = Runtime(dt=0.05)
    rt.load(str(ROOT / "examples" / "patrol.grl"))
    sim = Simulation(rt, load_world("arena"))
    sim.run(20)
    rt.eval(docs_redefinition(), "<repl-3>")
    trace = rt.trace(["go-to", "time"])
    sim.run(400)  # three calls of 2 s, each followed by the plan's 1 s sleep
    active = [b["activation-level"] for b in trace.column("go-to")]
    lengths = runs_of(active, trace.column("time"))
    assert len(lengths) >= 3
    for length in lengths[:3]:
        assert length == pytest.approx(2.05, abs=0.051)  # > 2.0 s, then one cycle to clear


def test_an_action_names_itself_in_its_clauses():
    rt = Runtime(dt=0.1)
    rt.eval("""
(define-register calls 0)
(define-action (turn)
  (terminate-when (> (true-time (running? turn)) 0.95))
  (rt-vector 0.5 0.0))
(define-plan (three) (turn) (set! calls (+ calls 1)) (turn) (set! calls (+ calls 1))
  (turn) (set! calls (+ calls 1)))
(start (three))
""")
    trace = rt.trace(["turn", "time"])
    rt.step(60)
    active = [b["activation-level"] for b in trace.column("turn")]
    assert runs_of(active, trace.column("time")) == [
        1.1,
        1.1,
        1.1,
    ]  # > 0.95 s at 1.0, cleared a cycle later
    assert rt.value("calls") == 3

"""The debugger's meta-commands through a session (issue 26): ,pause/,step, ,break,
,at, ,why, ,rewind and ,whatif on the simulator, each checked against a trace of the
same run (the values the cycles had live)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from grl.interactive import Session
from grl.reader import write_string

WANDER = str(Path(__file__).resolve().parents[2] / "examples" / "wander.grl")


@pytest.fixture
def s():
    out: list[str] = []
    session = Session(WANDER, "cluttered", write=out.append, run=False)
    session.out = out
    yield session
    session.close()


def said(s: Session, text: str) -> str:
    del s.out[:]
    s.handle(text)
    return "\n".join(s.out)


def live(s: Session, n: int, names: tuple[str, ...]) -> dict[int, tuple]:
    """Step n cycles one at a time, keeping each cycle's values as they were live."""
    rows = {}
    for _ in range(n):
        said(s, ",step")
        rows[s.rt.cycle - 1] = tuple(write_string(s.rt.value(x)) for x in names)
    return rows


def test_pause_holds_the_cycle_and_step_advances_exactly_k(s):
    said(s, ",step 5")
    assert s.rt.cycle == 5
    s.loop.resume()
    said(s, ",pause")
    held = s.rt.cycle
    x = s.sim.robot.x
    assert s.rt.cycle == held and s.sim.robot.x == x  # the world stands still too
    assert said(s, ",step 7").startswith(f"cycle {held + 7}")


def test_a_breakpoint_fires_at_the_first_cycle_it_is_true(s):
    trace = live(s, 200, ("blocked?",))
    first = min(c for c, (v,) in trace.items() if v == "#t")
    said(s, ",reset")
    assert said(s, ",break blocked?") == "break 1: blocked?"
    text = said(s, ",step 500")
    assert f"break 1: blocked? at cycle {first}" in text
    assert s.rt.cycle == first + 1  # paused after that cycle
    assert "break 1: blocked?" in s.toolbar()
    assert said(s, ",break") == "  break 1: blocked?"
    # it fires again when it becomes true again: the next rising edge of the trace
    rises = [c for c in range(first + 1, 200) if trace[c] == ("#t",) != trace[c - 1]]
    assert f"break 1: blocked? at cycle {rises[0]}" in said(s, ",step 500")
    assert s.rt.cycle == rises[0] + 1
    assert said(s, ",unbreak 1") == "removed break 1: blocked?"
    assert said(s, ",break") == "no breakpoints"


def test_a_breakpoint_that_does_not_link_or_is_not_boolean_is_refused(s):
    assert "unbound variable: nosuch" in said(s, ",break (< nosuch 3)")
    assert said(s, ",break front") == (
        "error: a breakpoint is a boolean signal: front is of type number"
    )
    assert said(s, ",break") == "no breakpoints"
    assert not any(n.startswith("%break") for n in s.completions())
    assert "%break" not in said(s, ",signals")


def test_at_equals_every_value_of_the_history(s):
    trace = live(s, 120, ("front", "base", "blocked?"))
    for c, (front, base, blocked) in trace.items():
        assert said(s, f",at {c} front") == f"front at cycle {c} = {front}"
        assert said(s, f",at {c} base") == f"base at cycle {c} = {base}"
        assert said(s, f",at {c} (not blocked?)") == (
            f"(not blocked?) at cycle {c} = {'#f' if blocked == '#t' else '#t'}"
        )
    assert said(s, ",at -1 front") == f"front at cycle 118 = {trace[118][0]}"


def test_at_out_of_the_history_names_the_range_kept():
    out: list[str] = []
    s = Session(WANDER, "cluttered", write=out.append, run=False, history=1.0)
    try:
        s.handle(",step 50")
        del out[:]
        s.handle(",at 3 front")
        assert out == ["error: cycle 3 is not in the history (it keeps cycles 30 to 49)"]
    finally:
        s.close()


def test_why_names_the_winner_the_trace_shows(s):
    trace = live(s, 150, ("bumper", "blocked?"))
    for c in (0, 60, 149, *(c for c, (_, b) in trace.items() if b == "#t")):
        bumper, blocked = trace[c]
        winner = "escape" if bumper == "#t" else "avoid" if blocked == "#t" else "wander"
        text = said(s, f",why base {c}")
        assert f"{winner} won: the first active of (escape avoid wander)" in text, text


def test_rewind_restores_pose_and_state_and_the_same_program_runs_the_same(s):
    names = ("base", "front", "away")
    first = live(s, 150, names)
    poses = {}
    said(s, ",reset")
    for _ in range(150):
        said(s, ",step")
        r = s.sim.robot
        poses[s.rt.cycle - 1] = (r.x, r.y, r.heading)
    assert said(s, ",rewind 40") == "rewound to cycle 110, paused: ,resume or ,step runs it again"
    assert (s.sim.robot.x, s.sim.robot.y, s.sim.robot.heading) == poses[109]
    again = live(s, 40, names)
    assert again == {c: first[c] for c in range(110, 150)}


def test_rewind_beyond_the_history_is_refused(s):
    said(s, ",step 10")
    assert said(s, ",rewind 50") == (
        "error: cannot rewind 50 cycles to cycle -40: the history keeps cycles 0 to 9"
    )


def test_whatif_with_the_program_unchanged_and_changed(s):
    trace = live(s, 300, ("blocked?", "bumper"))
    text = said(s, ",whatif")
    assert text.splitlines()[-1] == "no difference: every output is the same in every cycle"
    s.handle("(define-signal avoid (behavior blocked? (rt-vector away 0.0)))")
    text = said(s, ",whatif")
    first = min(c for c, (b, bump) in trace.items() if b == "#t" and bump == "#f")
    assert f"the outputs first differ at cycle {first}" in text
    assert re.search(r"base: differs in \d+ of 300 cycles, by at most 80", text)
    assert "open-loop on the recorded inputs" in text


CORNER = """\
(define-input sonar (make-vector 16 3000.0))
(define-input bumper #f)
(define-signal front (vector-min (vector-region-circular sonar 15 3)))
(define-signal avoid (behavior (< front 10) (rt-vector 1.0 0.0)))   ; too late: 10 mm
(define-signal drive (behavior #t (rt-vector 0.0 400.0)))
(define-output base (motor-vector (behavior-or avoid drive)))
"""


def test_the_worked_session_of_docs_repl_md(tmp_path):
    doc = (Path(__file__).resolve().parents[2] / "docs" / "repl.md").read_text()
    assert CORNER in doc  # the program shown
    program = tmp_path / "corner.grl"
    program.write_text(CORNER)
    out: list[str] = []
    s = Session(str(program), "arena", write=out.append, run=False)
    s.out = out
    try:
        for text in (
            ",break bumper",
            ",step 2000",
            ",why base",
            ",at -20 front",
            ",rewind 20",
            "(define-signal avoid (behavior (< front 300) (rt-vector 1.0 0.0)))",
            ",whatif 2",
        ):
            answer = said(s, text).splitlines()
            if text == ",why base":  # the doc shows the tree's top and the winner's line
                answer = answer[:6] + [line for line in answer if "drive:" in line]
            for line in answer:
                assert line in doc, (text, line)
        assert "running at 20 Hz from cycle 87" in said(s, ",resume")
    finally:
        s.close()


# --- what the review found (each failed before its fix) ---------------------------------


def test_rewind_to_the_oldest_cycle_kept():
    out: list[str] = []
    s = Session(WANDER, "cluttered", write=out.append, run=False, history=0.25)  # 5 cycles
    s.out = out
    try:
        said(s, ",trace front")
        said(s, ",step 10")
        assert said(s, ",rewind 5") == "rewound to cycle 5, paused: ,resume or ,step runs it again"
        assert [round(t, 9) for t, _ in s.values] == [round(0.05 * c, 9) for c in range(5)]
    finally:
        s.close()


def test_a_refused_rewind_leaves_a_running_loop_running(s):
    said(s, ",step 3")
    s.loop.resume()
    try:
        assert said(s, ",rewind 100000").startswith("error: cannot rewind 100000 cycles")
        assert s.loop.running
        assert (
            said(s, ",rewind x") == "error: not a number of cycles: x (a whole number, 1 or more)"
        )
    finally:
        s.loop.pause()


def test_why_does_not_guess_the_winner_of_an_unnamed_behavior():
    out: list[str] = []
    s = Session(write=out.append, run=False)
    s.out = out
    try:
        s.handle(
            "(define-input bumper #t)\n"
            "(define-signal wander (behavior #t (rt-vector 0.0 350.0)))\n"
            "(define-output base (motor-vector (behavior-or (behavior bumper (rt-vector 0.0 -100.0)) wander)))"
        )
        said(s, ",step 2")
        text = said(s, ",why base")
        assert "cannot tell who won: a behavior without a name is not kept" in text
        assert "wander won" not in text
        assert s.rt.arbitrations() == []  # no channel that would name a wrong winner
    finally:
        s.close()


PATROL = str(Path(__file__).resolve().parents[2] / "examples" / "patrol.grl")


def test_why_of_an_action_across_its_redefinition():
    out: list[str] = []
    s = Session(PATROL, "arena", write=out.append, run=False)
    s.out = out
    try:
        said(s, ",step 3")
        s.handle(
            "(define-action (go-to (x 0.0) (y 0.0))\n  (terminate-when #f)\n  (rt-vector 0.5 0.0))"
        )
        said(s, ",step 2")
        assert said(s, ",why go-to").startswith("go-to: action, running after cycle 4")
        assert said(s, ",why go-to 1") == (  # its state then was the old action's
            "error: go-to was not in the program that ran cycle 1 (it was defined or "
            "redefined since)"
        )
        s.handle("(define-action (idle-act) (rt-vector 0.0 0.0))")
        said(s, ",step 2")
        assert said(s, ",why idle-act 0").startswith(
            "error: idle-act was not in the program that ran cycle 0"
        )
    finally:
        s.close()


def test_at_asks_and_changes_nothing(s):
    said(s, ",step 3")
    assert said(s, ",at -1 (define-signal zz 1)").startswith(
        "error: (define-signal zz 1) would change the program"
    )
    assert "zz" not in s.rt.names() and "zz" not in said(s, ",signals zz")
    assert said(s, ",whatif abc") == "error: not a number: abc"


def test_a_reset_lets_the_old_runtime_go(s):
    import gc
    import weakref

    said(s, ",break blocked?")
    old = weakref.ref(s.rt)
    said(s, ",reset")
    gc.collect()
    assert old() is None and s.after_cycle == []

"""The REPL's session without a terminal: evaluation, printing, meta-commands."""

import pytest

from grl.interactive import Quit, Session


def said(s: Session, text: str) -> str:
    del s.out[:]
    s.handle(text)
    return "\n".join(s.out)


@pytest.mark.parametrize(
    "text, expected",
    [
        ("(+ 1 2)", "3"),
        ('\'(a "b" #\\c)', '(a "b" #\\c)'),
        ("(define x 3)", ""),
        ("(if #f #f)", ""),
        ("1 2 (* 3 4)", "12"),
    ],
)
def test_values_print_with_write(session, text, expected):
    assert said(session, text) == expected


def test_a_signal_prints_with_its_last_cycle_value(session):
    said(session, "(define-signal y (+ 40 2))")
    assert "no cycle has run" in said(session, "y")
    said(session, ",step")
    assert said(session, "y").endswith(" y} = 42")


def test_an_error_is_shown_and_kept_in_star_e(session):
    text = said(session, "\n(car 1)")
    assert "<repl-1>:2:1" in text and "car: expected a pair" in text
    assert session.last_error is not None
    assert said(session, "(+ 1 1)") == "2"
    assert said(session, "(error-object-message *e)") == '"car: expected a pair, got 1"'


def test_recent_results_star_1_2_3(session):
    for text in ("1", "2", "3"):
        said(session, text)
    assert said(session, "(list *1 *2 *3)") == "(3 2 1)"


def test_a_redefinition_is_reported(session):
    said(session, "(define-signal s 1)")
    assert said(session, "(define-signal s 2)").startswith("redefined s")
    said(session, "(define (f) 1)")
    assert said(session, "(define (f) 2)") == "redefined f"


def test_a_link_error_keeps_the_previous_program(session):
    said(session, "(define-signal a 1)")
    said(session, ",step")
    assert "error" in said(session, "(define-signal a (+ a 1))")  # a loop
    said(session, ",step")
    assert said(session, "a").endswith("= 1")


def test_a_cycle_error_pauses_the_loop_and_resume_continues(session):
    import time

    said(session, "(define-input n 0)")
    said(session, "(define-signal q (vector-ref (vector 1 2) n))")
    said(session, ",run 100")
    session.rt.set_input("n", 5)
    deadline = time.time() + 10
    while session.loop.running and time.time() < deadline:
        time.sleep(0.02)
    assert not session.loop.running
    assert any("paused" in line for line in session.out)
    session.rt.set_input("n", 1)
    said(session, ",resume")
    before = session.rt.cycle
    while session.rt.cycle == before and time.time() < deadline:
        time.sleep(0.02)
    assert session.rt.cycle > before


def test_meta_commands(session):
    said(session, "(define-signal speed (* 2 cycle))")
    assert "cycle 3" in said(session, ",step 3")
    assert "speed" in said(session, ",signals spe")
    assert "speed" in said(session, ",watch speed")
    assert "speed=" in session.toolbar()
    assert "nothing" in said(session, ",unwatch")
    shown = said(session, ",show speed")
    assert "<repl-1>:1:1" in shown and "speed" in shown.splitlines()[-1]
    assert "ms" in said(session, ",time (+ 1 2)")
    assert "target" in said(session, ",stats")
    assert ",plans" in said(session, ",help")
    assert "unknown command" in said(session, ",frobnicate")
    with pytest.raises(Quit):
        session.handle(",quit")


def test_plans_on_the_simulator():
    out: list[str] = []
    s = Session("examples/patrol.grl", "arena", write=out.append, run=False)
    try:
        s.handle(",step 5")
        del out[:]
        s.handle(",plans")
        text = "\n".join(out)
        assert "patrol" in text and "plan" in text and "go-to" in text and "running" in text
        assert "running: go-to patrol" in s.toolbar()
    finally:
        s.close()


def test_reset_reloads_the_file():
    out: list[str] = []
    s = Session("examples/patrol.grl", write=out.append, run=False)
    try:
        s.handle(",step 3")
        s.handle(",reset")
        assert s.rt.cycle == 0 and "patrol" in s.rt.names()
    finally:
        s.close()


def test_completions_include_user_names(session):
    said(session, "(define (my-helper) 1)")
    said(session, "(define-signal my-signal 2)")
    names = session.completions()
    assert "my-helper" in names and "my-signal" in names and "define-signal" in names


@pytest.mark.parametrize(
    "text, complete",
    [
        ("(define (f x)", False),
        ("(define (f x)\n  (* x 2))", True),
        ("(+ 1 2) (foo", False),
        (",plans", True),
        ("", True),
        (")", True),  # a syntax error: evaluating it says so
    ],
)
def test_is_complete(session, text, complete):
    assert session.is_complete(text) is complete


def test_trace_prints_values_when_they_change(session):
    said(session, "(define-signal slow (quotient cycle 2))")
    said(session, ",trace slow")
    text = said(session, ",step 4")
    assert "[cycle 0] slow=0" in text and "[cycle 2] slow=1" in text
    assert "[cycle 1]" not in text
    said(session, ",untrace")
    assert "slow=" not in said(session, ",step 2")


def test_the_simulator_takes_over_once_base_is_defined():
    out: list[str] = []
    s = Session(world="arena", write=out.append, run=False)
    try:
        assert s.sim is None and "until the program defines" in out[-1]
        s.handle("(define-input pose-x 0.0)")
        s.handle("(define-output base (rt-vector 0.0 100.0))")
        assert s.sim is not None
        s.handle(",step 3")
        assert s.rt.value("pose-x") > 0  # the robot's pose is fed in
    finally:
        s.close()


def test_a_redefined_running_plan_is_reported_restarted():
    out: list[str] = []
    s = Session("examples/patrol.grl", write=out.append, run=False)
    try:
        s.handle(",step 5")
        del out[:]
        s.handle("(define-plan (patrol (laps 1)) (go-to 0.0 0.0))")
        assert out == ["redefined patrol; patrol restarted"]
    finally:
        s.close()


def test_the_toolbar_error_stays_until_a_cycle_runs_after_the_fix(session):
    said(session, "(define-input n 0)")
    said(session, "(define-signal q (vector-ref (vector 1 2) n))")
    said(session, ",step")
    session.rt.set_input("n", 5)
    failed = said(session, ",step")
    assert failed.count("run-time error") == 1
    assert "error: <repl-2>:1:1: run-time error: cycle 1: computing q" in session.toolbar()
    said(session, "(define-signal q (vector-ref (vector 1 2 3 4 5 6) n))")  # the fix
    assert "error: " in session.toolbar()  # not over until a cycle runs
    said(session, ",step")
    assert "error" not in session.toolbar()
    assert said(session, "q").endswith("= 6")


def test_an_input_error_stays_in_the_toolbar_until_an_input_is_accepted(session):
    said(session, "(car 1)")
    assert "error: <repl-1>:1:1: error: car: expected a pair" in session.toolbar()
    said(session, "(+ 1 2)")
    assert "error" not in session.toolbar()
    said(session, ",load no-such-file.grl")
    assert "error: " in session.toolbar()
    said(session, ",signals")
    assert "error" not in session.toolbar()


def test_watched_values_are_rounded_for_the_toolbar(session):
    said(session, "(define-signal third (* 0.1 3))")
    said(session, "(define-signal far (+ 12345.678 0))")
    said(session, "(define-signal v (vector (/ 1.0 3) 2.0 0.000123456))")
    said(session, "(define-signal m (rt-vector (/ 2.0 3) 300.0))")
    said(session, "(define-signal many (make-vector 40 (/ 1.0 3)))")
    said(session, ",watch third far v m many cycle")
    said(session, ",step 2")
    bar = session.toolbar()
    assert "third=0.3 |" in bar
    assert "far=12345.7 |" in bar
    assert "v=#(0.3333 2.0 0.0001235) |" in bar
    assert "m=(rt-vector 0.6667 300.0) |" in bar
    assert "many=#(0.3333 0.3333 0.3333 0.3333…" in bar  # cut to 30 characters
    assert "cycle=1" in bar
    assert said(session, "third").endswith("= 0.30000000000000004")  # the prompt's: in full

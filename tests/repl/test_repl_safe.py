"""The REPL never dies and never stalls the loop (issue 12): bad files, bad numbers,
internal errors and `(exit)` at the prompt; a long evaluation beside a running loop."""

from __future__ import annotations

import time

import pexpect
import pytest

from grl.interactive import Quit, Session


def said(s: Session, text: str) -> str:
    del s.out[:]
    s.handle(text)
    return "\n".join(s.out)


def test_load_of_a_non_utf8_file_is_an_error_and_the_session_goes_on(session, tmp_path):
    path = tmp_path / "binary.grl"
    path.write_bytes(b"\xff\xfe\x00\x01(define-signal a 1)")
    text = said(session, f",load {path}")
    assert f"{path}:1:1: syntax error: {path} is not UTF-8 text: byte 0xff at offset 0" in text
    assert said(session, "(+ 1 2)") == "3"


@pytest.mark.parametrize("command", [",run nan", ",run -1", ",run inf", ",step nan"])
def test_bad_numbers_in_meta_commands_are_refused(session, command):
    text = said(session, command)
    assert "must be a finite number above zero" in text
    assert not session.loop.running


def test_a_bug_inside_a_command_does_not_end_the_session(session):
    session.rt.define("explode", lambda: {}["no such key"])
    text = said(session, "(explode)")
    assert "explode" in text and "error" in text  # a Python exception in a procedure
    session.rt.step = None  # a broken runtime: ,step now fails inside grl itself
    text = said(session, ",step")
    assert text.startswith("error: internal error in grl, please report: TypeError")
    assert said(session, "(* 6 7)") == "42"


def test_exit_ends_the_session(session):
    with pytest.raises(Quit):
        session.handle("(define-signal a 1)\n(exit)")
    with pytest.raises(Quit):
        session.handle(",time (exit 2)")


def test_a_long_evaluation_leaves_the_loop_at_its_rate():
    # The budget is measured, not assumed: the loop's cycles during 3 s of evaluation are
    # compared with its cycles during the 3 s just before, on the same (maybe loaded)
    # machine. An evaluation that held the runtime's lock would leave it almost none.
    out: list[str] = []
    s = Session("examples/patrol.grl", "arena", hz=20.0, write=out.append)
    try:
        time.sleep(0.5)  # the loop is up to speed
        cycles, late, started = s.loop.cycles, s.loop.late, time.perf_counter()
        time.sleep(3.0)
        idle = s.loop.cycles - cycles, s.loop.late - late, time.perf_counter() - started
        cycles, late, started = s.loop.cycles, s.loop.late, time.perf_counter()
        s.handle(
            "(let ((end (+ (current-second) 3.0)))\n"
            "  (let spin () (if (< (current-second) end) (spin) 'done)))"
        )
        spent = time.perf_counter() - started
        # current-second is the wall clock (time.time), spent the monotonic one: they
        # may disagree by a few ms over 3 s (the clock being slewed)
        assert out[-1] == "done" and spent >= 2.9
        ran, was_late = s.loop.cycles - cycles, s.loop.late - late
        rate = idle[0] / idle[2]  # what this machine gives the loop now
        assert ran >= 0.8 * rate * spent, (ran, idle, spent)
        assert was_late <= idle[1] + 0.1 * rate * spent, (was_late, idle, spent)
        assert "late cycles:" in said_in(s, out, ",stats")
    finally:
        s.close()


def said_in(s: Session, out: list[str], text: str) -> str:
    del out[:]
    s.handle(text)
    return "\n".join(out)


def test_exit_at_a_real_prompt_ends_cleanly(repl):
    child = repl("examples/patrol.grl", "--sim", "arena")
    child.send("(exit)\r")
    child.expect(pexpect.EOF)
    child.close()
    assert child.exitstatus == 0
    assert "Traceback" not in (child.before or "")


def test_load_of_a_binary_file_at_a_real_prompt(repl, tmp_path):
    path = tmp_path / "binary.grl"
    path.write_bytes(b"\xff\xfe\x00\x01")
    child = repl()
    child.send(f",load {path}\r")
    child.expect("is not UTF-8 text")
    child.send("(* 1234 2)\r")
    child.expect("2468")


def test_allow_lets_the_next_input_change_a_fed_input(tmp_path):
    prog = tmp_path / "p.grl"
    prog.write_text(
        "(define-input sonar (make-vector 16 3000.0))\n"
        "(define-signal near (vector-min sonar))\n"
        "(define-output base (rt-vector 0.0 100.0))\n"
    )
    out: list[str] = []
    s = Session(str(prog), "arena", write=out.append, run=False)
    try:
        s.handle(",step 2")
        del out[:]
        s.handle("(define-input sonar (make-vector 8 0.0))")
        assert "link error: sonar is an input that the host feeds" in out[0]
        assert s.rt.value("near") > 0.0  # refused: the old program runs on
        del out[:]
        s.handle(",allow sonar")
        assert out == [
            "the next input may change sonar (what feeds or reads it must then "
            "agree, or the loop pauses)"
        ]
        s.handle("(define-input sonar (make-vector 8 0.0))")
        del out[:]
        s.handle(",step 1")  # the simulator still feeds 16 readings: the cycle is refused
        assert "input error: input sonar wants a vector of 8, got a vector of 16" in out[0]
    finally:
        s.close()

"""What a user sees of a failing cycle in `grl repl`, in a real pseudo-terminal: the
error printed once, the toolbar's error until the fix runs, watched values rounded to
the toolbar's few columns. The toolbar needs a terminal that answers prompt_toolkit's
cursor position requests: tests/repl/repl_screen.py is one."""

from __future__ import annotations

import re

import pytest
from repl_screen import Terminal

pytestmark = pytest.mark.slow

FAILING = "(define-input n 0)\r(define-signal q (vector-ref (vector 1 2) n))\r"


def started(repl, *args: str) -> Terminal:
    term = Terminal(repl(*args, cpr=True))
    term.wait(lambda t: t.toolbar(), what="the toolbar")
    return term


def test_a_failing_cycle_is_printed_once(repl):
    child = repl("--hz", "50")
    child.send("(define-signal q (vector-ref (vector 1 2) (quotient cycle 20)))\r")
    child.expect(r"the control loop is paused \(,resume continues\)")
    printed = re.sub(r"\x1b\[[0-9;?]*[A-Za-z]", "", child.before)
    assert printed.count("run-time error: cycle 40: computing q failed") == 1, printed
    child.send("(* 1234 2)\r")  # and the session goes on
    child.expect("2468")


def test_the_toolbars_error_clears_after_the_fix_and_resume(repl):
    term = started(repl)
    term.send(FAILING)
    term.wait(lambda t: re.search(r"Hz \| cycle [1-9]", t.toolbar()), what="running")
    term.send("(define-signal q (vector-ref (vector 1 2) (+ n 5)))\r")  # out of range
    term.wait(lambda t: "error: <repl-3>:1:1: run-time error" in t.toolbar(), what="the error")
    assert "paused" in term.toolbar()
    assert term.printed().count("computing q failed") == 1, term.text()
    term.send("(define-signal q (vector-ref (vector 1 2) n))\r")  # the fix
    term.wait(lambda t: "redefined q" in t.text(), what="the fix")
    term.pause(1.0)  # two toolbar refreshes: still paused, so the error stands
    assert "error: " in term.toolbar()
    term.send(",resume\r")
    term.wait(lambda t: "Hz" in t.toolbar() and "error" not in t.toolbar(), what="no error")


def test_watched_values_are_rounded_to_what_the_toolbar_shows(repl):
    term = started(repl)
    term.send(
        "(define-signal third (* 0.1 3))\r"
        "(define-signal ratio (/ cycle 3.0))\r"
        "(define-signal m (rt-vector (/ 2.0 3) 12345.678))\r"
        ",watch third m\r"
    )
    term.wait(lambda t: "m=(rt-vector" in t.toolbar(), what="the watched values")
    bar = term.toolbar()
    assert "third=0.3 |" in bar or bar.endswith("third=0.3"), bar
    assert "m=(rt-vector 0.6667 12345.7)" in bar, bar
    term.send(",watch ratio\r")
    term.wait(lambda t: "ratio=" in t.toolbar(), what="ratio")
    value = term.toolbar().split("ratio=")[1].split()[0]
    assert re.fullmatch(r"\d+\.\d{1,4}", value), term.toolbar()  # never 33.333333333333336

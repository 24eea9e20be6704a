"""`grl repl` with standard input that is not a terminal (issue 16): forms read from the
pipe, results printed without the terminal UI, so editors and scripts can drive it."""

from __future__ import annotations

import subprocess
import sys


def repl(stdin: str, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "grl", "repl", *args],
        input=stdin,
        capture_output=True,
        text=True,
        timeout=60,
    )


def test_forms_from_a_pipe_are_evaluated_in_order():
    r = repl("(define-input x 1.0)\n(define-signal y\n  (* x 2))\n,step 2\ny\n(+ 1 2)\n")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == ["cycle 2", "#{signal 14 y} = 2.0", "3"]
    assert "\x1b" not in r.stdout  # no terminal escapes: no prompt, no toolbar


def test_an_error_is_printed_the_session_goes_on_and_the_status_is_1():
    r = repl("(car 1)\n(* 6 7)\n")
    assert r.returncode == 1
    lines = r.stdout.splitlines()
    assert lines[0] == "<repl-1>:1:1: error: car: expected a pair, got 1"
    assert lines[-1] == "42"


def test_exit_gives_its_status_and_stops_reading():
    r = repl('(+ 1 2)\n(exit 5)\n(display "not reached")\n')
    assert r.returncode == 5
    assert r.stdout.splitlines() == ["3"]


def test_input_ending_inside_a_form_is_a_located_syntax_error():
    r = repl("(define x 1)\n(+ 1 (\n")
    assert r.returncode == 1
    assert "<repl-2>:1:6: syntax error: unclosed '(' opened at 1:6" in r.stdout


def test_a_missing_file_is_an_error_and_exit_1(tmp_path):
    missing = tmp_path / "nope.grl"
    r = repl("(+ 1 2)\n", str(missing))
    assert r.returncode == 1
    assert r.stderr.strip() == f"error: cannot read {missing}: no such file"
    assert r.stdout == ""


def test_a_program_on_the_simulator_from_a_pipe():
    r = repl(",step 20\n,plans\n", "examples/patrol.grl", "--sim", "arena")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "cycle 20" in r.stdout
    assert "patrol" in r.stdout and "running" in r.stdout

"""`grl check` reports every independent error of a file (issue 16): it goes on past a
top-level form that fails, and a definition that fails only because one it uses
failed is not reported again."""

from __future__ import annotations

import pytest

PROGRAM = """
(define-input sonar (make-vector 16 3000.0))
(define-signal front (vector-min (vector-region-circular sonar 15 3)))
(define-signal bad1 (car 5))
(define-signal uses-bad1 (+ bad1 1))
(define-signal bad2 (+ front #t))
(define-signal uses-bad2 (* bad2 2))
(define-signal uses-uses (- uses-bad2 1))
(define-signal ok (< front 500))
(define-action (go) (terminate-when ok) (rt-vector 0.0 nope))
(define-plan (p) (go) (go-nowhere))
(define-signal later)
(define-output base (if ok (rt-vector 1.0 0.0) (rt-vector 0.0 300.0)))
"""


@pytest.fixture
def check(grl_cli):
    """`grl check PATH` (in process, tests/conftest.py's grl_cli)."""
    return lambda path: grl_cli("check", path)


def test_every_independent_error_once_in_source_order(check, tmp_path):
    path = tmp_path / "many.grl"
    path.write_text(PROGRAM)
    r = check(path)
    assert r.returncode == 1
    heads = [line for line in r.stderr.splitlines() if line.startswith(str(path))]
    assert heads == [
        f"{path}:4:21: error: car: expected a pair, got 5",
        f"{path}:6:1: link error: +: type clash: #t is a bool, not a number",
        f"{path}:10:56: error: unbound variable: nope",
        f"{path}:11:23: link error: go-nowhere is not defined: a plan can only call, start, "
        "stop and wait for actions and plans",
        f"{path}:12:1: link error: later is declared but never defined",
        f"{path}: 5 errors",
    ]
    assert "Traceback" not in r.stderr and r.stdout == ""


def test_one_error_is_said_once(check, tmp_path):
    path = tmp_path / "one.grl"
    path.write_text("(define-signal a 1)\n(define-signal b (+ a 'x))\n")
    r = check(path)
    assert r.returncode == 1
    assert (
        r.stderr.splitlines()[0] == f"{path}:2:1: link error: (+ ...) in b: +: expected "
        "a number (argument 2), got x"
    )
    assert r.stderr.splitlines()[-1] == f"{path}: 1 error"


def test_a_syntax_error_stops_the_reading(check, tmp_path):
    path = tmp_path / "syntax.grl"
    path.write_text("(define-signal a 1)\n(define-signal b (+ a 1)\n")
    r = check(path)
    assert r.returncode == 1
    assert r.stderr.startswith(f"{path}:2:1: syntax error: ")


def test_a_good_program_is_ok(check, tmp_path):
    r = check("examples/fetch.grl")
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("examples/fetch.grl: ok (")


def test_an_unknown_name_suggests_the_close_one(check, tmp_path):
    path = tmp_path / "typo.grl"
    path.write_text(
        "(define-input sonar (make-vector 16 3000.0))\n"
        "(define-signal front (vector-min sonar))\n"
        "(define-signal blocked? (< frnt 500))\n"
    )
    r = check(path)
    assert r.returncode == 1
    assert (
        r.stderr.splitlines()[0] == f"{path}:3:28: error: unbound variable: frnt "
        "(did you mean front?)"
    )


def first_error(check, tmp_path, text: str) -> tuple[str, str]:
    """`grl check` of a file holding `text`, which must fail: (its path, the first line)."""
    path = tmp_path / "prog.grl"
    path.write_text(text)
    r = check(path)
    assert r.returncode == 1, r.stdout
    return str(path), r.stderr.splitlines()[0]


def test_a_misspelt_operator_suggests_the_close_one(check, tmp_path):
    path, line = first_error(
        check,
        tmp_path,
        "(define-input sonar (make-vector 16 3000.0))\n"
        "(define-signal front (vector-min (vector-regoin sonar 7 3)))\n",
    )
    assert line == (
        f"{path}:2:34: error: unbound variable: vector-regoin (did you mean vector-region?)"
    )


SELF = (
    "a signal cannot read itself in its own definition (for feedback, declare it first "
    "with (define-signal x) and read it through a state element, as in (previous x 0))"
)


@pytest.mark.parametrize(
    "body, col", [("(+ x 1)", 21), ("(+ (previous x 0) 1)", 31), ("(if #t x 0)", 25)]
)
def test_a_signal_that_reads_itself_is_told_so(check, tmp_path, body, col):
    path, line = first_error(check, tmp_path, f"(define-input y 0.0)\n(define-signal x {body})\n")
    assert line == f"{path}:2:{col}: error: define-signal x: {SELF}"


def test_a_declared_signal_that_reads_itself_is_a_combinational_loop(check, tmp_path):
    _, line = first_error(check, tmp_path, "(define-signal x)\n(define-signal x (+ x 1))\n")
    assert "combinational loop: x -> x" in line


def test_the_feedback_the_message_suggests_runs(grl_cli, tmp_path):
    path = tmp_path / "count.grl"
    path.write_text("(define-signal x)\n(define-signal x (+ (previous x 0) 1))\n")
    r = grl_cli("run", path, "--cycles", "3", "--trace", "x")
    assert r.returncode == 0, r.stderr
    assert [line.split(",")[2] for line in r.stdout.splitlines()[1:]] == ["1", "2", "3"]


def test_another_unbound_name_in_a_definition_is_still_unbound(check, tmp_path):
    path, line = first_error(
        check, tmp_path, "(define-signal front 1)\n(define-signal x (+ frnt 1))\n"
    )
    assert line == f"{path}:2:21: error: unbound variable: frnt (did you mean front?)"


def test_a_call_of_an_unknown_action_suggests_the_close_one(check, tmp_path):
    path = tmp_path / "call.grl"
    path.write_text("(define-action (go-to) (rt-vector 0.0 1.0))\n(define-plan (p) (goto))\n")
    r = check(path)
    assert r.returncode == 1
    assert r.stderr.splitlines()[0].endswith(
        "goto is not defined: a plan can only call, "
        "start, stop and wait for actions and plans "
        "(did you mean go-to?)"
    )

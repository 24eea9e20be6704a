"""The command line as a user runs it: `grl read` and `grl scheme`, output and errors (in
process, through the `grl_cli` fixture), and `python -m grl` itself as a process."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_read_prints_every_datum_with_write(grl_cli, tmp_path):
    src = tmp_path / "data.scm"
    src.write_text('; a comment\n(define-signal x "a\\x41;b") #(1 2.5) #\\space \'sym\n')
    r = grl_cli("read", str(src))
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        '(define-signal x "aAb")',
        "#(1 2.5)",
        "#\\space",
        "(quote sym)",
    ]


def test_read_of_the_bundled_example_round_trips(grl_cli):
    r = grl_cli("read", str(EXAMPLES / "spec-example.grl"))
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines()[0] == "(define-input sonar (make-vector 16 3000.0))"
    assert r.stdout.splitlines()[-1] == "(start (patrol 3))"


def test_read_reports_a_syntax_error_with_location_and_caret(grl_cli, tmp_path):
    src = tmp_path / "bad.scm"
    src.write_text("\n(a b))\n")
    r = grl_cli("read", str(src))
    assert r.returncode == 1
    assert r.stdout == ""
    first, line, caret = r.stderr.splitlines()[:3]
    assert first.startswith(f"{src}:2:6: syntax error:")
    assert line.strip() == "(a b))"
    assert caret.index("^") == line.index("(a b))") + 5
    assert "Traceback" not in r.stderr


def test_scheme_runs_a_program_and_prints_its_output(grl_cli, tmp_path):
    src = tmp_path / "prog.scm"
    src.write_text(
        "(define (fact n) (if (= n 0) 1 (* n (fact (- n 1)))))\n"
        '(display (fact 20)) (newline)\n(write (list 1/2 "s" #\\a))\n'
    )
    r = grl_cli("scheme", str(src))
    assert r.returncode == 0, r.stderr
    assert r.stdout == '2432902008176640000\n(1/2 "s" #\\a)'


def test_scheme_error_is_one_located_message_and_a_backtrace(grl_cli, tmp_path):
    src = tmp_path / "err.scm"
    src.write_text('\n(define (f x)\n  (display "before")\n  (+ 1 (car x)))\n(f 5)\n')
    r = grl_cli("scheme", str(src))
    assert r.returncode == 1
    assert r.stdout == "before"
    lines = r.stderr.splitlines()
    assert lines[0] == f"{src}:4:8: error: car: expected a pair, got 5"
    assert "in f at" in r.stderr and f"{src}:5:1" in r.stderr
    assert "Traceback" not in r.stderr


def test_scheme_exit_sets_the_status(grl_cli, tmp_path):
    src = tmp_path / "exit.scm"
    src.write_text("(display 1) (exit 3) (display 2)\n")
    r = grl_cli("scheme", str(src))
    assert (r.returncode, r.stdout) == (3, "1")


def test_missing_file_is_a_clear_error(grl_cli, tmp_path):
    r = grl_cli("scheme", str(tmp_path / "nope.scm"))
    assert r.returncode == 1
    assert "cannot read" in r.stderr and "nope.scm" in r.stderr
    assert "Traceback" not in r.stderr


def test_show_prints_a_signals_generated_lines_and_the_network_as_dot(grl_cli):
    r = grl_cli("show", str(EXAMPLES / "obstacle.grl"), "front")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[-1].strip().startswith("s") and "# front  " in lines[-1]
    assert "obstacle.grl:6:1" in lines[-1]
    dot = grl_cli("show", str(EXAMPLES / "obstacle.grl"), "blocked?", "--dot").stdout
    assert dot.startswith("digraph grl {") and dot.rstrip().endswith("}")
    assert '[label="sonar\\ninput", shape=ellipse]' in dot
    assert dot.count("->") == 3  # sonar -> region -> front -> blocked?
    assert "wander" not in dot  # only what blocked? depends on


@pytest.mark.slow
@pytest.mark.parametrize(
    "text, status, out, err",
    [
        ("(display 1) (exit 3) (display 2)\n", 3, "1", ""),
        ("(display 1)\n(car 5)\n", 1, "1", ":2:1: error: car: expected a pair, got 5"),
    ],
)
def test_python_m_grl_is_the_command_as_a_process(tmp_path, text, status, out, err):
    """End to end: `python -m grl` is a process whose exit status is the command's."""
    src = tmp_path / "prog.scm"
    src.write_text(text)
    r = subprocess.run(
        [sys.executable, "-m", "grl", "scheme", str(src)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert (r.returncode, r.stdout) == (status, out), r.stderr
    if err:
        assert r.stderr.startswith(f"{src}{err}") and "Traceback" not in r.stderr
    else:
        assert r.stderr == ""

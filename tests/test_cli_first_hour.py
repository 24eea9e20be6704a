"""The command line as a newcomer meets it (issue 16): --version, a program with no
signals, `grl sim --trace` without a picture, `--csv`, no progress frames in logs,
run-time errors without Python class names."""

from __future__ import annotations

from pathlib import Path

import grl

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
WANDER = str(EXAMPLES / "wander.grl")


def test_version(grl_cli):
    r = grl_cli("--version")
    assert r.returncode == 0
    assert r.stdout.strip() == f"grl {grl.__version__}"
    assert grl.__version__[0].isdigit()


def test_run_of_a_file_without_signals_says_so(grl_cli, tmp_path):
    path = tmp_path / "plain.scm"
    path.write_text("(define (f x) (* x 2))\n")
    r = grl_cli("run", str(path))
    assert r.returncode == 1
    assert r.stderr.strip() == (
        f"error: {path} defines no signals, so there is nothing to "
        "trace (grl scheme runs plain Scheme)"
    )
    assert r.stdout == ""


def test_sim_trace_without_a_picture_is_csv_on_stdout_and_the_summary_on_stderr(grl_cli):
    r = grl_cli("sim", WANDER, "--seconds", "1", "--trace", "front,base")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "cycle,time,front,base"
    assert len(lines) == 21 and lines[1].startswith("0,0.0,1800.0,")
    assert lines[-1].startswith("19,0.95,")
    assert '"(rt-vector ' not in r.stdout and "(rt-vector 0.0 350.0)" in lines[1]
    assert "simulated 20 cycles (1.00 s)" in r.stderr


def test_sim_csv_writes_the_trace_to_a_file(grl_cli, tmp_path):
    out = tmp_path / "trace.csv"
    r = grl_cli("sim", WANDER, "--seconds", "1", "--trace", "front", "--csv", str(out))
    assert r.returncode == 0, r.stderr
    assert "simulated 20 cycles" in r.stdout and "cycle,time" not in r.stdout
    rows = out.read_text().splitlines()
    assert rows[0] == "cycle,time,front" and len(rows) == 21


def test_no_progress_frames_when_stderr_is_not_a_terminal(grl_cli):
    r = grl_cli("sim", str(EXAMPLES / "wall-follow.grl"), "--world", "corridor", "--seconds", "200")
    assert r.returncode == 0
    assert "\r" not in r.stderr and r.stderr == ""


def test_a_run_time_error_has_no_python_class_name(grl_cli, tmp_path):
    path = tmp_path / "oops.grl"
    path.write_text(
        "(define-input i 0)\n(define-signal v (vector 1 2))\n"
        "(define-signal oops (vector-ref v (+ i 5)))\n"
    )
    r = grl_cli("run", str(path), "--trace", "oops")
    assert r.returncode == 1
    first = r.stderr.splitlines()[0]
    assert first.startswith(
        f"{path}:3:1: run-time error: cycle 0: computing oops failed: "
        "vector-ref: index 5 is out of range"
    )
    assert "IndexError" not in r.stderr

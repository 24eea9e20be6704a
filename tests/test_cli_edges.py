"""The command line's edges (issue 12): every bad number an argparse error (exit 2, one
line), output files checked before the run, non-UTF-8 sources, `(exit N)`, and a
non-finite motor command on the simulator stopping the robot."""

from __future__ import annotations

from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"
WANDER = str(EXAMPLES / "wander.grl")


@pytest.mark.parametrize(
    "args, message",
    [
        (["sim", WANDER, "--dt", "0"], "argument --dt: must be a finite number above zero, not 0"),
        (
            ["sim", WANDER, "--dt", "-1"],
            "argument --dt: must be a finite number above zero, not -1",
        ),
        (
            ["sim", WANDER, "--dt", "nan"],
            "argument --dt: must be a finite number above zero, not nan",
        ),
        (["sim", WANDER, "--dt", "fast"], "argument --dt: not a number: 'fast'"),
        (["sim", WANDER, "--seconds", "nan"], "argument --seconds: must be a finite number"),
        (["sim", WANDER, "--seconds", "inf"], "argument --seconds: must be a finite number"),
        (["sim", WANDER, "--seconds=-5"], "argument --seconds: must be a finite number"),
        (["sim", WANDER, "--cycles", "-3"], "argument --cycles: must be 0 or more, not -3"),
        (["run", WANDER, "--dt", "0"], "argument --dt: must be a finite number above zero"),
        (["run", WANDER, "--cycles", "x"], "argument --cycles: not a whole number: 'x'"),
        (
            ["run", WANDER, "--trace", "front,,base"],
            "argument --trace: an empty signal name in 'front,,base'",
        ),
        (["sim", WANDER, "--trace", ",front"], "argument --trace: an empty signal name"),
        (["repl", "--hz", "nan"], "argument --hz: must be a finite number above zero, not nan"),
        (["repl", "--hz", "0"], "argument --hz: must be a finite number above zero, not 0"),
    ],
)
def test_bad_numbers_are_usage_errors(grl_cli, args, message):
    r = grl_cli(*args)
    assert r.returncode == 2
    assert message in r.stderr
    assert "Traceback" not in r.stderr and r.stderr.strip().splitlines()[-1].startswith("grl")


@pytest.mark.parametrize("option", ["--plot", "--record"])
def test_output_files_in_a_missing_folder_are_refused_before_the_run(grl_cli, tmp_path, option):
    target = tmp_path / "missing" / "out.file"
    r = grl_cli("sim", WANDER, "--seconds", "600", option, str(target))
    assert r.returncode == 2
    assert f"cannot write {target}: no folder {target.parent}" in r.stderr
    assert "simulated" not in r.stdout  # nothing ran


def test_run_with_zero_cycles_runs_none(grl_cli):
    r = grl_cli("run", WANDER, "--cycles", "0", "--trace", "base")
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == ["cycle,time,base"]


@pytest.mark.parametrize("command", ["check", "run", "sim", "read", "scheme", "show"])
@pytest.mark.parametrize(
    "data, where",
    [
        (b"\xff\xfe(define-signal a 1)", ":1:1: syntax error: "),
        (b'(define-signal a 1)\n  (define-signal b "\xe9")', ":2:21: syntax error: "),
    ],
)
def test_a_non_utf8_file_is_one_line_and_exit_1(grl_cli, tmp_path, command, data, where):
    path = tmp_path / "binary.grl"
    path.write_bytes(data)
    r = grl_cli(command, str(path))
    assert r.returncode == 1
    assert r.stderr.splitlines()[0].startswith(f"{path}{where}{path} is not UTF-8 text: byte 0x")
    assert "Traceback" not in r.stderr


@pytest.mark.parametrize("command", ["run", "check", "sim"])
def test_exit_gives_the_programs_status(grl_cli, tmp_path, command):
    path = tmp_path / "quit.grl"
    path.write_text("(define-output base (rt-vector 0.0 0.0))\n(exit 4)\n")
    r = grl_cli(command, str(path))
    assert r.returncode == 4, r.stderr
    assert r.stderr == ""


def test_a_nan_motor_command_stops_the_simulated_robot(grl_cli, tmp_path):
    path = tmp_path / "nan.grl"
    path.write_text(
        "(define-input odometer 0.0)\n"
        "(define-signal turn (if (> odometer 500) (* 0.0 +inf.0) 0.0))\n"
        "(define-output base (rt-vector turn 300.0))\n"
    )
    r = grl_cli("sim", str(path), "--seconds", "30")
    assert r.returncode == 1
    assert "distance driven: 510 mm" in r.stdout  # it stopped where the fault came
    assert "stopped: the cycle failed and the robot was given the zero command" in r.stdout
    err = r.stderr.splitlines()[0]
    assert err.startswith(
        f"{path}:3:1: run-time error: cycle 34: the motor command base is "
        "not finite: (rt-vector +nan.0 300.0)"
    )

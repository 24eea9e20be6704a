"""`grl sim` as a user runs it: the summary, the picture, and record/replay."""

from __future__ import annotations

import csv
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent.parent / "examples"


def test_sim_prints_a_summary_with_collisions(grl_cli):
    r = grl_cli("sim", str(EXAMPLES / "obstacle.grl"), "--seconds", "30")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0] == "simulated 600 cycles (30.00 s) in world arena"
    assert "collisions: 0" in lines
    # which behavior won the base, as a share of the cycles: they add up to 100%
    (driving,) = [line for line in lines if line.startswith("driving the base: ")]
    shares = dict(part.rsplit(" ", 1) for part in driving.split(": ", 1)[1].split(", "))
    assert set(shares) == {"wander", "avoid"}
    assert sum(int(v.rstrip("%")) for v in shares.values()) in (99, 100, 101)


def test_sim_writes_a_png(grl_cli, tmp_path):
    out = tmp_path / "run.png"
    r = grl_cli(
        "sim",
        str(EXAMPLES / "obstacle.grl"),
        "--cycles",
        "100",
        "--world",
        "cluttered",
        "--trace",
        "front,blocked?",
        "--plot",
        str(out),
    )
    assert r.returncode == 0, r.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"picture: {out}" in r.stdout


def test_a_recorded_run_replays_to_the_same_trace(grl_cli, tmp_path):
    rec = tmp_path / "rec.csv"
    r = grl_cli("sim", str(EXAMPLES / "obstacle.grl"), "--cycles", "80", "--record", str(rec))
    assert r.returncode == 0, r.stderr
    with rec.open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["cycle", "time", "sonar"] and len(rows) == 81
    replay = grl_cli(
        "run", str(EXAMPLES / "obstacle.grl"), "--inputs", str(rec), "--trace", "front,blocked?"
    )
    assert replay.returncode == 0, replay.stderr
    out = list(csv.reader(replay.stdout.splitlines()))
    assert out[0] == ["cycle", "time", "front", "blocked?"] and len(out) == 81
    # the recorded sonar, replayed, gives the front range the program saw
    for rec_row, out_row in zip(rows[1:], out[1:]):
        sonar = [float(x) for x in rec_row[2].strip("#()").split()]
        assert float(out_row[2]) == min(sonar[15], sonar[0], sonar[1])
        assert out_row[1] == rec_row[1]  # the recording's own dt (0.05) is used


def test_sim_errors_are_one_clear_line(grl_cli):
    r = grl_cli("sim", str(EXAMPLES / "obstacle.grl"), "--world", "moon")
    assert r.returncode == 1
    assert "no world 'moon'" in r.stderr and "Traceback" not in r.stderr


def test_a_base_that_is_not_numbers_stops_the_robot_with_an_error(grl_cli, tmp_path):
    # found by mypy: a symbol reached the robot's drive (a TypeError traceback), and a
    # boolean drove it at 1 rad/s; now either is a fault, answered with the zero command
    for command, said in (("'left", "base.rotation is left"), ("#t", "base.rotation is #t")):
        program = tmp_path / "turn.grl"
        program.write_text(f"(define-output base (rt-vector {command} 0))\n")
        r = grl_cli("sim", str(program), "--cycles", "3", "--quiet")
        assert r.returncode == 1 and "Traceback" not in r.stderr, r.stderr
        assert f"{said}, not a number" in r.stderr
        assert "stopped: the cycle failed and the robot was given the zero command" in r.stdout
        assert "distance driven: 0 mm" in r.stdout and "heading 0.00 rad" in r.stdout


def test_a_mark_of_symbols_is_an_error_not_a_traceback(grl_cli, tmp_path):
    # found by mypy: an xy-vector mark holding symbols reached float() (a TypeError)
    program = tmp_path / "goal.grl"
    program.write_text(
        "(define-output base (rt-vector 0 0))\n(define-signal goal (xy-vector 'a 'b))\n"
    )
    r = grl_cli(
        "sim",
        str(program),
        "--cycles",
        "2",
        "--quiet",
        "--plot",
        str(tmp_path / "p.png"),
        "--mark",
        "goal",
    )
    assert r.returncode == 1 and "Traceback" not in r.stderr, r.stderr
    assert "error: mark goal: its signals must hold numbers" in r.stderr

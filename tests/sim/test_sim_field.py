"""`grl sim` in the field (issue 23): what a run that was stopped keeps, summaries a
roboticist reads, pictures that show what matters, and sensors with noise."""

from __future__ import annotations

import csv
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent.parent
EXAMPLES = ROOT / "examples"


@pytest.mark.slow
def test_ctrl_c_on_a_long_run_keeps_the_summary_the_picture_and_the_recording(tmp_path):
    picture, rec = tmp_path / "p.png", tmp_path / "rec.csv"
    args = ["sim", "wander", "--world", "cluttered", "--seconds", "100000", "--quiet"]
    args += ["--trace", "front", "--plot", str(picture), "--record", str(rec)]
    proc = subprocess.Popen(
        [sys.executable, "-m", "grl", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, signalled as a terminal's Ctrl-C is
    )
    try:
        end = time.monotonic() + 120
        while not (rec.exists() and rec.stat().st_size > 0):  # cycles are being recorded
            assert proc.poll() is None and time.monotonic() < end, proc.communicate()
            time.sleep(0.05)
        os.killpg(proc.pid, signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 0, err
    assert "Traceback" not in err and "interrupted" not in err
    cycles = int(re.search(r"^simulated (\d+) cycles", out, re.M).group(1))
    assert 0 < cycles < 2_000_000
    assert f"stopped by Ctrl-C (SIGINT) after {cycles} of 2000000 cycles" in out
    assert re.search(r"^collisions: \d+$", out, re.M)
    assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert f"picture: {picture}" in out
    with rec.open() as f:
        assert len(list(csv.reader(f))) == cycles + 1  # the header, a row per cycle that ran


def sim(capsys, *args: str) -> tuple[int, str, str]:
    """`grl sim ARGS` in this process: (status, standard output, standard error)."""
    from grl.cli import main

    status = main(["sim", *args, "--quiet"])
    out, err = capsys.readouterr()
    return status, out, err


STRAIGHT = """
(define-input sonar (make-vector 16 3000.0))
(define-signal right (vector-ref sonar 12))
(define-output base (rt-vector 0.0 300.0))
"""


@pytest.fixture
def straight(tmp_path) -> str:
    """A program that drives straight ahead at 300 mm/s (in the arena: from (2000, 2000)
    toward the wall at x = 4000)."""
    path = tmp_path / "straight.grl"
    path.write_text(STRAIGHT)
    return str(path)


def test_the_summary_gives_the_closest_approach_beside_the_collisions(capsys, straight):
    status, out, err = sim(capsys, straight, "--cycles", "100")
    assert status == 0, err
    lines = out.splitlines()
    # 100 cycles of 0.05 s at 300 mm/s: the centre at x 3500, its rim 300 mm from the wall
    at = lines.index("collisions: 0")
    assert lines[at + 1] == "closest approach: 300 mm at 5.0 s"


def test_the_closest_approach_is_the_least_over_the_run_not_the_last(capsys, tmp_path):
    program = tmp_path / "there-and-back.grl"
    program.write_text(
        "(define-output base (rt-vector 0.0 (if (< time 5.0) 300.0 -300.0)))\n"
    )  # out to 300 mm from the wall at t = 5 s, then back
    status, out, err = sim(capsys, str(program), "--cycles", "160")
    assert status == 0, err
    assert "closest approach: 300 mm at 5.0 s" in out.splitlines()


def test_a_recording_says_where_it_went_and_how_many_cycles(capsys, tmp_path):
    rec = tmp_path / "run.csv"
    status, out, err = sim(capsys, "obstacle", "--cycles", "120", "--record", str(rec))
    assert status == 0, err
    assert f"recorded 120 cycles to {rec}" in out.splitlines()
    assert len(rec.read_text().splitlines()) == 121


def test_an_mcap_recording_says_where_it_went(capsys, tmp_path):
    pytest.importorskip("mcap")
    rec = tmp_path / "run.mcap"
    status, out, err = sim(capsys, "obstacle", "--cycles", "40", "--record", str(rec))
    assert status == 0, err
    assert f"recorded 40 cycles to {rec}" in out.splitlines()
    from grl.observe import read_recording

    assert len(read_recording(str(rec)).cycles) == 40


@pytest.mark.slow
def test_grl_robot_gives_the_closest_approach_and_its_recording(tmp_path):
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    rec = tmp_path / "robot.mcap"
    r = subprocess.run(
        [sys.executable, "-m", "grl", "robot", "--listen", f"tcp/127.0.0.1:{port}"]
        + ["--seconds", "1", "--record", str(rec)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    # no commander: the robot stands at the arena's middle, its rim 1800 mm from each wall
    at = lines.index("collisions: 0")
    assert lines[at + 1] == "closest approach: 1800 mm at 0.0 s"
    (recorded,) = [line for line in lines if line.startswith("recorded ")]
    assert re.fullmatch(rf"recorded \d+ cycles to {re.escape(str(rec))}", recorded)
    assert rec.stat().st_size > 0

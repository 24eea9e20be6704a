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

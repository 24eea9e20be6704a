"""The recording's writer process imports the grl its host runs, not a folder named grl in the
host's working folder (a notebook's folder may hold a checkout named grl: the kernel starts
with `python -P` for that reason, and so must what it starts)."""

from __future__ import annotations

import subprocess
import sys

import pytest
from observe_helpers import read_mcap, values

pytestmark = pytest.mark.slow  # processes


def test_a_grl_folder_in_the_working_folder_does_not_break_a_recording(tmp_path):
    impostor = tmp_path / "grl"
    impostor.mkdir()
    (impostor / "__init__.py").write_text("raise ImportError('the wrong grl')\n")
    run = subprocess.run(
        [sys.executable, "-P", "-m", "grl", "sim", "wall-follow", "--world", "corridor",
         "--seconds", "1", "--record", "run.mcap"],
        cwd=tmp_path, capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert "the wrong grl" not in run.stderr
    rec = read_mcap(tmp_path / "run.mcap")
    cycles = int(rec["metadata"]["grl.end"]["cycles"])
    assert [m["cycle"] for m in values(rec, "/grl/outputs/base")] == list(range(cycles))

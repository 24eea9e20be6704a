"""A terminal that closes (SIGHUP to its session) ends `grl sim` as Ctrl-C does: at a cycle
boundary, with the recording finished; the summary has nowhere to go, and the exit is quiet
(no traceback about the terminal that is gone)."""

from __future__ import annotations

import os
import sys
import time

import pexpect
import pytest
from observe_helpers import read_mcap, values

pytestmark = pytest.mark.slow  # a process on a pseudo-terminal


def test_a_closed_terminal_finishes_the_recording_and_exits_quietly(tmp_path):
    path = tmp_path / "run.mcap"
    child = pexpect.spawn(
        sys.executable,
        ["-m", "grl", "sim", "wall-follow", "--world", "corridor", "--realtime",
         "--seconds", "600", "--record", str(path)],
        cwd=str(tmp_path), timeout=60, encoding="utf-8",
    )  # fmt: skip
    deadline = time.monotonic() + 60
    while not path.exists():  # the recording is open: the run is on its way
        assert time.monotonic() < deadline, child.before
        time.sleep(0.05)
    time.sleep(1.0)  # some cycles run meanwhile; what ran is read from the file
    os.close(child.child_fd)  # the terminal goes away: the kernel sends SIGHUP, once
    deadline = time.monotonic() + 60
    while child.isalive():
        assert time.monotonic() < deadline, "grl sim went on after its terminal closed"
        time.sleep(0.05)
    assert child.exitstatus == 0, (child.exitstatus, child.signalstatus)
    rec = read_mcap(path)
    cycles = int(rec["metadata"]["grl.end"]["cycles"])
    assert cycles > 0
    assert [m["cycle"] for m in values(rec, "/grl/outputs/base")] == list(range(cycles))

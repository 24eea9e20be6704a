"""Ctrl-C and SIGTERM finish a recording: each host runs in a process group of its own
and the signal goes to the whole group, as a terminal's Ctrl-C does (the recording's
writer process gets it too and must leave the end to its host). The file is then read
back with `mcap` and replayed through the CLI."""

from __future__ import annotations

import re
import signal
import time

import pytest
from observe_helpers import Group, free_port, grl, read_mcap, values

pytestmark = pytest.mark.slow


@pytest.fixture
def group():
    """Start `grl` commands in groups of their own; whatever is left is killed at the end."""
    started: list[Group] = []

    def start(*args: str, stdin: str | None = None) -> Group:
        g = Group(*args, stdin=stdin)
        started.append(g)
        return g

    yield start
    for g in started:
        g.kill()


def complete(path, program: str | None = "examples/wall-follow.grl") -> int:
    """Check that the file holds cycles 0..N-1 on every channel of the program, ends with
    its end metadata, and (for a program's recording) replays; N."""
    rec = read_mcap(path)
    cycles = int(rec["metadata"]["grl.end"]["cycles"])
    assert cycles > 0
    if program is None:  # grl robot: no program, a pose per cycle
        assert len(rec["messages"]["/grl/pose"]) == cycles
        return cycles
    for topic in ("/grl/inputs/sonar", "/grl/outputs/base"):
        assert [m["cycle"] for m in values(rec, topic)] == list(range(cycles))
    run = grl("run", program, "--inputs", str(path), "--trace", "base")
    assert run.returncode == 0, run.stderr
    rows = run.stdout.splitlines()[1:]
    assert len(rows) == cycles
    return cycles


def wait_for_file(path, timeout: float = 60.0) -> None:
    end = time.monotonic() + timeout
    while not path.exists():
        assert time.monotonic() < end, f"no {path} after {timeout} s"
        time.sleep(0.05)


def wait_for_cycles(seconds: float) -> None:
    time.sleep(seconds)  # the run goes on meanwhile; what it did is read from the file


@pytest.mark.parametrize(
    "signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=["SIGINT", "SIGTERM", "SIGHUP"]
)
def test_a_signal_to_the_bridge_and_the_robot_finishes_both_recordings(group, tmp_path, signum):
    ep = f"tcp/127.0.0.1:{free_port()}"
    robot_file, bridge_file = tmp_path / "robot.mcap", tmp_path / "bridge.mcap"
    robot = group("robot", "--world", "corridor", "--listen", ep, "--record", str(robot_file))
    robot.wait_for("robot:")
    bridge = group(
        "bridge", "examples/wall-follow.grl", "--connect", ep, "--record", str(bridge_file)
    )
    bridge.wait_for("bridge:")
    wait_for_cycles(4)
    assert bridge.interrupt(signum) == 0, bridge.stderr
    assert robot.interrupt(signum) == 0, robot.stderr
    for g in (bridge, robot):
        assert "Traceback" not in g.stderr + g.stdout
        assert "KeyboardInterrupt" not in g.stderr
    ran = int(re.search(r"ran (\d+) cycles", bridge.stdout).group(1))
    assert complete(bridge_file) == ran
    served = int(re.search(r"served (\d+) cycles", robot.stdout).group(1))
    assert complete(robot_file, program=None) == served + 1  # and the sensors before the first


@pytest.mark.parametrize(
    "signum", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP], ids=["SIGINT", "SIGTERM", "SIGHUP"]
)
def test_a_signal_to_the_simulator_finishes_its_recording(group, tmp_path, signum):
    path = tmp_path / "run.mcap"
    sim = group(
        "sim", "wall-follow", "--world", "corridor", "--realtime", "--seconds", "600",
        "--record", str(path),
    )  # fmt: skip
    wait_for_file(path)  # the recording is open: the run is on its way
    wait_for_cycles(4)
    assert sim.interrupt(signum) == 0, sim.stderr
    assert "Traceback" not in sim.stderr + sim.stdout
    simulated = int(re.search(r"simulated (\d+) cycles", sim.stdout).group(1))
    assert "stopped by " in sim.stdout
    assert complete(path) == simulated


@pytest.mark.parametrize(
    "signum, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)], ids=["SIGINT", "SIGTERM"]
)
def test_a_signal_to_the_repl_finishes_its_recording(group, tmp_path, signum, status):
    path = tmp_path / "repl.mcap"
    repl = group(
        "repl", "examples/wall-follow.grl", "--sim", "corridor", "--record", str(path),
        stdin=",run\n",
    )  # fmt: skip
    repl.wait_for("running at 20 Hz")
    wait_for_cycles(3)
    assert repl.interrupt(signum) == status, repl.stderr
    assert "Traceback" not in repl.stderr + repl.stdout
    assert complete(path) > 20

"""`grl replay X.mcap` (issue 26): a recording run again through the program it holds or
another, compared cycle by cycle with what was recorded, drawn, and asked why at a
recorded cycle. The recordings are made by `grl sim --record` (a writer process)."""

from __future__ import annotations

import csv
import io
import shutil
from pathlib import Path

import pytest

pytest.importorskip("mcap", reason="needs grl[observe]")
pytestmark = pytest.mark.slow  # the recording's writer is a process

WANDER = Path(__file__).resolve().parents[2] / "examples" / "wander.grl"


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A 6-second wander run in the cluttered world, recorded, with its program moved
    away afterwards (the recording holds its source)."""
    from tests.cli_in_process import run_grl_in_process

    folder = tmp_path_factory.mktemp("replay")
    program = folder / "wander.grl"
    shutil.copy(WANDER, program)
    done = run_grl_in_process(
        ["sim", str(program), "--world", "cluttered", "--seconds", "6", "--record", "w.mcap"],
        cwd=folder,
    )
    assert done.returncode == 0, done.stderr
    program.unlink()
    return folder


def changed(folder: Path) -> Path:
    p = folder / "w2.grl"
    p.write_text(
        WANDER.read_text().replace(
            "(rt-vector away (if (< front 300) 0.0 80.0))", "(rt-vector away 0.0)"
        )
    )
    return p


def rows(text: str) -> list[list[str]]:
    return list(csv.reader(io.StringIO(text)))


def test_a_recording_replayed_through_its_own_program_is_identical(grl_cli, recorded):
    done = grl_cli("replay", "w.mcap", "--diff", cwd=recorded)
    assert done.returncode == 0, done.stderr
    assert done.stdout == "identical: 120 cycles, every output (base)\n"


def test_another_program_differs_from_the_first_cycle_the_traces_differ(grl_cli, recorded):
    other = changed(recorded)
    done = grl_cli("replay", "w.mcap", "--program", other, "--diff", cwd=recorded)
    assert done.returncode == 1
    # what each program makes of the recorded inputs, as grl run prints it
    shutil.copy(WANDER, recorded / "wander.grl")
    try:
        a = rows(grl_cli("run", recorded / "wander.grl", "--inputs", "w.mcap", cwd=recorded).stdout)
    finally:
        (recorded / "wander.grl").unlink()
    b = rows(grl_cli("run", other, "--inputs", "w.mcap", "--any-program", cwd=recorded).stdout)
    first = next(k for k, (x, y) in enumerate(zip(a[1:], b[1:])) if x != y)
    lines = done.stdout.splitlines()
    assert lines[0] == f"the outputs first differ at cycle {first}"
    differing = sum(1 for x, y in zip(a[1:], b[1:]) if x != y)
    assert lines[1] == f"  base: differs in {differing} of 120 cycles, by at most 80"
    assert "replaying it anyway" in done.stderr


def test_plot_draws_both_runs(grl_cli, recorded, tmp_path):
    out = tmp_path / "both.png"
    done = grl_cli("replay", "w.mcap", "--program", changed(recorded), "--plot", out, cwd=recorded)
    assert done.returncode == 0, done.stderr
    assert out.read_bytes().startswith(b"\x89PNG")


def test_at_a_recorded_cycle_why_and_a_value(grl_cli, recorded):
    shutil.copy(WANDER, recorded / "wander.grl")
    try:
        a = rows(
            grl_cli(
                "run",
                recorded / "wander.grl",
                "--inputs",
                "w.mcap",
                "--trace",
                "front,base",
                cwd=recorded,
            ).stdout
        )
    finally:
        (recorded / "wander.grl").unlink()
    done = grl_cli(
        "replay", "w.mcap", "--at", "40", "--value", "front", "--why", "base", cwd=recorded
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0] == f"front at cycle 40 = {a[41][2]}"
    assert lines[1] == f"base = {a[41][3]} at cycle 40"
    assert "won: the first active of (escape avoid wander)" in done.stdout


def test_mistakes_are_told(grl_cli, recorded):
    done = grl_cli("replay", "w.mcap", "--at", "3", cwd=recorded)
    assert (done.returncode, done.stderr) == (
        1,
        "error: --at C: say what to ask about it with --why NAME or --value EXPR\n",
    )
    done = grl_cli("replay", "w.mcap", "--at", "500", "--why", "base", cwd=recorded)
    assert done.returncode == 1
    assert "cycle 500 is not in the history (it keeps cycles 0 to 119)" in done.stderr
    done = grl_cli("replay", "nosuch.mcap", cwd=recorded)
    assert done.returncode == 1 and "nosuch.mcap" in done.stderr


def test_a_session_recorded_from_a_later_cycle_keeps_its_cycle_numbers(grl_cli, tmp_path):
    shutil.copy(WANDER, tmp_path / "wander.grl")
    script = ",step 5\n,record mid.mcap\n,step 10\n,record stop\n"
    done = grl_cli("repl", "wander.grl", "--sim", "cluttered", input=script, cwd=tmp_path)
    assert done.returncode == 0, done.stdout + done.stderr
    done = grl_cli("replay", "mid.mcap", "--diff", cwd=tmp_path)
    assert (
        "note: mid.mcap starts at cycle 5: replayed from the program's first state" in done.stderr
    )
    assert done.stdout == "identical: 10 cycles, every output (base)\n"  # wander's first state
    done = grl_cli("replay", "mid.mcap", "--at", "3", "--value", "front", cwd=tmp_path)
    assert "cycle 3 is not in the history (it keeps cycles 5 to 14)" in done.stderr

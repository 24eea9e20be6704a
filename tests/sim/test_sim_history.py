"""`grl sim --history S --at C --why NAME / --value EXPR` (issue 26): the run's history
answers the debugger's questions about one of its cycles when the run is over, checked
against the trace `grl sim --csv` writes of the same run."""

from __future__ import annotations

import csv

WANDER = "examples/wander.grl"


def test_at_a_cycle_of_the_run_a_value_and_why(grl_cli, tmp_path):
    out = tmp_path / "t.csv"
    done = grl_cli(
        "sim", WANDER, "--world", "cluttered", "--seconds", "5", "--quiet",
        "--trace", "front,blocked?", "--csv", out,
        "--at", "40", "--value", "front", "--why", "base",
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    rows = list(csv.reader(out.open()))
    assert rows[0][:4] == ["cycle", "time", "front", "blocked?"]
    front, blocked = rows[41][2], rows[41][3]
    assert f"front at cycle 40 = {front}\n" in done.stdout
    winner = "avoid" if blocked == "#t" else "wander"
    assert f"{winner} won: the first active of (escape avoid wander)" in done.stdout
    assert "base = (rt-vector" in done.stdout.split("front at cycle 40")[1]


def test_the_history_keeps_what_it_is_told_and_questions_need_a_cycle(grl_cli):
    done = grl_cli(
        "sim",
        WANDER,
        "--seconds",
        "5",
        "--quiet",
        "--history",
        "1",
        "--at",
        "10",
        "--value",
        "front",
    )
    assert done.returncode == 1
    assert done.stderr == "error: cycle 10 is not in the history (it keeps cycles 80 to 99)\n"
    done = grl_cli(
        "sim", WANDER, "--seconds", "1", "--at", "3", "--value", "front", "--history", "0"
    )
    assert (done.returncode, done.stderr) == (
        1,
        "error: --at C asks the history: not with --history 0\n",
    )
    done = grl_cli("sim", WANDER, "--seconds", "1", "--at", "3")
    assert (
        done.stderr == "error: --at C: say what to ask about it with --why NAME or --value EXPR\n"
    )
    done = grl_cli("sim", WANDER, "--seconds", "1", "--history", "-2")
    assert done.returncode == 2 and "seconds must be a finite number, 0 or more: -2" in done.stderr

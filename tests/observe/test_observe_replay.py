"""`grl run FILE --inputs REC.mcap`: the recorded run again, cycle for cycle."""

from __future__ import annotations

import csv

import pytest
from observe_helpers import EXAMPLES, grl, read_mcap, values

from grl.reader import read_all


def scheme_value(text: str) -> object:
    """A trace cell as JSON would hold it: (rt-vector a b) as {"rotation": a, ...}."""
    [datum] = read_all(text, "<trace>")
    if hasattr(datum, "car"):  # a group's constructor call
        items = []
        while hasattr(datum, "car"):
            items.append(datum.car)
            datum = datum.cdr
        return {"rotation": items[1], "translation": items[2]}
    return datum


@pytest.mark.parametrize(
    "program, world, watch",
    [
        ("patrol.grl", "arena", "visited"),
        ("wall-follow.grl", "corridor", "front"),
    ],
)
def test_a_replay_gives_every_output_of_every_cycle_again(tmp_path, program, world, watch):
    rec = tmp_path / "run.mcap"
    r = grl(
        "sim",
        str(EXAMPLES / program),
        "--world",
        world,
        "--seconds",
        "40",
        "--record",
        str(rec),
        "--watch",
        watch,
    )
    assert r.returncode == 0, r.stderr
    recorded = read_mcap(rec)
    base = values(recorded, "/grl/outputs/base")
    watched = values(recorded, f"/grl/signals/{watch}")
    assert len(base) == 800
    assert len({(m["value"]["rotation"], m["value"]["translation"]) for m in base}) > 20

    replay = grl("run", str(EXAMPLES / program), "--inputs", str(rec), "--trace", f"base,{watch}")
    assert replay.returncode == 0, replay.stderr
    rows = list(csv.reader(replay.stdout.splitlines()))
    assert rows[0] == ["cycle", "time", "base", watch]
    assert len(rows) - 1 == len(base)
    for row, b, w in zip(rows[1:], base, watched):
        assert int(row[0]) == b["cycle"] and float(row[1]) == b["time"]
        assert scheme_value(row[2]) == b["value"], f"cycle {row[0]}"
        assert scheme_value(row[3]) == w["value"], f"cycle {row[0]}"


def test_a_program_with_other_inputs_is_refused(tmp_path):
    rec = tmp_path / "patrol.mcap"
    assert (
        grl("sim", str(EXAMPLES / "patrol.grl"), "--cycles", "20", "--record", str(rec)).returncode
        == 0
    )
    r = grl("run", str(EXAMPLES / "wall-follow.grl"), "--inputs", str(rec))
    assert r.returncode == 1
    assert f"{rec} records the input pose-x, which " in r.stderr
    assert "does not define (its inputs: sonar)" in r.stderr
    assert "Traceback" not in r.stderr and r.stdout == ""


def test_a_program_missing_from_the_recording_is_refused(tmp_path):
    rec = tmp_path / "patrol.mcap"
    assert (
        grl("sim", str(EXAMPLES / "patrol.grl"), "--cycles", "20", "--record", str(rec)).returncode
        == 0
    )
    more = tmp_path / "more.grl"
    more.write_text(f'(include "{EXAMPLES / "patrol.grl"}")\n(define-input bumper #f)\n')
    r = grl("run", str(more), "--inputs", str(rec))
    assert r.returncode == 1
    assert f"{more} has the input bumper, which {rec} does not record" in r.stderr


def test_an_input_of_another_type_is_refused(tmp_path):
    rec = tmp_path / "wall.mcap"
    assert (
        grl(
            "sim",
            str(EXAMPLES / "wall-follow.grl"),
            "--world",
            "corridor",
            "--cycles",
            "20",
            "--record",
            str(rec),
        ).returncode
        == 0
    )
    scalar = tmp_path / "scalar.grl"
    scalar.write_text("(define-input sonar 3000.0)\n(define-output base (rt-vector 0.0 sonar))\n")
    r = grl("run", str(scalar), "--inputs", str(rec))
    assert r.returncode == 1
    assert (
        f"{rec} does not fit the program: cycle 0: input sonar wants a scalar, "
        "got a vector of 16" in r.stderr
    )
    assert r.stdout == ""


def test_not_a_recording(tmp_path):
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"not an mcap file at all")
    r = grl("run", str(EXAMPLES / "patrol.grl"), "--inputs", str(bad))
    assert r.returncode == 1
    assert r.stderr == f"error: {bad}: not an MCAP file (it does not start as one does)\n"
    assert "Traceback" not in r.stderr

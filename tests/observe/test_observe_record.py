"""`grl sim --record FILE.mcap`: the file Foxglove opens, read back with `mcap`."""

from __future__ import annotations

import json

from observe_helpers import EXAMPLES, grl, read_mcap, values

CYCLES = 120


def test_a_recording_has_every_channel_with_its_schema(tmp_path):
    rec = tmp_path / "patrol.mcap"
    r = grl(
        "sim",
        str(EXAMPLES / "patrol.grl"),
        "--cycles",
        str(CYCLES),
        "--record",
        str(rec),
        "--watch",
        "visited,waypoints-x",
    )
    assert r.returncode == 0, r.stderr
    got = read_mcap(rec)
    ch = got["channels"]
    for name in ("pose-x", "pose-y", "heading"):
        assert ch[f"/grl/inputs/{name}"][:2] == ("grl.number", "jsonschema")
        assert ch[f"/grl/inputs/{name}"][3] == "json"
    base = json.loads(ch["/grl/outputs/base"][2])
    assert base["title"] == "grl.rt-vector"
    assert base["properties"]["value"]["properties"] == {
        "rotation": {"type": "number"},
        "translation": {"type": "number"},
    }
    assert json.loads(ch["/grl/signals/visited"][2])["properties"]["value"] == {"type": "integer"}
    wx = json.loads(ch["/grl/signals/waypoints-x"][2])["properties"]["value"]
    assert wx == {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4}
    assert ch["/grl/plans"][:2] == ("grl.plans", "jsonschema")
    assert ch["/grl/log"][:2] == ("foxglove.Log", "protobuf")
    assert ch["/grl/pose"][:2] == ("foxglove.PoseInFrame", "protobuf")
    assert ch["/grl/sonar"][:2] == ("foxglove.LaserScan", "protobuf")
    assert ch["/grl/world"][:2] == ("foxglove.SceneUpdate", "protobuf")
    assert ch["/grl/path"][:2] == ("foxglove.SceneUpdate", "protobuf")


def test_one_message_per_cycle_each_dt_apart(tmp_path):
    rec = tmp_path / "wall.mcap"
    r = grl(
        "sim",
        str(EXAMPLES / "wall-follow.grl"),
        "--world",
        "corridor",
        "--cycles",
        str(CYCLES),
        "--dt",
        "0.1",
        "--record",
        str(rec),
        "--watch",
        "front",
    )
    assert r.returncode == 0, r.stderr
    got = read_mcap(rec)
    for topic in (
        "/grl/inputs/sonar",
        "/grl/outputs/base",
        "/grl/signals/front",
        "/grl/plans",
        "/grl/pose",
        "/grl/sonar",
    ):
        times = [t for t, _ in got["messages"][topic]]
        assert len(times) == CYCLES, topic
        assert times == [round(k * 0.1 * 1e9) for k in range(CYCLES)], topic
    sonar = values(got, "/grl/inputs/sonar")
    assert [m["cycle"] for m in sonar] == list(range(CYCLES))
    assert all(len(m["value"]) == 16 for m in sonar)
    # the program's own computation, recorded: front is the least of sonars 15, 0, 1
    for s, f in zip(sonar, values(got, "/grl/signals/front")):
        assert f["value"] == min(s["value"][15], s["value"][0], s["value"][1])
    assert len(got["messages"]["/grl/world"]) == 1  # latched: once


def test_the_metadata_says_how_to_replay(tmp_path):
    rec = tmp_path / "patrol.mcap"
    program = EXAMPLES / "patrol.grl"
    r = grl("sim", str(program), "--cycles", "10", "--record", str(rec))
    assert r.returncode == 0, r.stderr
    meta = read_mcap(rec)["metadata"]
    assert meta["grl"]["program"] == str(program)
    assert meta["grl"]["digest"].startswith("sha256:")  # tests/observe/test_observe_program.py
    assert meta["grl"]["dt"] == "0.05"
    assert json.loads(meta["grl"]["inputs"]) == ["pose-x", "pose-y", "heading"]
    assert meta["grl.end"] == {"cycles": "10"}


def test_plans_and_log_say_what_the_plans_did(tmp_path):
    rec = tmp_path / "patrol.mcap"
    r = grl("sim", str(EXAMPLES / "patrol.grl"), "--cycles", "200", "--record", str(rec))
    assert r.returncode == 0, r.stderr
    got = read_mcap(rec)
    plans = values(got, "/grl/plans")
    first = {p["name"]: p for p in plans[0]["plans"]}
    assert first["patrol"]["kind"] == "plan" and first["patrol"]["running"] is True
    assert first["patrol"]["state"].startswith("patrol: ")
    assert first["go-to"] == {
        "name": "go-to",
        "kind": "action",
        "running": False,
        "state": "go-to: idle",
    }
    texts = [data for _, data in got["messages"]["/grl/log"]]  # foxglove.Log: text inside
    assert any(b"patrol started" in t for t in texts)
    assert any(b"go-to started" in t for t in texts) and any(b"go-to stopped" in t for t in texts)


def test_a_record_name_must_be_csv_or_mcap(tmp_path):
    r = grl("sim", str(EXAMPLES / "patrol.grl"), "--record", str(tmp_path / "run.bag"))
    assert r.returncode == 2
    assert "name a .csv or an .mcap file" in r.stderr


def test_without_the_extra_the_error_says_how_to_install_it(tmp_path):
    """foxglove-sdk and mcap are imported only when asked for; missing, one line says
    which extra to install."""
    import subprocess
    import sys

    hide = (
        "import sys; sys.modules['foxglove'] = None; sys.modules['mcap'] = None; "
        "import grl.observe; assert 'foxglove' not in [m for m in sys.modules "
        "if sys.modules[m] is not None and m.startswith('foxglove')]; "
        "from grl.cli import main; sys.exit(main(sys.argv[1:]))"
    )
    for args in (
        [
            "sim",
            str(EXAMPLES / "patrol.grl"),
            "--cycles",
            "3",
            "--record",
            str(tmp_path / "run.mcap"),
        ],
        ["sim", str(EXAMPLES / "patrol.grl"), "--cycles", "3", "--foxglove"],
        ["run", str(EXAMPLES / "patrol.grl"), "--inputs", str(tmp_path / "r.mcap")],
    ):
        r = subprocess.run(
            [sys.executable, "-c", hide, *args], capture_output=True, text=True, timeout=120
        )
        assert r.returncode == 1, r.stderr
        assert r.stderr.strip().endswith("pip install 'grl[observe]'"), r.stderr
        assert "Traceback" not in r.stderr
    r = grl("sim", str(EXAMPLES / "patrol.grl"), "--cycles", "3")  # and without: as before
    assert r.returncode == 0

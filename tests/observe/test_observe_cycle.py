"""What a recording reads each cycle (Runtime.sampler) and how it encodes it: every value
and plan state in the file, read back with `mcap`, is what the public API gave for that
cycle; the hand-made protobuf of /grl/pose and /grl/sonar decodes as foxglove-sdk's own."""

from __future__ import annotations

import json
import math
import random

import numpy as np
import pytest
from observe_helpers import EXAMPLES, read_mcap, values
from protobuf_helpers import fields

from grl import GrlError, Runtime
from grl.observe import Observer

PROGRAM = """
(define-input sonar (make-vector 3 1000.0))
(define-input mode 'idle)
(define-signal near (< sonar 500.0))
(define-signal count cycle)
(define-signal turn (behavior 0.5 (rt-vector (* 2 cycle) 300.0)))
(define-output base (rt-vector 0.0 (if (eq? mode 'go) 200.0 0.0)))
"""
NAMES = ["sonar", "mode", "near", "count", "turn", "base"]


def as_json(v: object) -> object:
    """docs/observe.md's table, written out independently of grl's encoder."""
    if hasattr(v, "_asdict"):
        return {f: as_json(p) for f, p in v._asdict().items()}
    if isinstance(v, np.ndarray):
        return [as_json(x) for x in v.tolist()]
    if type(v).__name__ == "Symbol":
        return v.name
    return v


def feed(rt: Runtime, k: int) -> None:
    readings = [math.inf if k % 3 == 0 else 200.0 + k, 900.0 - 50 * k, -math.inf]
    rt.set_input("sonar", readings)
    rt.set_input("mode", "go" if k % 2 else "idle")


def test_the_sampler_reads_what_value_running_and_plan_state_give():
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / "patrol.grl"))
    names = ["pose-x", "heading", "base", "visited"]
    rt.step()
    read = rt.sampler(names, ["go-to", "patrol"])
    seen = set()
    for _ in range(300):
        rt.set_input("pose-x", rt.value("pose-x") + 7.0)
        rt.step()
        got = read()
        assert got[: len(names)] == tuple(
            tuple(rt.value(n)) if n == "base" else rt.value(n) for n in names
        )
        assert got[len(names)] == (rt.running("go-to"), None)
        assert got[len(names) + 1] == (rt.running("patrol"), rt.plan_state("patrol"))
        seen.add(got[-1][1])
    assert len(seen) > 1  # the plan moved through states, and the sampler followed


def test_a_sampler_copies_vectors_unless_told_otherwise():
    rt = Runtime(dt=0.05)
    rt.eval(PROGRAM)
    rt.set_input("sonar", [100.0, 2000.0, 300.0])
    rt.step()
    copy = rt.sampler(["sonar"])()[0]
    copy[0] = 99.0  # the host's own array: the program's stays as it was
    assert rt.value("sonar").tolist() == [100.0, 2000.0, 300.0]
    assert rt.sampler(["sonar", "near"], vector=np.ndarray.tolist)() == (
        [100.0, 2000.0, 300.0],
        [True, False, True],
    )


def test_a_sampler_of_an_older_program_refuses_and_names_must_exist():
    rt = Runtime(dt=0.05)
    rt.eval(PROGRAM)
    rt.step()
    read = rt.sampler(["count"])
    rt.eval("(define-signal count (* 2 cycle))")
    rt.step()
    with pytest.raises(GrlError, match="made for another step function"):
        read()
    assert rt.sampler(["count"])() == (2,)
    with pytest.raises(GrlError, match="no signal named cnt"):
        rt.sampler(["cnt"])
    with pytest.raises(GrlError, match="count is not an action or plan"):
        rt.sampler([], ["count"])


def test_every_recorded_value_is_its_json(tmp_path):
    rec = tmp_path / "run.mcap"
    rt = Runtime(dt=0.05)
    rt.eval(PROGRAM)
    obs = Observer(rt, record=str(rec), watch=["near", "count", "turn"])
    want: dict[str, list] = {n: [] for n in NAMES}
    try:
        for k in range(600):  # more than one batch to the writer
            feed(rt, k)
            rt.step()
            obs.publish()
            for n in NAMES:
                want[n].append(as_json(rt.value(n)))
    finally:
        obs.close()
    got = read_mcap(rec)
    topic = {"sonar": "/grl/inputs/sonar", "mode": "/grl/inputs/mode", "base": "/grl/outputs/base"}
    for n in NAMES:
        messages = values(got, topic.get(n, f"/grl/signals/{n}"))
        assert [m["cycle"] for m in messages] == list(range(600)), n
        assert [m["value"] for m in messages] == want[n], n
    # ±inf as the documented 1e999, which JSON readers take as infinity
    raw = got["messages"]["/grl/inputs/sonar"][0][1]
    assert raw.startswith(b'{"cycle":0,') and b"[1e999," in raw and b",-1e999]" in raw


def test_each_cycle_of_plans_is_what_plan_state_said(tmp_path):
    rec = tmp_path / "patrol.mcap"
    rt = Runtime(dt=0.05)
    rt.load(str(EXAMPLES / "patrol.grl"))
    obs = Observer(rt, record=str(rec))
    want = []
    try:
        for k in range(400):
            rt.set_input("pose-x", 10.0 * k)
            rt.step()
            obs.publish()
            want.append(
                [
                    ["go-to", "action", rt.running("go-to"), None],
                    ["patrol", "plan", rt.running("patrol"), rt.plan_state("patrol")],
                ]
            )
    finally:
        obs.close()
    plans = values(read_mcap(rec), "/grl/plans")
    assert [p["cycle"] for p in plans] == list(range(400))
    for p, w in zip(plans, want):
        rows = [[r["name"], r["kind"], r["running"], r["state"]] for r in p["plans"]]
        w[0][3] = "go-to: running" if w[0][2] else "go-to: idle"
        assert rows == w, p["cycle"]
    assert len({p["plans"][1]["state"] for p in plans}) > 1


# --- the hand-made protobuf ------------------------------------------------------------


def decode(data: bytes, messages: dict) -> dict:
    """A protobuf message as {field: value} (`messages`: which fields hold messages, and
    theirs); a field left out reads as zero, so both encoders' choices compare equal."""
    out = {f: decode(v, messages[f]) if f in messages else v for f, v in fields(data).items()}
    return {f: v for f, v in out.items() if v not in (0, 0.0, b"", {})}


POSE = {1: {}, 2: {}}  # position, orientation
MESSAGES = {1: {}, 3: POSE}  # timestamp, pose


def test_pose_and_scan_decode_as_foxglove_sdks_own():
    from foxglove import messages as m

    from grl.observe.encode import encode

    def pose(x, y, heading):
        return m.Pose(
            position=m.Vector3(x=x / 1000, y=y / 1000, z=0.0),
            orientation=m.Quaternion(
                x=0.0, y=0.0, z=math.sin(heading / 2), w=math.cos(heading / 2)
            ),
        )

    def stamp(t):
        sec = math.floor(t)
        return m.Timestamp(sec=sec, nsec=min(round((t - sec) * 1e9), 999_999_999))

    rng = random.Random(15)
    cases = [(0.0, 0.0, 0.0, 0.0), (3.05, 1200.5, -40.25, math.pi)]
    cases += [
        (rng.uniform(0, 1e5), rng.uniform(-9e3, 9e3), rng.uniform(-9e3, 9e3), rng.uniform(-7, 7))
        for _ in range(50)
    ]
    for t, x, y, heading in cases:
        mine = encode("pose", (t, x, y, heading))
        sdk = m.PoseInFrame(timestamp=stamp(t), frame_id="world", pose=pose(x, y, heading))
        assert decode(mine, MESSAGES) == decode(sdk.encode(), MESSAGES)
        for n in (0, 1, 16):
            ranges = np.array([rng.uniform(0, 5000) for _ in range(n)])
            if n:
                ranges[0] = math.inf
            edge = ranges - 90.0  # as the simulator reads them; the scan is from the centre
            mine = encode("scan", (t, x, y, heading, edge.tobytes(), 90.0))
            sdk = m.LaserScan(
                timestamp=stamp(t),
                frame_id="world",
                pose=pose(x, y, heading),
                start_angle=0.0,
                end_angle=2 * math.pi * (n - 1) / max(n, 1),
                ranges=((edge + 90.0) / 1000).tolist(),
            )
            assert decode(mine, MESSAGES) == decode(sdk.encode(), MESSAGES)


def test_a_recording_without_orjson_writes_the_same(tmp_path, monkeypatch):
    from grl.observe import values as encoding

    schema = {"properties": {"value": {"type": "array", "items": {"type": "number"}}}}
    fast = encoding.value_encoder(schema)
    monkeypatch.setattr(encoding, "orjson", None)
    slow = encoding.value_encoder(schema)
    for v in ([1.5, -0.0, 1e-05, 1e16, 123456789.123], [math.inf, 2.0], [math.nan]):
        assert json.loads(fast(3, 0.15000000000000002, v)) == json.loads(slow(3, 0.15, v))
    assert slow(0, 0.0, [math.inf, math.nan]) == b'{"cycle":0,"time":0.0,"value":[1e999,null]}'

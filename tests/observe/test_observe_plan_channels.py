"""/grl/plans/NAME and /grl/arbitration/NAME (issue 26): one channel per plan and action,
one per arbitration, recorded in MCAP, each message checked against a trace of the same
run (what Runtime.plan_state, running and the behaviors' activations said each cycle)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from observe_helpers import read_mcap, values

from grl import Runtime
from grl.sim import Simulation, load_world

pytest.importorskip("mcap", reason="needs grl[observe]")
pytestmark = pytest.mark.slow  # the recording's writer is a process

PATROL = Path(__file__).resolve().parents[2] / "examples" / "patrol.grl"


def test_each_plan_and_arbitration_has_its_channel_and_says_when_it_changes(tmp_path):
    from grl.observe import Observer, watch_simulation

    rt = Runtime(dt=0.05)
    rt.load(str(PATROL))
    sim = Simulation(rt, load_world("arena"))
    obs = Observer(rt, record=str(tmp_path / "p.mcap"), program=str(PATROL))
    watch_simulation(obs, sim)
    trace = []
    for _ in range(300):
        sim.step()
        obs.publish()
        states = {
            n: (rt.running(n), rt.plan_state(n) if n == "patrol" else None)
            for n in ("patrol", "go-to")
        }
        acts = [rt.value(b)["activation-level"] for b in ("go-to", "stand-still")]
        trace.append((rt.cycle - 1, rt.time, states, acts))
    obs.close()
    recording = read_mcap(tmp_path / "p.mcap")
    assert json.loads(recording["channels"]["/grl/plans/patrol"][2])["title"] == "grl.plan"
    assert (
        json.loads(recording["channels"]["/grl/arbitration/base"][2])["title"] == "grl.arbitration"
    )

    expected, last, ids = [], None, {}
    for cycle, t, states, _ in trace:
        running, state = states["patrol"]
        if (running, state) != last:
            last = (running, state)
            expected.append(
                {
                    "cycle": cycle,
                    "time": round(t, 9),
                    "running": running,
                    "state": state,
                    "state_id": ids.setdefault(state, len(ids)),
                }
            )
    assert values(recording, "/grl/plans/patrol") == expected

    got = values(recording, "/grl/plans/go-to")  # an action: running or idle
    changes = [
        c
        for c, (_, _, s, _), (_, _, p, _) in zip(range(1, 300), trace[1:], trace)
        if s["go-to"][0] != p["go-to"][0]
    ]
    assert [m["cycle"] for m in got] == [0, *changes]
    assert [m["running"] for m in got] == [trace[m["cycle"]][2]["go-to"][0] for m in got]

    expected, last = [], None
    for cycle, t, _, (go, stand) in trace:
        position = 0 if go is True else 1 if stand is True else -1  # behavior-or: the first
        if position != last:
            last = position
            winner = ["go-to", "stand-still"][position] if position >= 0 else ""
            expected.append(
                {"cycle": cycle, "time": round(t, 9), "winner": winner, "position": position}
            )
    assert values(recording, "/grl/arbitration/base") == expected
    assert len(expected) > 2  # go-to and stand-still take turns

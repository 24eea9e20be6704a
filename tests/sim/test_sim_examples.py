"""The bundled examples on the simulator: each is checked for its outcome."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from grl import Runtime
from grl.sim import Simulation, load_world

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


# every example works with both sonar models: one ray per sonar, or sector minima
# (what a lidar scan becomes on a real robot, docs/bridge.md)
pytestmark = pytest.mark.parametrize("sonar", ["ray", "sector"])


def simulate(example: str, world: str, sonar: str, dt: float = 0.05) -> Simulation:
    rt = Runtime(dt=dt)
    rt.load(str(EXAMPLES / example))
    return Simulation(rt, load_world(world), sonar=sonar)


def test_wander_roams_every_world_without_collisions(sonar):
    for world in ("arena", "corridor", "cluttered"):
        sim = simulate("wander.grl", world, sonar)
        sim.run(1200)  # a minute
        assert sim.robot.collisions == 0, world
        assert sim.robot.odometer > 10_000, world


def test_graded_blending_reaches_the_goal_through_the_clutter(sonar):
    sim = simulate("graded.grl", "cluttered", sonar)
    sim.run(1800)
    r = sim.robot
    assert math.hypot(4300 - r.x, 4300 - r.y) < 320
    assert r.collisions == 0


def test_patrol_visits_the_waypoints_in_order(sonar):
    sim = simulate("patrol.grl", "arena", sonar)
    expected = [(1000, 1000), (3000, 1000), (3000, 3000), (1000, 3000)] * 2
    reached = []
    for _ in range(2400):
        sim.step()
        if sim.rt.value("visited") > len(reached):
            reached.append((sim.robot.x, sim.robot.y))
    assert len(reached) == 8
    for (x, y), (ex, ey) in zip(reached, expected):
        assert math.hypot(x - ex, y - ey) < 200
    assert not sim.rt.running("patrol")
    assert sim.robot.collisions == 0


def test_the_language_reference_example_runs(sonar):
    sim = simulate("spec-example.grl", "arena", sonar)
    sim.run(600)
    assert sim.robot.collisions == 0
    assert not sim.rt.running("patrol")  # three laps of drive + sleep are done
    assert sim.robot.odometer > 3000


def test_fetch_runs_plans_that_call_plans_with_arguments(sonar):
    sim = simulate("fetch.grl", "arena", sonar)
    carried = []
    for _ in range(1800):
        sim.step()
        if sim.rt.value("carrying") and not carried[-1:] == [True]:
            carried.append(True)
            # picked up at the first, then the second, item
            item = [(3000, 1000), (3000, 3000)][len([c for c in carried if c]) - 1]
            assert math.hypot(sim.robot.x - item[0], sim.robot.y - item[1]) < 200
        elif not sim.rt.value("carrying") and carried[-1:] == [True]:
            carried.append(False)  # put down at home
            assert math.hypot(sim.robot.x - 1000, sim.robot.y - 1000) < 200
    assert carried == [True, False, True, False]
    assert sim.rt.value("delivered") == 2
    assert not sim.rt.running("errands") and sim.robot.collisions == 0

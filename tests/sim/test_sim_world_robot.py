"""The simulator's world and robot: sonar ranges, collisions, odometry, determinism."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from grl import GrlError, Runtime
from grl.sim import Robot, Simulation, World, load_world
from grl.sim.simulation import PATH_POINTS
from grl.sim.world import world_from_dict

BOX = {
    "name": "box",
    "size": [4000, 4000],
    "walls": [[0, 0, 4000, 0], [4000, 0, 4000, 4000], [4000, 4000, 0, 4000], [0, 4000, 0, 0]],
    "start": [2000, 2000, 0.0],
}


def test_sonar_ranges_from_the_rim_to_the_walls():
    world = world_from_dict(BOX)
    robot = Robot(1000, 2000, 0.0)
    ranges = robot.sonar(world)
    assert ranges.shape == (16,)
    # sonar 0 looks along +x: the wall at x=4000 is 3000 away, less the radius;
    # sonar 8 looks along -x: the wall at x=0 is 1000 away
    assert ranges[0] == pytest.approx(2800.0)
    assert ranges[8] == pytest.approx(800.0)
    assert ranges[4] == pytest.approx(1800.0)  # +y, 90 degrees counter-clockwise
    # 22.5 degrees off the axis the ray is longer by 1/cos, past the 3000 mm range
    assert 3000 / math.cos(math.radians(22.5)) - 200 > robot.sonar_range
    assert ranges[1] == robot.sonar_range
    assert ranges[9] == pytest.approx(1000 / math.cos(math.radians(22.5)) - 200)


def test_sonar_sees_round_obstacles_and_saturates_at_its_range():
    world = world_from_dict(
        {
            **BOX,
            "obstacles": [[20500, 20000, 100]],
            "size": [40000, 40000],
            "walls": [],
            "start": [20000, 20000, 0.0],
        }
    )
    robot = Robot(20000, 20000, 0.0)  # far from the world's boundary
    ranges = robot.sonar(world)
    assert ranges[0] == pytest.approx(200.0)  # 2500-100 = 2400, from 2000, less the rim
    assert ranges[8] == pytest.approx(robot.sonar_range)


def test_a_move_into_a_wall_is_refused_and_sets_the_bumper_once():
    world = world_from_dict(BOX)
    robot = Robot(3700, 2000, 0.0)
    for _ in range(20):
        robot.drive(world, 0.0, 500.0, 0.1)
    assert robot.bumper is True
    assert robot.collisions == 1  # one collision, however long it pushes
    assert robot.x <= 4000 - robot.radius  # touching at most, never inside
    robot.drive(world, 0.0, -500.0, 0.1)
    assert robot.bumper is False and robot.odometer > 0


def test_speeds_are_limited():
    world = world_from_dict({**BOX, "walls": []})
    robot = Robot(2000, 2000, 0.0)
    robot.drive(world, 100.0, 10_000.0, 1.0)
    assert robot.odometer == pytest.approx(robot.max_speed)
    assert robot.heading == pytest.approx(robot.max_turn % (2 * math.pi))


def _program(dt: float = 0.05) -> Runtime:
    rt = Runtime(dt=dt)
    rt.eval("""
(define-input sonar (make-vector 16 3000.0))
(define-input bumper #f)
(define-input odometer 0.0)
(define-signal front (vector-min (vector-region-circular sonar 15 3)))
(define-output base (if (< front 600) (rt-vector 1.0 0.0) (rt-vector 0.0 400.0)))
""")
    return rt


def test_a_simulation_feeds_sensors_and_drives_from_base():
    sim = Simulation(_program(), load_world("arena"))
    assert sim.sensors == ["sonar", "bumper", "odometer"]
    sim.run(400)
    assert sim.robot.collisions == 0
    assert sim.robot.odometer > 4000
    assert sim.rt.value("odometer") == pytest.approx(sim.robot.odometer, abs=25)


def test_runs_are_deterministic():
    a, b = (Simulation(_program(), load_world("cluttered")) for _ in range(2))
    a.run(300)
    b.run(300)
    assert (a.robot.x, a.robot.y, a.robot.heading) == (b.robot.x, b.robot.y, b.robot.heading)


def test_the_path_stays_bounded_on_long_runs():
    sim = Simulation(_program(), load_world("arena"))
    sim.run(3 * PATH_POINTS)
    assert len(sim.path) <= PATH_POINTS + 1


def test_a_program_without_base_is_refused():
    rt = Runtime()
    rt.eval("(define-signal x 1)")
    with pytest.raises(GrlError, match="no output base"):
        Simulation(rt, load_world("arena"))


def test_unknown_worlds_name_the_bundled_ones():
    with pytest.raises(GrlError, match="arena, cluttered, corridor"):
        load_world("moon")


def test_world_files_load(tmp_path):
    path = tmp_path / "w.json"
    path.write_text('{"walls": [[0, 0, 10, 0]], "obstacles": [[5, 5, 1]], "start": [1, 2, 0]}')
    w = load_world(str(path))
    assert isinstance(w, World) and w.start == (1.0, 2.0, 0.0)
    # the file's wall, then the edges of the default 4000 x 4000 size: the boundary
    assert np.array_equal(
        w.walls,
        [
            [0, 0, 10, 0],
            [0, 0, 4000, 0],
            [4000, 0, 4000, 4000],
            [4000, 4000, 0, 4000],
            [0, 4000, 0, 0],
        ],
    )
    path.write_text("{nope")
    with pytest.raises(GrlError, match=r"w.json:1:2: world file is not JSON"):
        load_world(str(path))


def _laps(sim: Simulation, cycles: int, centre: tuple[float, float]) -> float:
    """Turns of the robot around `centre` (positive: counter-clockwise)."""
    last = math.atan2(sim.robot.y - centre[1], sim.robot.x - centre[0])
    total = 0.0
    for _ in range(cycles):
        sim.step()
        a = math.atan2(sim.robot.y - centre[1], sim.robot.x - centre[0])
        total += (a - last + math.pi) % (2 * math.pi) - math.pi
        last = a
    return total / (2 * math.pi)


@pytest.mark.parametrize("sonar", ["ray", "sector"])
def test_the_wall_follower_laps_the_corridor_without_collisions(sonar):
    rt = Runtime(dt=0.05)
    rt.load(str(Path(__file__).resolve().parents[2] / "examples" / "wall-follow.grl"))
    sim = Simulation(rt, load_world("corridor"), sonar=sonar)
    laps = _laps(sim, 3000, (3000, 2000))  # 150 simulated seconds
    assert laps >= 3.0
    assert sim.robot.collisions == 0


def test_size_is_a_boundary_the_robot_cannot_leave():
    world = world_from_dict({"size": [2000, 1000], "walls": [], "start": [1000, 500, 0.0]})
    robot = Robot(*world.start)
    for _ in range(100):
        robot.drive(world, 0.0, 600.0, 0.1)
    assert robot.x <= 2000 - robot.radius and robot.collisions == 1
    assert robot.sonar(world)[0] == pytest.approx(2000 - robot.x - robot.radius)
    assert robot.sonar(world)[8] == pytest.approx(robot.x - robot.radius)  # the edge x = 0
    assert robot.sonar(world)[4] == pytest.approx(300.0)  # y = 500 to the edge at 1000


@pytest.mark.parametrize(
    "data, message",
    [
        (
            {"walls": [[0, 0, 10]]},
            r"world w: walls\[0\] must be 4 finite numbers \[x1, y1, x2, y2\], not \[0, 0, 10\]",
        ),
        ({"walls": [[0, 0, 10, "x"]]}, r"walls\[0\] must be 4 finite numbers"),
        ({"walls": "none"}, r"world w: walls must be a list, not \"none\""),
        ({"obstacles": [[1, 2]]}, r"obstacles\[0\] must be 3 finite numbers \[x, y, radius\]"),
        ({"obstacles": [[100, 100, -5]]}, r"obstacles\[0\] has a radius of -5, not above 0"),
        (
            {"wals": []},
            r"world w: unknown key 'wals' \(a world has name, size, walls, "
            r"obstacles, start\)",
        ),
        ({"size": [0, 100]}, r"size must be two lengths above zero, not \[0.0, 100.0\]"),
        ({"size": [100]}, r"size must be 2 finite numbers \[width, height\], not \[100\]"),
        ({"start": [5000, 10, 0]}, r"start \(5000, 10\) is outside its size 4000 x 4000"),
        ({"start": [1, 2]}, r"start must be 3 finite numbers \[x, y, heading\]"),
        ({"name": 5}, r"name must be a string, not 5"),
        ([1, 2], r"a world file holds one JSON object, not list"),
    ],
)
def test_world_files_are_checked_item_by_item(tmp_path, data, message):
    import json

    path = tmp_path / "w.json"
    path.write_text(json.dumps(data))
    with pytest.raises(GrlError, match=message):
        load_world(str(path))


def test_sector_sonars_see_the_nearest_thing_in_their_sector():
    # a thin post 10 degrees off sonar 0's axis: one ray on the axis misses it, the
    # sector minimum sees it
    post = (2000 + 1500 * math.cos(math.radians(10)), 2000 + 1500 * math.sin(math.radians(10)))
    world = world_from_dict({**BOX, "obstacles": [[*post, 30]]})
    ray, sector = Robot(2000, 2000, 0.0), Robot(2000, 2000, 0.0, sonar_model="sector")
    assert ray.sonar(world)[0] == pytest.approx(1800.0)  # the wall at x = 4000
    assert sector.sonar(world)[0] == pytest.approx(1500 - 30 - 200, abs=5)
    assert sector.sonar(world)[8] == pytest.approx(ray.sonar(world)[8])
    with pytest.raises(ValueError, match="sonar model 'cone': use one of ray, sector"):
        Robot(0, 0, 0.0, sonar_model="cone")

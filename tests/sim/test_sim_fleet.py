"""Several robots in one world (grl.sim.fleet): each robot is an obstacle to the others'
rays and moves; a contact between two robots counts a collision for both; start poses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from grl.errors import GrlError
from grl.sim import Fleet, load_world
from grl.sim.world import world_from_dict

DT = 0.05


def box(*starts, obstacles=()):
    return world_from_dict(
        {"size": [4000, 4000], "start": [list(s) for s in starts], "obstacles": list(obstacles)},
        "box",
    )


def test_a_robots_sonar_sees_the_other_robot_and_the_bare_world_does_not():
    world = box((1000, 2000, 0.0), (2000, 2000, math.pi))
    fleet = Fleet(world, 2)
    first, second = fleet.robots
    # sonar 0 looks ahead, from the rim: 1000 mm between centres, less two radii of 200
    assert first.sonar(fleet.worlds[0])[0] == pytest.approx(600.0)
    assert second.sonar(fleet.worlds[1])[0] == pytest.approx(600.0)
    assert first.sonar(world)[0] == pytest.approx(4000 - 1000 - 200)  # the wall behind
    # sonar 8 looks back: the wall, no robot there
    assert first.sonar(fleet.worlds[0])[8] == pytest.approx(1000 - 200)
    # the other robot is where it is now: it moves, the ray follows
    second.x = 3000.0
    assert first.sonar(fleet.worlds[0])[0] == pytest.approx(1600.0)


def test_a_robots_scan_from_its_centre_sees_the_others_as_circles():
    world = box((1000, 1000, 0.0), (1000, 2000, 0.0), (2000, 1000, 0.0))
    fleet = Fleet(world, 3)
    view = fleet.worlds[0]
    angles = [0.0, math.pi / 2, math.pi / 4]
    d = view.ray_distances(1000.0, 1000.0, np.array(angles), 3500.0)
    assert d[0] == pytest.approx(800.0)  # robot 3, 1000 mm east, radius 200
    assert d[1] == pytest.approx(800.0)  # robot 2, 1000 mm north
    assert d[2] == 3500.0  # the diagonal passes between them: out of range
    assert view.distance(1000.0, 1000.0) == pytest.approx(800.0)  # nearer than any wall


def drive_into(fleet, mover, steps, speed=600.0):
    for _ in range(steps):
        fleet.robots[mover].drive(fleet.worlds[mover], 0.0, speed, DT)
        for k, r in enumerate(fleet.robots):
            if k != mover:
                r.drive(fleet.worlds[k], 0.0, 0.0, DT)
        fleet.settle()


def test_running_into_another_robot_stops_the_move_and_counts_one_collision_for_both():
    fleet = Fleet(box((1000, 2000, 0.0), (2000, 2000, 0.0)), 2)
    first, second = fleet.robots
    drive_into(fleet, 0, 40)  # 40 steps at 600 mm/s would be 1200 mm: it is stopped
    assert first.x < 2000 - 400 + 1e-9  # never overlapping
    assert first.x > 2000 - 400 - 600 * DT  # it got as close as one step allows
    assert (first.bumper, second.bumper) == (True, True)
    assert (first.collisions, second.collisions) == (1, 1)  # pushing on is the same contact
    assert (second.x, second.y) == (2000.0, 2000.0)  # a robot is not pushed away
    # backing off releases both bumpers; a second run-in is a second collision for both
    for _ in range(5):
        first.drive(fleet.worlds[0], 0.0, -300.0, DT)
        second.drive(fleet.worlds[1], 0.0, 0.0, DT)
        fleet.settle()
    assert (first.bumper, second.bumper) == (False, False)
    drive_into(fleet, 0, 20)
    assert (first.collisions, second.collisions) == (2, 2)


def test_two_robots_meeting_head_on_count_one_collision_each():
    fleet = Fleet(box((1000, 2000, 0.0), (2000, 2000, math.pi)), 2)
    for _ in range(40):
        for k, r in enumerate(fleet.robots):
            r.drive(fleet.worlds[k], 0.0, 400.0, DT)
        fleet.settle()
    first, second = fleet.robots
    assert math.hypot(first.x - second.x, first.y - second.y) >= 400.0
    assert (first.collisions, second.collisions) == (1, 1)


def test_a_wall_is_not_another_robots_collision():
    fleet = Fleet(box((300, 2000, math.pi), (2000, 2000, 0.0)), 2)
    drive_into(fleet, 0, 10)
    assert fleet.robots[0].collisions == 1
    assert (fleet.robots[1].bumper, fleet.robots[1].collisions) == (False, 0)


def test_bundled_worlds_place_several_robots():
    for name, n in (("arena", 5), ("cluttered", 4), ("corridor", 4)):
        world = load_world(name)
        assert len(world.starts) == n
        assert world.start == world.starts[0]
        fleet = Fleet(world, n)
        assert [(r.x, r.y, r.heading) for r in fleet.robots] == list(world.starts)
    # the arena's first pose is its centre, where a single robot starts
    assert load_world("arena").start == (2000.0, 2000.0, 0.0)


def test_a_world_with_fewer_start_poses_than_robots_is_an_error_saying_how_many_it_has():
    with pytest.raises(GrlError) as e:
        Fleet(load_world("arena"), 6)
    assert e.value.sentence() == (
        'world arena has 5 start poses, and 6 robots need 6: give its "start" a list of '
        "6 poses [[x, y, heading], ...]"
    )
    one = world_from_dict({"size": [4000, 4000], "start": [100, 100, 0]}, "one")
    with pytest.raises(GrlError, match="world one has 1 start pose, and 2 robots need 2"):
        Fleet(one, 2)
    with pytest.raises(GrlError, match="--robots must be 1 or more, not 0"):
        Fleet(one, 0)


def test_start_poses_that_overlap_or_touch_a_wall_are_errors():
    with pytest.raises(GrlError, match=r"start\[0\] and start\[1\] are closer than two robots"):
        Fleet(box((1000, 1000, 0), (1300, 1000, 0)), 2)
    with pytest.raises(GrlError, match=r"start\[1\] \(3900, 1000\): a robot of radius 200"):
        Fleet(box((1000, 1000, 0), (3900, 1000, 0)), 2)
    with pytest.raises(GrlError, match=r"start\[1\] \(2000, 2000\).*touches"):
        Fleet(box((1000, 1000, 0), (2000, 2000, 0), obstacles=[[2000, 2300, 200]]), 2)


def test_a_list_of_start_poses_is_checked_pose_by_pose():
    with pytest.raises(GrlError) as e:
        world_from_dict({"start": [[100, 100, 0], [1, 2]]}, "w")
    assert (
        e.value.sentence()
        == "world w: start[1] must be 3 finite numbers [x, y, heading], not [1, 2]"
    )
    with pytest.raises(GrlError) as e:
        world_from_dict({"size": [1000, 1000], "start": [[100, 100, 0], [1500, 2, 0]]}, "w")
    assert e.value.sentence() == "world w: start[1] (1500, 2) is outside its size 1000 x 1000"
    with pytest.raises(GrlError, match=r"world w: start must be 3 finite numbers"):
        world_from_dict({"start": []}, "w")
    single = world_from_dict({"start": [100, 200, 1.0]}, "w")
    assert (single.start, single.starts) == ((100.0, 200.0, 1.0), ((100.0, 200.0, 1.0),))


def test_grl_sim_starts_its_one_robot_at_a_worlds_first_start_pose(grl_cli, tmp_path):
    world = tmp_path / "two.json"
    world.write_text('{"size": [3000, 3000], "start": [[500, 700, 1.0], [2000, 2000, 0]]}')
    program = tmp_path / "still.grl"
    program.write_text("(define-output base (rt-vector 0.0 0.0))\n")
    r = grl_cli("sim", str(program), "--world", str(world), "--seconds", "0.1")
    assert r.returncode == 0, r.stderr
    assert "final pose: x 500 mm, y 700 mm, heading 1.00 rad" in r.stdout.splitlines()
    world.write_text('{"size": [3000, 3000], "start": [[500, 700, 1.0], [2000]]}')
    r = grl_cli("sim", str(program), "--world", str(world), "--seconds", "0.1")
    assert r.returncode == 1
    assert r.stderr.strip() == (
        "error: world two: start[1] must be 3 finite numbers [x, y, heading], not [2000]"
    )

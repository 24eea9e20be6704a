"""Several robots in one world (`grl robot --robots N`): each robot is an obstacle to the
others, to their rays (scan, sonar) and to their moves (docs/simulator.md, "Several robots").

The rule, exactly:
- Robot k (from 0) starts at the world's k-th start pose (`"start": [[x, y, heading], ...]`
  in its JSON). A world with fewer start poses than robots is an error naming how many it
  has (no poses are made up: a guessed pose may sit in a wall); so are two start poses
  whose robots would overlap, or a start pose whose robot touches a wall or an obstacle.
- What robot k sees and bumps into is the world plus every other robot as a round obstacle
  of its radius, where that robot is now (`RobotsWorld`).
- A move that would make two robots touch is not made, as with a wall, and it counts a
  collision for both: the mover's bumper is pressed by its own move, the other's by
  `settle()` after everyone has moved, each counted once per contact (while the bumper
  stays pressed, no new collision), as a robot's collisions with a wall are.
- Robots move one after another in a step, robot 1 first, each seeing the others where
  they are at that moment.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from grl.errors import GrlError

from .robot import Robot
from .world import World


class RobotsWorld(World):
    """The world as one robot of a fleet meets it: its walls and obstacles, and the fleet's
    other robots as round obstacles where they are now. `start` is this robot's own."""

    fleet: Fleet
    index: int

    @property
    def obstacles(self) -> np.ndarray:
        """The world's obstacles and the other robots, computed at each use (they move)."""
        return np.vstack([self._fixed, self.fleet.circles(self.index)])

    @obstacles.setter
    def obstacles(self, value: np.ndarray) -> None:
        self._fixed = value

    def collides(self, x: float, y: float, radius: float) -> bool:
        hit = super().collides(x, y, radius)
        if hit:  # a robot the move would touch is bumped too (settle presses its bumper)
            self.fleet.touched(self.index, x, y, radius)
        return hit


class Fleet:
    """`count` robots in `world`, at its first `count` start poses (the module's rule).
    `fleet.worlds[k]` is robot k's view of the world (give it to what drives robot k);
    call `settle()` once a step, after every robot has moved."""

    def __init__(self, world: World, count: int, **robot: Any) -> None:  # Robot's settings
        if count < 1:
            raise GrlError(f"--robots must be 1 or more, not {count}")
        starts = world.starts or (world.start,)
        if len(starts) < count:
            has = f"{len(starts)} start pose{'s' if len(starts) != 1 else ''}"
            raise GrlError(
                f"world {world.name} has {has}, and {count} robots need {count}: give its "
                f'"start" a list of {count} poses [[x, y, heading], ...]'
            )
        self.world = world
        self.robots = [Robot(*pose, **robot) for pose in starts[:count]]
        self.worlds: list[World] = []
        for k in range(count):
            view = RobotsWorld(world.name, world.size, world.walls, world.obstacles, starts[k])
            view.fleet, view.index = self, k
            self.worlds.append(view)
        self._pending: set[int] = set()
        for k, r in enumerate(self.robots):
            if world.collides(r.x, r.y, r.radius):
                raise GrlError(
                    f"world {world.name}: start[{k}] ({r.x:g}, {r.y:g}): a robot of radius "
                    f"{r.radius:g} there touches a wall or an obstacle"
                )
            for j in range(k):
                other = self.robots[j]
                if np.hypot(other.x - r.x, other.y - r.y) < other.radius + r.radius:
                    raise GrlError(
                        f"world {world.name}: start[{j}] and start[{k}] are closer than two "
                        "robots' radii: the robots would overlap"
                    )
        self._pressed = [False] * count  # each bumper as the last settle left it

    def circles(self, index: int) -> np.ndarray:
        """The other robots as obstacles [x, y, radius], (n - 1, 3)."""
        return np.array(
            [[r.x, r.y, r.radius] for k, r in enumerate(self.robots) if k != index], dtype=float
        ).reshape(-1, 3)

    def touched(self, index: int, x: float, y: float, radius: float) -> None:
        """Robot `index`, moving to (x, y), would touch these others: they are bumped."""
        for k, r in enumerate(self.robots):
            if k != index and np.hypot(r.x - x, r.y - y) - r.radius < radius:
                self._pending.add(k)

    def settle(self) -> None:
        """After a step's moves: press the bumper of each robot another one ran into, and
        count its collision if its bumper was not pressed already."""
        for k in self._pending:
            r = self.robots[k]
            if not r.bumper:
                r.bumper = True
                if not self._pressed[k]:
                    r.collisions += 1
        self._pending.clear()
        self._pressed = [r.bumper for r in self.robots]


__all__ = ["Fleet", "RobotsWorld"]

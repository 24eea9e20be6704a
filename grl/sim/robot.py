"""A differential-drive robot with a ring of 16 sonars, odometry and a bumper.

Units: millimetres, radians, seconds. Sonar 0 looks straight ahead and the others
follow counter-clockwise, 22.5 degrees apart (so sonars 15, 0 and 1 cover the front).

Two sonar models: "ray" (each sonar is one ray on its axis, measured from the rim)
and "sector" (each reads the nearest thing in its 22.5-degree sector, as a lidar scan
reduced to sector minima does on a real robot: no thin obstacle between rays is missed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .world import World

SONAR_MODELS = ("ray", "sector")
SECTOR_RAYS = 9
"""Rays per sector in the sector model, 2.5 degrees apart (the middle one on the axis),
so a 10 cm post is seen from 2 m away."""


@dataclass
class Robot:
    x: float
    y: float
    heading: float
    radius: float = 200.0
    max_speed: float = 600.0  # mm/s
    max_turn: float = 2.5  # rad/s
    sonar_count: int = 16
    sonar_range: float = 3000.0
    sonar_model: str = "ray"  # or "sector"
    odometer: float = 0.0
    bumper: bool = False
    collisions: int = 0
    angles: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if self.sonar_model not in SONAR_MODELS:
            raise ValueError(
                f"sonar model {self.sonar_model!r}: use one of {', '.join(SONAR_MODELS)}"
            )
        step = 2 * math.pi / self.sonar_count
        self.angles = np.arange(self.sonar_count) * step
        if self.sonar_model == "sector":  # SECTOR_RAYS rays spread across each sector
            offsets = (np.arange(SECTOR_RAYS) - (SECTOR_RAYS - 1) / 2) / SECTOR_RAYS * step
            self.angles = (self.angles[:, None] + offsets[None, :]).ravel()

    def sonar(self, world: World) -> np.ndarray:
        """Ranges from the robot's rim, as the sonars read them (at most the range)."""
        d = world.ray_distances(
            self.x, self.y, self.angles + self.heading, self.sonar_range + self.radius
        )
        if self.sonar_model == "sector":
            d = d.reshape(self.sonar_count, SECTOR_RAYS).min(axis=1)
        return np.clip(d - self.radius, 0.0, self.sonar_range)

    def drive(self, world: World, rotation: float, translation: float, dt: float) -> None:
        """Move for `dt` seconds at the commanded (limited) speeds; a move that would
        collide is not made, and sets the bumper. A speed that is not finite is never
        clamped into one (SPEC §10.1): it is refused with ValueError."""
        if not (math.isfinite(rotation) and math.isfinite(translation)):
            raise ValueError(f"a non-finite motor command ({rotation}, {translation})")
        w = max(-self.max_turn, min(self.max_turn, float(rotation)))
        v = max(-self.max_speed, min(self.max_speed, float(translation)))
        heading = (self.heading + w * dt) % (2 * math.pi)
        nx = self.x + v * dt * math.cos(heading)
        ny = self.y + v * dt * math.sin(heading)
        self.heading = heading
        hit = v != 0.0 and world.collides(nx, ny, self.radius)
        if hit:
            if not self.bumper:
                self.collisions += 1
        else:
            self.x, self.y = nx, ny
            self.odometer += abs(v) * dt
        self.bumper = hit


class ClosestApproach:
    """The closest a robot's rim came to any wall or obstacle in a run, and when: the
    line `closest approach: 212 mm at 41.3 s` of a host's summary (0 mm is contact)."""

    def __init__(self) -> None:
        self.distance = math.inf
        self.time = 0.0

    def update(self, world: World, robot: Robot, time: float) -> None:
        """Measure the robot where it is now, `time` seconds into the run. A pressed
        bumper is contact, 0 mm: a move that would touch is not made, so the rim stops
        short of the wall by up to one cycle's travel, and a collision beside a closest
        approach above 0 mm would contradict it."""
        d = 0.0 if robot.bumper else max(0.0, world.distance(robot.x, robot.y) - robot.radius)
        if d < self.distance:
            self.distance, self.time = d, time

    def line(self) -> str:
        if not math.isfinite(self.distance):
            return "closest approach: nothing in the world to approach"
        return f"closest approach: {self.distance:.0f} mm at {self.time:.1f} s"

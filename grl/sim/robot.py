"""A differential-drive robot with a ring of 16 sonars, odometry and a bumper.

Units: millimetres, radians, seconds. Sonar 0 looks straight ahead and the others
follow counter-clockwise, 22.5 degrees apart (so sonars 15, 0 and 1 cover the front).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .world import World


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
    odometer: float = 0.0
    bumper: bool = False
    collisions: int = 0
    angles: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.angles = np.arange(self.sonar_count) * (2 * math.pi / self.sonar_count)

    def sonar(self, world: World) -> np.ndarray:
        """Ranges from the robot's rim, as the sonars read them (at most the range)."""
        d = world.ray_distances(self.x, self.y, self.angles + self.heading,
                                self.sonar_range + self.radius)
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

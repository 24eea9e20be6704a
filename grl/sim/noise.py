"""Simulated sensor noise, so a controller can be tested against readings that are not
perfect: `grl sim --noise` and `grl robot --noise` (the model: docs/simulator.md, "Noise").

- Sonar (or scan) ranges: each reading plus a Gaussian error of standard deviation
  SONAR mm, drawn afresh for every reading, kept within what the sensor can report;
  a reading of nothing in range (infinite) stays so.
- Odometry: the pose and odometer a program reads are dead reckoning from the wheels,
  not the truth. Each cycle the robot's true motion is split into its two wheels'
  travel (wheel base: the robot's diameter); each wheel's measured travel is off by
  a calibration error drawn once per run and a slip drawn every cycle, both Gaussian
  with standard deviation ODOMETRY (a fraction of the travel). The heading then drifts
  and the position with it, as a real base's do.

One numpy Generator, seeded once (`seed`, default 0): the same seed gives the same
run, cycle for cycle; another seed, other errors.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass

import numpy as np

from grl.errors import GrlError

SONAR = 20.0
"""mm: the default standard deviation of a range reading's error."""
ODOMETRY = 0.02
"""The default standard deviation of a wheel's error, as a fraction of its travel."""
LIMITS = {"sonar": 10_000.0, "odometry": 0.5}


@dataclass(frozen=True)
class NoiseModel:
    sonar: float = 0.0  # mm, standard deviation
    odometry: float = 0.0  # fraction of a wheel's travel, standard deviation

    def describe(self) -> str:
        parts = [f"sonar {self.sonar:g} mm"] if self.sonar else []
        parts += [f"odometry {self.odometry:g} of each wheel's travel"] if self.odometry else []
        return ", ".join(parts) or "none"


def noise_model(text: str) -> NoiseModel:
    """`--noise` alone (""): the default model; `--noise sonar=30,odometry=0.05`: those,
    and no noise on what is not named."""
    if not text.strip():
        return NoiseModel(SONAR, ODOMETRY)
    values: dict[str, float] = {}
    for part in text.split(","):
        key, eq, number = part.strip().partition("=")
        if key not in LIMITS or not eq:
            raise ValueError(
                f"{part.strip() or 'an empty part'}: give sonar=MM or odometry=FRACTION"
            )
        if key in values:
            raise ValueError(f"{key} given twice")
        try:
            x = float(number)
        except ValueError:
            raise ValueError(f"{key}={number}: not a number") from None
        if not (math.isfinite(x) and 0.0 <= x <= LIMITS[key]):
            raise ValueError(f"{key}={number}: must be from 0 to {LIMITS[key]:g}")
        values[key] = x
    return NoiseModel(**values)


def add_options(p: argparse.ArgumentParser) -> None:
    """`--noise [sonar=MM,odometry=FRACTION]` and `--seed N`, as grl sim and grl robot
    take them."""

    def model(text: str) -> NoiseModel:
        try:
            return noise_model(text)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e)) from None

    def seed(text: str) -> int:
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None
        if n < 0:
            raise argparse.ArgumentTypeError(f"must be 0 or more, not {n}")
        return n

    p.add_argument(
        "--noise",
        nargs="?",
        type=model,
        const=NoiseModel(SONAR, ODOMETRY),
        default=None,
        metavar="sonar=MM,odometry=FRACTION",
        help=f"noisy sensors: range readings off by a Gaussian of MM (default {SONAR:g}), "
        f"odometry that drifts by FRACTION of each wheel's travel (default {ODOMETRY:g}); "
        "alone, both defaults",
    )
    p.add_argument("--seed", type=seed, default=0, help="the seed of --noise's errors (default 0)")


class Noise:
    """The errors of one run's sensors, from one Generator seeded once."""

    def __init__(self, model: NoiseModel, seed: int = 0) -> None:
        self.model = model
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        f = model.odometry
        # each wheel's calibration error, drawn once (a wheel a little larger than
        # the other makes the heading drift the same way all run)
        self.scale = 1.0 + self.rng.normal(0.0, f, 2) if f else np.ones(2)
        self.pose: tuple[float, float, float] | None = None  # the odometry's estimate
        self.odometer = 0.0
        self._truth: tuple[float, float, float] | None = None

    def ranges(self, d: np.ndarray, low: float, high: float) -> np.ndarray:
        """Readings `d` with their errors, kept in [low, high]; infinite ones stay so."""
        if not self.model.sonar:
            return d
        noisy = d + self.rng.normal(0.0, self.model.sonar, d.shape)
        return np.where(np.isfinite(d), np.clip(noisy, low, high), d)

    def odometry(self, robot) -> tuple[float, float, float, float]:
        """The pose (x, y, heading) and odometer the robot's odometry reports now: the
        truth without odometry noise, else dead reckoning of its motion since the last
        call through its noisy wheels. Call it once per reading."""
        truth = (robot.x, robot.y, robot.heading)
        if not self.model.odometry:
            return (*truth, robot.odometer)
        if self.pose is None or self._truth is None:  # the first reading: the true pose
            self.pose, self._truth = truth, truth
            return (*truth, self.odometer)
        (x0, y0, h0), (x1, y1, h1) = self._truth, truth
        self._truth = truth
        turn = math.remainder(h1 - h0, 2 * math.pi)
        travel = (x1 - x0) * math.cos(h1) + (y1 - y0) * math.sin(h1)
        base = 2.0 * robot.radius
        wheels = np.array([travel - turn * base / 2, travel + turn * base / 2])
        slip = 1.0 + self.rng.normal(0.0, self.model.odometry, 2)
        left, right = (wheels * self.scale * slip).tolist()
        x, y, heading = self.pose
        heading = (heading + (right - left) / base) % (2 * math.pi)
        moved = (left + right) / 2
        self.pose = (x + moved * math.cos(heading), y + moved * math.sin(heading), heading)
        self.odometer += abs(moved)
        return (*self.pose, self.odometer)

    def describe(self) -> str:
        return f"noise: {self.model.describe()} (seed {self.seed})"


def check(model: NoiseModel | None) -> None:
    """A model built in Python, checked as the command line checks its text."""
    if model is None:
        return
    for key, limit in LIMITS.items():
        x = getattr(model, key)
        if not (isinstance(x, (int, float)) and math.isfinite(x) and 0.0 <= x <= limit):
            raise GrlError(f"noise: {key} must be from 0 to {limit:g}, not {x!r}")

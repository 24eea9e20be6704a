"""A Simulation hosts a Runtime on the simulated robot (the contract: docs/simulator.md).

Each cycle: the robot's sensors go into whichever of the program's inputs exist
(`sonar`, `bumper`, `odometer`, `pose-x`, `pose-y`, `heading`), the program runs one
cycle, and its `base` output (an rt-vector: rotation rad/s, translation mm/s)
drives the robot for `dt` seconds. Deterministic: simulated time only.

Fail-safe (SPEC §10.1): `base` is a motor command, so a cycle whose base is not
finite fails (a MotorFault); a cycle that fails for any reason leaves the robot with
the zero command (it stands still) and the error goes to the host.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from grl import GroupValue, Runtime
from grl.errors import GrlError
from grl.reader import display_string

from .marks import check_marks, declared_marks, declared_units, given_marks, mark_points
from .noise import Noise, NoiseModel
from .noise import check as check_noise
from .rewind import Worlds, rewind
from .robot import ClosestApproach, Robot
from .units import Units
from .world import World

SENSORS = ("sonar", "bumper", "odometer", "pose-x", "pose-y", "heading")
PATH_POINTS = 4000
"""The path is kept at most this long (thinned as it grows), so memory stays flat."""


class Simulation:
    """A program driving a robot in a world."""

    def __init__(
        self,
        runtime: Runtime,
        world: World,
        robot: Robot | None = None,
        sonar: str = "ray",
        noise: NoiseModel | None = None,
        seed: int = 0,
    ) -> None:
        check_noise(noise)
        self.rt = runtime
        self.world = world
        self.robot = robot or Robot(*world.start, sonar_model=sonar)
        self.start_pose = (self.robot.x, self.robot.y, self.robot.heading)
        self.path: list[tuple[float, float]] = [(self.robot.x, self.robot.y)]
        self.path_drivers: list[str] = [""]  # who drove the base to each path point
        self._path_every = 1
        self.driving: dict[str, int] = {}  # cycles in which each behavior drove the base
        # (time, driver) at each change of who drove the base: the stretches a picture
        # shades on the traces ("" a blend)
        self.drives: list[tuple[float, str]] = []
        self.cycles = 0
        if "base" not in runtime.names():
            raise GrlError(
                "the program has no output base: define (define-output base "
                "(rt-vector rotation translation)) to drive the robot"
            )
        self.sensors: list[str] = []
        self.behaviors: list[str] | None = None  # named behaviors, known after a cycle
        self.command = (0.0, 0.0)  # the (rotation, translation) the robot was last given
        self.faults = 0  # failed cycles, each answered with the zero command
        self.readings: np.ndarray | None = None  # the last cycle's sonar (a viewer draws it)
        # the sensors' errors (grl/sim/noise.py), None for perfect sensors
        self.noise = Noise(noise, seed) if noise is not None else None
        self._sensed: tuple | None = None  # (where and when, what the sensors read)
        self.approach = ClosestApproach()
        self.approach.update(world, self.robot, 0.0)
        self.worlds: Worlds | None = None  # the world of each cycle in the runtime's history
        if runtime.history is not None:
            self.worlds = Worlds(runtime.history.capacity)
        runtime.require_finite("base")
        self.relink()

    def relink(self) -> None:
        """Find the program's sensor inputs and behaviors again (after a redefinition
        that may have added or removed some)."""
        inputs = {d.name for d in self.rt.definitions() if d.role == "input"}
        self.sensors = [s for s in SENSORS if s in inputs]
        self.behaviors = None
        self._sensed = None

    def sense(self) -> dict[str, object]:
        """What the sensors read now, for the program's sensor inputs: read once per
        cycle and robot pose (a recording of this cycle and the cycle itself get the
        same readings, noise and all)."""
        r = self.robot
        now = (self.cycles, r.x, r.y, r.heading, r.bumper)
        if self._sensed is not None and self._sensed[0] == now:
            return self._sensed[1]
        sonar = r.sonar(self.world)
        x, y, heading, odometer = r.x, r.y, r.heading, r.odometer
        if self.noise is not None:
            sonar = self.noise.ranges(sonar, 0.0, r.sonar_range)
            x, y, heading, odometer = self.noise.odometry(r)
        values = {
            "sonar": sonar,
            "bumper": r.bumper,
            "odometer": odometer,
            "pose-x": x,
            "pose-y": y,
            "heading": heading,
        }
        self.readings = sonar
        self._sensed = (now, {s: values[s] for s in self.sensors})
        return self._sensed[1]

    def keep_history(self, seconds: float = 60.0) -> None:
        """Keep the last `seconds` of cycles, the program's and the world's, to look back
        at and to rewind to (`rewind`)."""
        history = self.rt.keep_history(seconds)
        self.worlds = Worlds(history.capacity) if history is not None else None

    def rewind(self, cycles: int) -> int:
        """Put the program and the world back `cycles` cycles (grl/sim/rewind.py); the
        number of the cycle that runs next."""
        return rewind(self, cycles)

    @property
    def path_every(self) -> int:
        """Every how many cycles a point of the path is kept (it doubles as it thins)."""
        return self._path_every

    def forget_readings(self) -> None:
        """The sensors are read afresh at the next cycle (the world was put back)."""
        self._sensed = None

    def step(self) -> None:
        if self.worlds is not None:
            self.worlds.keep(self)
        try:
            for name, value in self.sense().items():
                self.rt.set_input(name, value)
            self.rt.step()
            base = self.rt.value("base")
            if not isinstance(base, GroupValue) or base.fields != ("rotation", "translation"):
                raise GrlError(f"base must be an rt-vector (rotation translation), not {base!r}")
            command = (_speed(base, "rotation"), _speed(base, "translation"))
        except GrlError:
            self.command = (0.0, 0.0)  # the zero command: the robot stands still
            self.faults += 1
            raise
        self.command = command
        self.robot.drive(self.world, *self.command, self.rt.dt)
        self.cycles += 1
        self.approach.update(self.world, self.robot, self.cycles * self.rt.dt)
        if self.behaviors is None:
            self.behaviors = [n for n in self.rt.names() if _is_behavior(self.rt, n)]
        driver = self._driver(base)
        if driver:
            self.driving[driver] = self.driving.get(driver, 0) + 1
        if not self.drives or self.drives[-1][1] != driver:
            self.drives.append((self.rt.time, driver))
        if self.cycles % self._path_every == 0:
            self.path.append((self.robot.x, self.robot.y))
            self.path_drivers.append(driver)
            if len(self.path) > PATH_POINTS:
                self.path, self.path_drivers = self.path[::2], self.path_drivers[::2]
                self._path_every *= 2

    def _driver(self, base: GroupValue) -> str:
        """The behavior whose motor vector the base is this cycle: the winner of a
        priority or winner-take-all arbitration (an active one first, else the default
        of a behavior-or whose arguments are all inactive); "" for a blend."""
        fallback = ""
        for b in self.behaviors or ():
            v = self.rt.value(b)
            if not isinstance(v, GroupValue) or v["motor-vector"] != base:
                continue
            a = v["activation-level"]
            if a is True or (type(a) is not bool and isinstance(a, (int, float)) and a > 0):
                return b
            fallback = fallback or b
        return fallback

    def run(self, cycles: int, progress=None) -> None:
        for i in range(cycles):
            self.step()
            if progress is not None:
                progress(i + 1, cycles)

    def plot(self, trace=None, marks: Sequence[str] | dict[str, tuple[str, ...]] = ()):
        """The world, the path so far (coloured by the behavior driving the base, with
        arrows coloured by time) and, beneath, a `Trace`'s signals over time, each axis
        with its unit and the stretches each behavior drove the base shaded: a
        matplotlib Figure (a notebook shows it inline; `.savefig(path)` writes it).
        The marks drawn are the program's `plot-marks` and `marks` (`--mark` texts:
        `X:Y` or an xy-vector signal's name), or `marks` as `marks()` gave them."""
        from .picture import figure

        wanted = marks if isinstance(marks, dict) else self.marks(marks)
        columns = {n: trace.column(n) for n in trace.names} if trace is not None else {}
        return figure(
            self,
            columns,
            [r[1] for r in trace.rows] if trace is not None else [],
            {label: mark_points(self.rt, label, names) for label, names in wanted.items()},
            self.units().of,
        )

    def units(self) -> Units:
        """The units of the program's signals as a picture labels them (its
        `plot-units`, the simulator's own, inferred: grl/sim/units.py)."""
        return Units(self.rt, declared_units(self.rt))

    def marks(self, given: Sequence[str] = ()) -> dict[str, tuple[str, ...]]:
        """The marks a picture draws: label → signals, the program's `plot-marks` then
        `given` (`--mark` texts), each signal checked to exist (call it before a run
        to fail before it)."""
        wanted = {**declared_marks(self.rt), **given_marks(given)}
        check_marks(self.rt, wanted)
        return wanted

    def path_times(self) -> list[float]:
        """The simulated time of each point of `path` (point i is cycle i × the
        thinning step, which doubles each time the path is thinned)."""
        return [i * self._path_every * self.rt.dt for i in range(len(self.path))]

    def summary(self) -> list[str]:
        r = self.robot
        lines = [
            f"simulated {self.cycles} cycles ({self.cycles * self.rt.dt:.2f} s) "
            f"in world {self.world.name}",
            f"distance driven: {r.odometer:.0f} mm",
            f"collisions: {r.collisions}",
            self.approach.line(),
            f"final pose: x {r.x:.0f} mm, y {r.y:.0f} mm, heading {r.heading:.2f} rad",
        ]
        if self.noise is not None:
            lines.append(self.noise.describe())
            if self.noise.pose is not None:
                x, y, heading = self.noise.pose
                lines.append(
                    f"odometry's pose: x {x:.0f} mm, y {y:.0f} mm, heading {heading:.2f} rad "
                    f"({math.hypot(x - r.x, y - r.y):.0f} mm from the true one)"
                )
        if self.driving and self.cycles:
            shares = sorted(self.driving.items(), key=lambda kv: -kv[1])
            blend = self.cycles - sum(self.driving.values())
            lines.append(
                "driving the base: "
                + ", ".join(f"{b} {100 * n / self.cycles:.0f}%" for b, n in shares)
                + (f", a blend {100 * blend / self.cycles:.0f}%" if blend else "")
            )
        return lines


def _is_behavior(rt: Runtime, name: str) -> bool:
    try:
        v = rt.value(name)
    except GrlError:
        return False
    return isinstance(v, GroupValue) and v.type_name == "behavior"


def _speed(base: GroupValue, part: str) -> float:
    """A part of the base's command: a real number (a boolean or a symbol is a fault, as
    the bridge refuses it for a robot's number field)."""
    v = base[part]
    if type(v) is bool or not isinstance(v, (int, float, np.integer, np.floating)):
        raise GrlError(f"base.{part} is {display_string(v)}, not a number")
    return float(v)

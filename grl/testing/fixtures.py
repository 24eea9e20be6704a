"""What a test runs on: the simulator in a world, or scripted inputs.

In a world the simulator feeds the program's sensors (docs/simulator.md) and the runner
adds what it measures for tests, as inputs of the test's network set before each cycle:
`collisions` (the contacts so far), `clearance` (mm from the robot's rim to the nearest
wall or obstacle where the cycle starts; 0 is contact) and the pose `pose-x`, `pose-y`,
`heading`. Scripted inputs are values from the start (`inputs`), a recording's cycles
(`inputs-from`), then the test's `at` and `ramp` changes, applied in that order before
each cycle.
"""

from __future__ import annotations

import math
import os
import re
from typing import TYPE_CHECKING

import numpy as np

from grl import Runtime, Trace
from grl.errors import GrlError

from . import expect
from .forms import TestSpec
from .source import TestSource

if TYPE_CHECKING:
    from grl.sim import NoiseModel

MEASURED = {"collisions": "0", "clearance": "0.0"}
"""What the runner measures and sets before each cycle in a world."""
SENSED = {"pose-x": "0.0", "pose-y": "0.0", "heading": "0.0", "odometer": "0.0"}
"""The simulator's own sensors a test may read though the program does not: defined as
inputs of the test's network, the simulator feeds them as it feeds the program's."""


class Fixture:
    """The base: the test's timed changes (`at`, `ramp`), common to both kinds."""

    seed: int | None = None

    def __init__(self, rt: Runtime, source: TestSource, test: TestSpec) -> None:
        self.rt = rt
        self.source = source
        self.test = test
        self.values: dict[str, object] = {}  # the inputs as this fixture last set them
        self.events = [(e, self._value(e.value) if e.value else None) for e in test.events]
        self.done = 0
        self.trace: Trace | None = None

    def _value(self, span) -> object:
        return self.source.eval(self.rt, span)

    def set(self, name: str, value: object, index: int | None = None) -> None:
        if index is not None:
            current = self.values.get(name)
            if current is None:
                d = self.rt.definition(name)
                if d is None or d.role != "input":
                    raise GrlError(f"{name} is not an input of the program")
                current = d.default
            vector = np.array(current, copy=True)
            if vector.ndim != 1 or index >= len(vector):
                raise GrlError(f"{name} has no element {index}")
            vector[index] = value
            value = vector
        self.rt.set_input(name, value)
        self.values[name] = value

    def length(self) -> int:
        return 0

    def check_names(self, expectations: list[expect.Expectation]) -> None:
        """A condition naming what only the simulator measures, in a test without a
        world, is told so (rather than 'unbound variable')."""
        for e in expectations:
            for name in expect.names_in(e.condition):
                if (name in MEASURED or name in SENSED) and not self.rt.is_bound(name):
                    raise GrlError(
                        f"{name} is what the simulator measures: only a test in a world, "
                        "(world NAME), has it",
                        e.condition_span,
                    )

    def start(self, watch: tuple[str, ...] = ()) -> None:
        """Called once the expectations are in the network, before cycle 0: trace what
        they read and `watch` ("*": every signal of the program)."""
        if "*" in watch:
            watch = tuple(n for n in self.rt.names() if not n.startswith(expect.PREFIX))
        reads = [n for e in self.test.expectations for n in e.reads]
        names = list(dict.fromkeys([*reads, *watch]))
        self.trace = self.rt.trace([n for n in names if n not in ("time", "cycle", "dt")])

    def before(self, k: int) -> None:
        """Set what changes before cycle `k`: ramps, then the `at` events due."""
        t = k * self.rt.dt
        for r in self.test.ramps:
            if t + expect.EPS >= r.start:
                f = min(1.0, (t - r.start) / (r.end - r.start))
                self.set(r.input, r.start_value + f * (r.end_value - r.start_value), r.index)
        while self.done < len(self.events) and self.events[self.done][0].time <= t + expect.EPS:
            event, value = self.events[self.done]
            self.done += 1
            try:
                if event.input is None:
                    self.source.eval(self.rt, event.span)
                else:
                    self.set(event.input, value, event.index)
            except GrlError as e:
                e.located(event.span)
                raise

    def step(self) -> None:
        self.rt.step()

    def relinked(self) -> None:
        """The test redefined something during the run (an `at` form)."""

    def summary(self) -> list[str]:
        return []

    def pose(self) -> tuple[float, float] | None:
        return None

    def figure(self):
        from grl.sim import figure

        trace = self.trace
        columns: dict[str, list] = {}
        if trace is not None:
            columns = {n: trace.column(n) for n in trace.names}
        return figure(None, columns, [r[1] for r in trace.rows] if trace is not None else [])

    def picture(self, folder: str, test: TestSpec, result) -> str:
        """Write the picture of a failed run with its failing moments marked: the line
        the report prints of it (where it went, or why there is none)."""
        try:
            fig = self.figure()
        except ImportError:
            return "no picture: drawing needs matplotlib: pip install 'grl[plot]'"
        except GrlError as e:
            return f"no picture: {e.sentence()}"
        failed = result.failures
        axes = fig.get_axes()
        for i, ax in enumerate(axes):
            for o in failed:
                if i == 0 and o.pose is not None:
                    ax.plot(*o.pose, marker="X", color="red", markersize=12, zorder=10)
                    ax.annotate(
                        f"expect {o.index} failed at {o.time:.2f} s",
                        o.pose,
                        textcoords="offset points",
                        xytext=(8, 8),
                        color="red",
                    )
                elif (o.pose is None or i > 0) and ax.lines:  # a trace's panel, not a legend's
                    ax.axvline(o.time, color="red", linestyle="--")
        stem = os.path.basename(self.source.path).removesuffix(".grl")
        name = re.sub(r"[^A-Za-z0-9]+", "-", test.name).strip("-")
        path = os.path.join(folder, f"{stem}-{name}.png")
        try:
            os.makedirs(folder, exist_ok=True)
            fig.savefig(path, dpi=150)
        except OSError as e:
            return f"no picture: cannot write {path}: {e.strerror}"
        return f"picture: {path}"


class ScriptedInputs(Fixture):
    """Inputs from the test: values at the start, a recording, times and ramps."""

    def __init__(self, rt: Runtime, source: TestSource, test: TestSpec) -> None:
        super().__init__(rt, source, test)
        self.recorded: list[dict[str, object]] = []
        if test.recording:
            try:
                self.recorded = recording(test.recording, rt)
            except GrlError as e:
                e.located(test.recording_span)
                raise
        for name, span in test.inputs:
            try:
                self.set(name, self._value(span))
            except GrlError as e:
                e.located(span)
                raise

    def length(self) -> int:
        return len(self.recorded)

    def before(self, k: int) -> None:
        if k < len(self.recorded):
            for name, value in self.recorded[k].items():
                self.set(name, value)
        super().before(k)


class World(Fixture):
    """The simulated robot in a world, with what it measures for tests."""

    def __init__(
        self, rt: Runtime, source: TestSource, test: TestSpec, world: str, seed: int
    ) -> None:
        from grl.sim import Simulation, load_world

        super().__init__(rt, source, test)
        have = {d.name: d.role for d in rt.definitions()}
        wanted = {**MEASURED, **SENSED}
        for name in wanted:
            if name in have and have[name] != "input":
                raise GrlError(
                    f"the program defines {name} as a {have[name]}: in a world, {name} is "
                    "what the simulator measures for tests (rename the program's)"
                )
        missing = [n for n in wanted if n not in have and not rt.is_bound(n)]
        if missing:
            rt.eval(
                "\n".join(f"(define-input {n} {wanted[n]})" for n in missing),
                "<grl test: what the simulator measures>",
            )
        try:
            self.world = load_world(world)
        except GrlError as e:
            e.located(test.world_span)
            raise
        noise = _noise(test) if test.noise is not None else None
        if noise is not None:
            self.seed = seed
        self.sim = Simulation(rt, self.world, sonar=test.sonar, noise=noise, seed=seed)
        self.measured = [n for n in MEASURED if n in {d.name for d in rt.definitions()}]

    def before(self, k: int) -> None:
        r = self.sim.robot
        clearance = max(0.0, self.world.distance(r.x, r.y) - r.radius)
        now = {"collisions": r.collisions, "clearance": clearance}
        for name in self.measured:
            if name in now:
                self.rt.set_input(name, now[name])
        super().before(k)

    def step(self) -> None:
        self.sim.step()

    def relinked(self) -> None:
        self.sim.relink()

    def summary(self) -> list[str]:
        return self.sim.summary()

    def pose(self) -> tuple[float, float]:
        return (self.sim.robot.x, self.sim.robot.y)

    def figure(self):
        return self.sim.plot(self.trace)


def _noise(test: TestSpec) -> NoiseModel:
    """The noise model of `(noise ...)`, read as grl sim reads `--noise`."""
    from grl.sim import noise_model

    try:
        return noise_model(test.noise or "")
    except ValueError as e:
        raise GrlError(f"noise: {e}", test.noise_span) from None


def make_fixture(rt: Runtime, source: TestSource, test: TestSpec, seed: int) -> Fixture:
    if test.world is not None:
        return World(rt, source, test, test.world, test.seed if test.seed is not None else seed)
    return ScriptedInputs(rt, source, test)


def recording(path: str, rt: Runtime) -> list[dict[str, object]]:
    """The inputs of each recorded cycle (an MCAP recording, or grl sim's CSV): every
    recorded input must be one the program defines."""
    if path.endswith(".mcap"):
        from grl.observe import read_recording

        rec = read_recording(path)
        names, cycles = rec.names, rec.cycles
    else:
        from grl.sim import read_inputs

        names, rows, _ = read_inputs(path)
        cycles = [dict(zip(names, row)) for row in rows]
    have = [d.name for d in rt.definitions() if d.role == "input"]
    for n in names:
        if n not in have:
            raise GrlError(
                f"{path} records the input {n}, which the program does not define "
                f"(its inputs: {', '.join(have) or 'none'})"
            )
    return cycles


def recording_dt(path: str) -> float | None:
    """The step a recording was made at (None if it does not say)."""
    if path.endswith(".mcap"):
        from grl.observe import read_recording

        return read_recording(path).dt
    from grl.sim import read_inputs

    _, _, times = read_inputs(path)
    return times[1] - times[0] if len(times) > 1 and math.isfinite(times[1]) else None

"""Putting the simulated world back: the simulator's side of `Runtime.rewind`.

While the runtime keeps a history (`Runtime.keep_history`), the simulation keeps, for
each cycle of it, the world as that cycle began: the robot (pose, odometer, bumper,
collisions), the sensors' noise (its random generator's state), the cycle count, the
command and the statistics a summary reads. `rewind(sim, k)` puts the program and the
world back to how they were k cycles ago, so that the same program resumed from there
runs the same cycles again (the same sensor readings, noise and all).
"""

from __future__ import annotations

import copy
from collections import deque
from typing import TYPE_CHECKING, Any, NamedTuple

from grl.errors import GrlError

if TYPE_CHECKING:
    from .simulation import Simulation


class World(NamedTuple):
    """The simulated world as cycle `cycle` began."""

    cycle: int
    robot: Any
    noise: Any
    approach: Any
    cycles: int
    command: tuple[float, float]
    faults: int
    driving: dict[str, int]
    drives: int  # how many (time, driver) changes there were
    path: int  # how many path points, at
    path_every: int


class Worlds:
    """The world of each cycle of the runtime's history (the same bound)."""

    def __init__(self, cycles: int) -> None:
        self.kept: deque[World] = deque(maxlen=cycles)

    def keep(self, sim: Simulation) -> None:
        self.kept.append(
            World(
                sim.rt.cycle,
                copy.copy(sim.robot),
                _noise_state(sim.noise),
                copy.copy(sim.approach),
                sim.cycles,
                sim.command,
                sim.faults,
                dict(sim.driving),
                len(sim.drives),
                len(sim.path),
                sim.path_every,
            )
        )

    def at(self, cycle: int) -> World:
        for w in reversed(self.kept):
            if w.cycle == cycle:
                return w
        raise GrlError(f"the simulated world of cycle {cycle} is not kept")

    def drop_after(self, cycle: int) -> None:
        while self.kept and self.kept[-1].cycle >= cycle:
            self.kept.pop()


def _noise_state(noise: Any) -> tuple[dict[str, Any], dict[str, Any]] | None:
    """The noise's fields (its pose, odometer: tuples and floats) and its random
    generator's state, which is much cheaper to keep than a copy of the generator."""
    if noise is None:
        return None
    fields = {k: v for k, v in vars(noise).items() if k != "rng"}
    return fields, noise.rng.bit_generator.state


def rewind(sim: Simulation, cycles: int) -> int:
    """Put the program and the simulated world back `cycles` cycles; the cycle that is
    next to run (again). Refused, nothing changed, if either is not kept that far."""
    worlds = sim.worlds
    if worlds is None or sim.rt.history is None:
        raise GrlError("no history is kept (keep_history starts one)")
    target = sim.rt.cycle - cycles
    first = worlds.kept[0].cycle if worlds.kept else sim.rt.cycle
    history = sim.rt.history.span()
    if history is not None and history[0] <= target < first:  # the robot came later
        raise GrlError(
            f"cannot rewind {cycles} cycle{'' if cycles == 1 else 's'} to cycle {target}: "
            "the simulated robot is "
            f"kept from cycle {first} on"
        )
    target = sim.rt.rewind(cycles)  # or its refusal: out of the history, or redefined
    w = worlds.at(target)
    sim.robot = copy.copy(w.robot)
    if sim.noise is not None and w.noise is not None:
        fields, generator = w.noise
        vars(sim.noise).update(fields)
        sim.noise.rng.bit_generator.state = generator
    sim.approach = copy.copy(w.approach)
    sim.cycles, sim.command, sim.faults = w.cycles, w.command, w.faults
    sim.driving = dict(w.driving)
    del sim.drives[w.drives :]
    if sim.path_every == w.path_every:  # else the path was thinned since: keep it
        del sim.path[w.path :]
        del sim.path_drivers[w.path :]
    sim.forget_readings()
    worlds.drop_after(target)
    return target

"""A small 2-D differential-drive robot simulator that hosts a Runtime."""

from grl.sim.robot import Robot
from grl.sim.simulation import Simulation
from grl.sim.world import World, load_world

__all__ = ["Robot", "Simulation", "World", "load_world"]

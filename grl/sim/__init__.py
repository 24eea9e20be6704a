"""A small 2-D differential-drive robot simulator that hosts a Runtime: the robot and
its world, the simulation loop, the picture of a run, and CSV recordings of inputs."""

from grl.sim.fleet import Fleet
from grl.sim.noise import Noise, NoiseModel, noise_model
from grl.sim.noise import add_options as noise_options
from grl.sim.picture import figure
from grl.sim.picture import save as save_picture
from grl.sim.recording import Recorder, read_inputs
from grl.sim.robot import ClosestApproach, Robot
from grl.sim.simulation import Simulation
from grl.sim.world import World, load_world

__all__ = [
    "Robot",
    "ClosestApproach",
    "Fleet",
    "Noise",
    "NoiseModel",
    "noise_model",
    "noise_options",
    "Simulation",
    "World",
    "load_world",
    "figure",
    "save_picture",
    "Recorder",
    "read_inputs",
]

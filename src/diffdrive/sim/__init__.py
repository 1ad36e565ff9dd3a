"""The simulator: scenarios in, frozen trajectories out."""

from .config import Faults, SimConfig
from .scenario import PythonController, Scenario
from .simulate import simulate, simulate_batch
from .trajectory import Trajectory

__all__ = [
    "Faults",
    "PythonController",
    "Scenario",
    "SimConfig",
    "Trajectory",
    "simulate",
    "simulate_batch",
]

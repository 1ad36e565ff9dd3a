"""The simulator: scenarios in, frozen trajectories out."""

from .batch import BatchResult
from .config import Faults, SimConfig
from .scenario import PythonController, Scenario
from .simulate import simulate, simulate_batch
from .stream import BatchRecording, load_batch
from .trajectory import Trajectory

__all__ = [
    "BatchRecording",
    "BatchResult",
    "Faults",
    "PythonController",
    "Scenario",
    "SimConfig",
    "Trajectory",
    "load_batch",
    "simulate",
    "simulate_batch",
]

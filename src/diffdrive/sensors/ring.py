"""A ring of identical range sensors evenly spaced around the robot (thesis chapter 6).

Sensor ``k`` of ``count`` sits at angle ``phi_k = start_angle + 2 pi k / count`` on a circle
of ``radius`` about the robot's centre, pointing outwards: its mount pose is
``[radius cos phi_k, radius sin phi_k, phi_k]``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params import ParameterError, check_nonnegative
from ..world import World
from .sharp import SharpGP2Y0A02
from .ultrasonic import Ultrasonic

__all__ = ["Ring", "RingReading"]


class RingReading(NamedTuple):
    """The readings of a ring.

    Attributes
    ----------
    mounts : ndarray, shape (count, 3)
        Each sensor's mount pose [m, m, rad].
    distances : ndarray, shape (..., count)
        Each sensor's distance reading [m] (the ``distance`` field of its reading).
    readings : tuple
        Each sensor's full reading, in ring order.
    """

    mounts: NDArray[np.float64]
    distances: NDArray[np.float64]
    readings: tuple[Any, ...]


@dataclass(frozen=True)
class Ring:
    """``count`` copies of one range sensor, evenly spaced around the body.

    Attributes
    ----------
    sensor : SharpGP2Y0A02 or Ultrasonic
        The sensor to replicate; its own mount is replaced.
    count : int
        Number of sensors, >= 1.
    radius : float
        Radius [m] of the circle the sensors sit on, >= 0.
    start_angle : float
        Angle [rad] of sensor 0 from the robot's heading.

    Examples
    --------
    >>> ring = Ring(Ultrasonic(), count=4, radius=0.05)
    >>> np.round(ring.mounts()[:, 2] / np.pi, 6).tolist()
    [0.0, 0.5, 1.0, 1.5]
    """

    sensor: SharpGP2Y0A02 | Ultrasonic = dataclasses.field(default_factory=Ultrasonic)
    count: int = 8
    radius: float = 0.05
    start_angle: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.sensor, SharpGP2Y0A02 | Ultrasonic):
            raise ParameterError(
                f"sensor must be a SharpGP2Y0A02 or Ultrasonic, got {type(self.sensor).__name__}"
            )
        c = self.count
        if isinstance(c, bool) or not isinstance(c, int) or c < 1:
            raise ParameterError(f"count must be an integer >= 1, got {c!r}")
        check_nonnegative(self, "radius")
        if not math.isfinite(self.start_angle):
            raise ParameterError(f"start_angle must be finite, got {self.start_angle!r}")

    def mounts(self) -> NDArray[np.float64]:
        """Mount poses ``(count, 3)`` [m, m, rad] of the ring's sensors."""
        phi = self.start_angle + 2.0 * np.pi * np.arange(self.count) / self.count
        return np.stack([self.radius * np.cos(phi), self.radius * np.sin(phi), phi], axis=-1)

    def sensors(self) -> tuple[SharpGP2Y0A02 | Ultrasonic, ...]:
        """The ring's sensors, each with its own mount."""
        return tuple(
            dataclasses.replace(self.sensor, mount=(float(m[0]), float(m[1]), float(m[2])))
            for m in self.mounts()
        )

    def sense(self, world: World, pose: ArrayLike, rng: np.random.Generator) -> RingReading:
        """Read every sensor in ring order at ``pose`` ``(..., 3)``, sharing ``rng``."""
        readings = tuple(s.sense(world, pose, rng) for s in self.sensors())
        distances = np.stack([np.asarray(r.distance, dtype=np.float64) for r in readings], -1)
        return RingReading(self.mounts(), distances, readings)

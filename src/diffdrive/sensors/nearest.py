"""The ideal sensor of the thesis's simulations: the exact nearest obstacle point.

The avoidance behaviours of thesis chapter 5 are simulated as if the robot knew the nearest
obstacle point exactly. :class:`Nearest` provides that, measured from the sensor's mounted
position (the robot's centre by default), optionally limited to a range.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params import ParameterError
from ..world import World, nearest_point
from .base import check_mount, sensor_rays

__all__ = ["Nearest", "NearestReading"]


class NearestReading(NamedTuple):
    """The nearest obstacle (fields have the pose batch's shape).

    Attributes
    ----------
    distance : ndarray
        Distance [m] to the nearest obstacle point; ``inf`` beyond ``max_range``.
    point : ndarray, shape (..., 2)
        That point [m] in the world frame; NaN beyond ``max_range``.
    """

    distance: NDArray[np.float64]
    point: NDArray[np.float64]


@dataclass(frozen=True)
class Nearest:
    """Ideal nearest-obstacle sensor (no noise).

    Attributes
    ----------
    mount : tuple of float
        ``[x, y, theta]`` on the robot [m, m, rad]; only the position matters.
    max_range : float
        Obstacles further than this [m] are not reported; > 0, may be ``inf``.

    Examples
    --------
    >>> from diffdrive.world import World
    >>> wall = World(segments=[[[0.5, 0.3], [0.5, 0.7]]])
    >>> r = Nearest().sense(wall, [0.0, 0.0, 0.0], np.random.default_rng(0))
    >>> round(float(r.distance), 4), r.point.tolist()
    (0.5831, [0.5, 0.3])
    """

    mount: tuple[float, float, float] = (0.0, 0.0, 0.0)
    max_range: float = math.inf

    def __post_init__(self) -> None:
        object.__setattr__(self, "mount", check_mount(self.mount))
        mr = self.max_range
        if isinstance(mr, bool) or not isinstance(mr, int | float) or not mr > 0:
            raise ParameterError(f"max_range must be > 0 m (or inf), got {mr!r}")

    def sense(
        self, world: World, pose: ArrayLike, rng: np.random.Generator | None = None
    ) -> NearestReading:
        """Return the nearest obstacle to the sensor at ``pose`` ``(..., 3)``; ``rng`` is unused."""
        origin, _ = sensor_rays(pose, self.mount)
        p = nearest_point(world, origin)
        d = np.hypot(p[..., 0] - origin[..., 0], p[..., 1] - origin[..., 1])
        far = ~(d <= self.max_range)
        d = np.where(far, np.inf, d)
        p = np.where(far[..., None], np.nan, p)
        return NearestReading(d[()], p)

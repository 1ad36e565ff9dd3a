"""An HC-SR04-like ultrasonic range sensor.

The sensor sends a burst and times the first echo, so its reading is the nearest obstacle
anywhere in its beam cone: the model casts ``rays`` rays evenly over the cone and takes the
minimum. Readings nearer than ``min_range`` read ``min_range``; with no echo inside
``max_range`` (or on a random dropout) the reading is ``max_range`` or NaN, as
``no_echo`` chooses. HC-SR04 modules are usually quoted at 2 cm–4 m with a beam of about
15 degrees either side of the axis, which are the defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params import ParameterError, check_nonnegative, check_positive
from ..world import World, raycast
from .base import check_mount, sensor_rays

__all__ = ["Ultrasonic", "UltrasonicReading"]


class UltrasonicReading(NamedTuple):
    """One ultrasonic reading (fields have the pose batch's shape).

    Attributes
    ----------
    true_distance : ndarray
        Exact distance [m] to the nearest obstacle in the cone (``inf`` if none).
    distance : ndarray
        The reading [m]: noisy, clipped to ``[min_range, max_range]``; ``max_range`` or
        NaN where there was no echo.
    echo : ndarray of bool
        False where no echo came back (nothing in range, or a dropout).
    """

    true_distance: NDArray[np.float64]
    distance: NDArray[np.float64]
    echo: NDArray[np.bool_]


@dataclass(frozen=True)
class Ultrasonic:
    """HC-SR04-like sonar: beam cone, first echo, noise and dropouts.

    Attributes
    ----------
    mount : tuple of float
        ``[x, y, theta]`` on the robot [m, m, rad].
    min_range : float
        Nearest distance [m] it can report, >= 0; closer objects read this.
    max_range : float
        Furthest echo [m], > ``min_range``.
    cone_half_angle : float
        Half-width [rad] of the beam, in [0, pi/2). Too narrow and it misses obstacles
        the real sensor would hear.
    rays : int
        Rays cast over the cone, >= 1 (an odd count includes the axis).
    noise_std : float
        Standard deviation [m] of Gaussian range noise, >= 0.
    dropout : float
        Probability in [0, 1] that a reading has no echo.
    no_echo : {"max_range", "nan"}
        What a reading without echo reports.

    Examples
    --------
    >>> from diffdrive.world import World
    >>> wall = World(segments=[[[1.0, -1.0], [1.0, 1.0]]])
    >>> s = Ultrasonic(noise_std=0.0)
    >>> r = s.sense(wall, [0.0, 0.0, 0.0], np.random.default_rng(0))
    >>> float(r.distance), bool(r.echo)
    (1.0, True)
    """

    mount: tuple[float, float, float] = (0.0, 0.0, 0.0)
    min_range: float = 0.02
    max_range: float = 4.0
    cone_half_angle: float = math.radians(15.0)
    rays: int = 7
    noise_std: float = 0.003
    dropout: float = 0.0
    no_echo: Literal["max_range", "nan"] = "max_range"

    def __post_init__(self) -> None:
        object.__setattr__(self, "mount", check_mount(self.mount))
        check_nonnegative(self, "min_range", "cone_half_angle", "noise_std", "dropout")
        check_positive(self, "max_range")
        if not self.max_range > self.min_range:
            raise ParameterError(
                f"max_range ({self.max_range}) must be greater than min_range ({self.min_range})"
            )
        if not self.cone_half_angle < math.pi / 2:
            raise ParameterError(f"cone_half_angle must be < pi/2 rad, got {self.cone_half_angle}")
        if not self.dropout <= 1.0:
            raise ParameterError(f"dropout must be a probability in [0, 1], got {self.dropout}")
        if isinstance(self.rays, bool) or not isinstance(self.rays, int) or self.rays < 1:
            raise ParameterError(f"rays must be an integer >= 1, got {self.rays!r}")
        if self.no_echo not in ("max_range", "nan"):
            raise ParameterError(f"no_echo must be 'max_range' or 'nan', got {self.no_echo!r}")

    def ray_offsets(self) -> NDArray[np.float64]:
        """Angles [rad] of the cone's rays relative to its axis."""
        if self.rays == 1:
            return np.zeros(1)
        return np.linspace(-self.cone_half_angle, self.cone_half_angle, self.rays)

    def sense(self, world: World, pose: ArrayLike, rng: np.random.Generator) -> UltrasonicReading:
        """Read the sensor at ``pose`` ``(..., 3)`` in ``world``, drawing noise from ``rng``.

        Each call draws the range noise first and then the dropouts, one value per pose.
        """
        origin, angles = sensor_rays(pose, self.mount, self.ray_offsets())
        hits = raycast(world, origin[..., None, :], angles, self.max_range).min(axis=-1)
        d = hits
        if self.noise_std > 0.0:
            d = d + rng.normal(0.0, self.noise_std, size=d.shape)
        echo = np.isfinite(hits)
        if self.dropout > 0.0:
            echo &= rng.random(size=d.shape) >= self.dropout
        d = np.clip(d, self.min_range, self.max_range)
        d = np.where(echo, d, np.nan if self.no_echo == "nan" else self.max_range)
        return UltrasonicReading(hits[()], d[()], echo[()])

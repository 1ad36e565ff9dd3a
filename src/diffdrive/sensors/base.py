"""What every range sensor shares: the mount pose, beam directions and obstacle points.

A sensor sits on the robot at a mount pose ``[x, y, theta]``: ``x`` [m] forward and ``y`` [m]
to the left of the robot's centre, ``theta`` [rad] the beam's direction relative to the
robot's heading. For a robot at ``(x_r, y_r, theta_r)`` the sensor's origin is
``(x_r, y_r) + R(theta_r) (x, y)`` and its beam points along ``theta_r + theta``.

Sensors are frozen dataclasses validated in ``__post_init__``; each has
``sense(world, pose, rng) -> reading``. ``pose`` is one pose ``(3,)`` or a batch
``(..., 3)``; the reading's fields then have the batch's shape. ``rng`` is a
:class:`numpy.random.Generator` that the caller owns (DESIGN.md: explicit randomness).
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from ..params import ParameterError

__all__ = [
    "Sensor",
    "check_mount",
    "mount_origin_kernel",
    "obstacle_point",
    "sensor_rays",
]


class Sensor(Protocol):
    """A range sensor: a frozen config with a mount pose and ``sense``."""

    mount: tuple[float, float, float]

    def sense(self, world: Any, pose: ArrayLike, rng: np.random.Generator) -> Any:
        """Read the sensor once at ``pose`` in ``world``."""
        ...


def check_mount(mount: Any) -> tuple[float, float, float]:
    """Validate a mount pose ``[x, y, theta]`` ([m], [m], [rad]) and return it as a tuple."""
    try:
        m = tuple(float(v) for v in mount)
    except (TypeError, ValueError):
        raise ParameterError(f"mount must be [x, y, theta] (m, m, rad), got {mount!r}") from None
    if len(m) != 3 or not all(math.isfinite(v) for v in m):
        raise ParameterError(f"mount must be three finite numbers [x, y, theta], got {mount!r}")
    return m[0], m[1], m[2]


@njit(cache=True)
def mount_origin_kernel(
    x: float, y: float, theta: float, mx: float, my: float, mtheta: float
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Return the sensor's origin ``(sx, sy)`` [m] and beam direction [rad] in the world."""
    c = math.cos(theta)
    s = math.sin(theta)
    return x + c * mx - s * my, y + s * mx + c * my, theta + mtheta


def _poses(pose: ArrayLike) -> NDArray[np.float64]:
    p = np.asarray(pose, dtype=np.float64)
    if p.ndim == 0 or p.shape[-1] != 3:
        raise ValueError(f"pose must have shape (..., 3) [x, y, theta], got {p.shape}")
    return p


def sensor_rays(
    pose: ArrayLike, mount: tuple[float, float, float], offsets: ArrayLike = (0.0,)
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Ray origins ``(..., 2)`` [m] and angles ``(..., k)`` [rad] of a mounted sensor's beam.

    ``offsets`` are the rays' angles [rad] relative to the beam's axis.

    Examples
    --------
    >>> o, a = sensor_rays([1.0, 0.0, np.pi / 2], (0.1, 0.0, 0.0))
    >>> np.round(o, 12).tolist(), np.round(a / np.pi, 12).tolist()
    ([1.0, 0.1], [0.5])
    """
    p = _poses(pose)
    mx, my, mth = mount
    c, s = np.cos(p[..., 2]), np.sin(p[..., 2])
    origin = np.stack([p[..., 0] + c * mx - s * my, p[..., 1] + s * mx + c * my], axis=-1)
    angles = (p[..., 2] + mth)[..., None] + np.asarray(offsets, dtype=np.float64)
    return origin, angles


def obstacle_point(
    pose_estimate: ArrayLike, mount: ArrayLike, distance: ArrayLike
) -> NDArray[np.float64]:
    """Estimate the obstacle point a reading implies, as the firmware does.

    ``x_o = x_s + d cos(theta + theta_m)``, ``y_o = y_s + d sin(theta + theta_m)``, where
    ``(x_s, y_s)`` is the sensor's origin (the mount offset turned by the estimated heading).
    With a zero mount this is the thesis firmware's ``x_o = x + d cos(theta)``.

    Parameters
    ----------
    pose_estimate : array_like, shape (..., 3)
        The robot's estimated pose (odometry) ``[x, y, theta]`` [m, m, rad].
    mount : array_like, shape (3,)
        The sensor's mount pose ``[x, y, theta]`` on the robot.
    distance : array_like, shape (...)
        The range reading [m]; broadcast against the poses.

    Returns
    -------
    ndarray, shape (..., 2)
        The estimated obstacle point [m] in the world frame (NaN for a NaN reading).

    Examples
    --------
    >>> obstacle_point([0.0, 0.0, 0.0], [0.0, 0.0, np.pi / 2], 0.2).round(12).tolist()
    [0.0, 0.2]
    """
    m = check_mount(np.asarray(mount, dtype=np.float64).reshape(-1))
    origin, angles = sensor_rays(pose_estimate, m)
    d = np.asarray(distance, dtype=np.float64)
    a = angles[..., 0]
    return np.stack([origin[..., 0] + d * np.cos(a), origin[..., 1] + d * np.sin(a)], axis=-1)

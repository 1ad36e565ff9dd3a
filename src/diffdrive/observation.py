"""What a controller sees at a control sample: time, pose, goal and range readings.

The simulator fills one float64 array per robot at every control sample and hands it to
the law's compiled step (``step(params, state, obs, dt)``, :mod:`diffdrive.law`). Layout:

``obs[O_T]``, ``obs[O_X]``, ``obs[O_Y]``, ``obs[O_THETA]``
    the time [s] and the pose the controller is fed (true or odometry) [m, m, rad];
``obs[O_GOAL_X]``, ``obs[O_GOAL_Y]``, ``obs[O_GOAL_THETA]``, ``obs[O_HAS_GOAL_THETA]``
    the goal, and 1.0 when it has a heading (0.0 for a point);
``obs[OBS_HEADER:]``, the **readings block**:

``block[0]``
    ``n``, the number of readings (0 without sensors).
``block[1 + READING_FIELDS * i : ...]``, ``i < n``
    reading ``i``: ``range`` [m] (``inf`` when nothing is seen), ``angle`` [rad] the beam's
    direction in the robot's frame, ``mount_x``, ``mount_y`` [m] the sensor's position in
    the robot's frame, and ``flag`` (0 valid, 1 too close — the range is then the sensor's
    minimum —, 2 nothing in range or no echo).

A controller turns reading ``i`` into an obstacle point in the world with its own pose
estimate, as the firmware does (``x_o = x + d cos(theta + a)``, plus the mount offset):
:func:`reading_point`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "FLAG_NONE",
    "FLAG_TOO_CLOSE",
    "FLAG_VALID",
    "MAX_READINGS",
    "OBS_HEADER",
    "OBS_SIZE",
    "O_GOAL_THETA",
    "O_GOAL_X",
    "O_GOAL_Y",
    "O_HAS_GOAL_THETA",
    "O_T",
    "O_THETA",
    "O_X",
    "O_Y",
    "READINGS_SIZE",
    "READING_FIELDS",
    "make_observation",
    "nearest_reading",
    "pack_observation",
    "reading_point",
    "readings_block",
]

O_T, O_X, O_Y, O_THETA = 0, 1, 2, 3
O_GOAL_X, O_GOAL_Y, O_GOAL_THETA, O_HAS_GOAL_THETA = 4, 5, 6, 7
OBS_HEADER = 8
MAX_READINGS = 32
READING_FIELDS = 5
#: Floats of the readings block (the count, then the readings).
READINGS_SIZE = 1 + READING_FIELDS * MAX_READINGS
OBS_SIZE = OBS_HEADER + READINGS_SIZE
FLAG_VALID, FLAG_TOO_CLOSE, FLAG_NONE = 0, 1, 2


def readings_block(obs: NDArray[np.float64]) -> NDArray[np.float64]:
    """The readings block of a full observation array (a view)."""
    return obs[OBS_HEADER:]


def pack_observation(
    t: float, pose: ArrayLike, goal: ArrayLike, readings: ArrayLike | None
) -> NDArray[np.float64]:
    """A full observation array from its parts (``readings``: a readings block or none)."""
    obs = np.zeros(OBS_SIZE)
    g = np.asarray(goal, dtype=float).ravel()
    obs[O_T] = t
    obs[O_X : O_THETA + 1] = np.asarray(pose, dtype=float)[:3]
    obs[O_GOAL_X], obs[O_GOAL_Y] = g[0], g[1]
    if g.size == 3:
        obs[O_GOAL_THETA], obs[O_HAS_GOAL_THETA] = g[2], 1.0
    if readings is not None:
        r = np.asarray(readings, dtype=float).ravel()
        obs[OBS_HEADER : OBS_HEADER + r.size] = r[:READINGS_SIZE]
    return obs


def make_observation(
    readings: Sequence[tuple[float, float] | tuple[float, float, float, float, int]],
) -> NDArray[np.float64]:
    """Pack readings ``(range, angle[, mount_x, mount_y, flag])`` into a readings block.

    Examples
    --------
    >>> obs = make_observation([(0.5, 0.0), (math.inf, 1.0)])
    >>> int(obs[0]), float(obs[1]), float(obs[6 + 4])
    (2, 0.5, 2.0)
    """
    if len(readings) > MAX_READINGS:
        raise ValueError(f"at most {MAX_READINGS} readings, got {len(readings)}")
    obs = np.zeros(READINGS_SIZE)
    obs[0] = len(readings)
    for i, r in enumerate(readings):
        full = (*r, 0.0, 0.0, -1)[:5] if len(r) == 2 else r
        rng, ang, mx, my, flag = full
        if flag == -1:
            flag = FLAG_NONE if not math.isfinite(rng) else FLAG_VALID
        obs[1 + READING_FIELDS * i : 1 + READING_FIELDS * (i + 1)] = (rng, ang, mx, my, flag)
    return obs


@njit(cache=True)
def reading_point(
    obs: NDArray[np.float64], i: int, x: float, y: float, theta: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """World point of reading ``i`` seen from pose ``(x, y, theta)`` (``inf`` if none)."""
    base = 1 + READING_FIELDS * i
    r = obs[base]
    if not r < math.inf:
        return math.inf, math.inf
    c, s = math.cos(theta), math.sin(theta)
    ox = x + c * obs[base + 2] - s * obs[base + 3]
    oy = y + s * obs[base + 2] + c * obs[base + 3]
    a = theta + obs[base + 1]
    return ox + r * math.cos(a), oy + r * math.sin(a)


@njit(cache=True)
def nearest_reading(obs: NDArray[np.float64]) -> int:  # pragma: no cover - compiled
    """Index of the shortest finite reading, or -1 when nothing is seen."""
    best, best_r = -1, math.inf
    for i in range(int(obs[0])):
        r = obs[1 + READING_FIELDS * i]
        if r < best_r:
            best, best_r = i, r
    return best

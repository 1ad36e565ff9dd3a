"""What a controller sees at a control sample: time, pose, goal and range readings.

The simulator fills one float64 array per robot at every control sample and hands it to
the law's compiled step (``step(params, state, obs, dt)``, :mod:`diffdrive.law`), sized for
the readings the scenario declares (any number: ``obs_size(n)`` floats, so memory grows with
what is declared). Layout:

``obs[O_T]``, ``obs[O_X]``, ``obs[O_Y]``, ``obs[O_THETA]``
    the time [s] and the pose the controller is fed (true or odometry) [m, m, rad];
``obs[O_GOAL_X]``, ``obs[O_GOAL_Y]``, ``obs[O_GOAL_THETA]``, ``obs[O_HAS_GOAL_THETA]``
    the goal, and 1.0 when it has a heading (0.0 for a point);
``obs[OBS_HEADER:]``, the **readings block** (``block_size(n)`` floats), through the named
offsets below:

``block[N_READINGS_AT]`` (0)
    ``n``, the number of readings (0 without sensors).
``block[READINGS_AT + READING_FIELDS * i : ...]`` (``1 + 5 i``), ``i < n``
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
    "N_READINGS_AT",
    "OBS_HEADER",
    "O_GOAL_THETA",
    "O_GOAL_X",
    "O_GOAL_Y",
    "O_HAS_GOAL_THETA",
    "O_T",
    "O_THETA",
    "O_X",
    "O_Y",
    "READINGS_AT",
    "READING_FIELDS",
    "block_size",
    "make_observation",
    "nearest_reading",
    "obs_size",
    "pack_observation",
    "reading_point",
    "readings_block",
]

O_T, O_X, O_Y, O_THETA = 0, 1, 2, 3
O_GOAL_X, O_GOAL_Y, O_GOAL_THETA, O_HAS_GOAL_THETA = 4, 5, 6, 7
#: Floats in front of the readings block.
OBS_HEADER = 8

READING_FIELDS = 5
#: Index of the reading count in an observation array.
N_READINGS_AT = 0
#: Index of reading 0's first field; reading ``i`` starts at ``READINGS_AT + READING_FIELDS * i``.
READINGS_AT = 1
FLAG_VALID, FLAG_TOO_CLOSE, FLAG_NONE = 0, 1, 2


def block_size(n_readings: int) -> int:
    """Length of a readings block holding ``n_readings`` readings.

    Examples
    --------
    >>> block_size(0), block_size(360)
    (1, 1801)
    """
    n = int(n_readings)
    if n < 0:
        raise ValueError(f"the reading count must be >= 0, got {n_readings!r}")
    return READINGS_AT + READING_FIELDS * n


def obs_size(n_readings: int) -> int:
    """Length of a whole observation array (header and readings block) for ``n_readings``.

    Examples
    --------
    >>> obs_size(0), obs_size(360)
    (9, 1809)
    """
    return OBS_HEADER + block_size(n_readings)


def readings_block(obs: NDArray[np.float64]) -> NDArray[np.float64]:
    """The readings block of a whole observation array (a view)."""
    return obs[OBS_HEADER:]


def pack_observation(
    t: float, pose: ArrayLike, goal: ArrayLike, readings: ArrayLike | None
) -> NDArray[np.float64]:
    """A whole observation array from its parts (``readings``: a readings block or none)."""
    r = np.zeros(block_size(0)) if readings is None else np.asarray(readings, dtype=float).ravel()
    obs = np.zeros(OBS_HEADER + r.size)
    g = np.asarray(goal, dtype=float).ravel()
    obs[O_T] = t
    obs[O_X : O_THETA + 1] = np.asarray(pose, dtype=float)[:3]
    obs[O_GOAL_X], obs[O_GOAL_Y] = g[0], g[1]
    if g.size == 3:
        obs[O_GOAL_THETA], obs[O_HAS_GOAL_THETA] = g[2], 1.0
    obs[OBS_HEADER:] = r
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
    obs = np.zeros(block_size(len(readings)))
    obs[N_READINGS_AT] = len(readings)
    for i, r in enumerate(readings):
        full = (*r, 0.0, 0.0, -1)[:5] if len(r) == 2 else r
        rng, ang, mx, my, flag = full
        if flag == -1:
            flag = FLAG_NONE if not math.isfinite(rng) else FLAG_VALID
        base = READINGS_AT + READING_FIELDS * i
        obs[base : base + READING_FIELDS] = (rng, ang, mx, my, flag)
    return obs


@njit(cache=True)
def reading_point(
    obs: NDArray[np.float64], i: int, x: float, y: float, theta: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """World point of reading ``i`` of a readings block seen from ``(x, y, theta)``.

    ``inf`` when the reading saw nothing.
    """
    base = READINGS_AT + READING_FIELDS * i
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
    """Index of the shortest finite reading of a readings block, or -1 when nothing is seen."""
    best, best_r = -1, math.inf
    for i in range(int(obs[N_READINGS_AT])):
        r = obs[READINGS_AT + READING_FIELDS * i]
        if r < best_r:
            best, best_r = i, r
    return best

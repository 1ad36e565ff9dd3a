"""Odometry: the pose estimate from wheel-encoder ticks, as the firmware computes it.

Each control sample turns the ticks counted since the previous sample into wheel arc
lengths ``s_l = 2 pi R n_l / N`` and ``s_r``, then into the robot's advance
``ds = (s_l + s_r) / 2`` and turn ``dtheta = (s_r - s_l) / L`` (eq 3.1 times the sample time),
and integrates them either by Euler (eqs 3.16-3.18) or along the exact arc (eqs 3.19-3.21,
in the continuous ``sinc`` form of :mod:`diffdrive.kinematics`).

Single-channel encoders count without sign; the caller gives each count the sign of the
wheel's commanded direction, as the thesis firmware does implicitly.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from .kinematics import INTEGRATORS, Integrator, arc_increment

__all__ = ["odometry_increment", "odometry_update"]


@njit(cache=True)
def odometry_increment(
    x: float,
    y: float,
    theta: float,
    ticks_left: float,
    ticks_right: float,
    metres_per_tick: float,
    wheel_separation: float,
    method: int,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Advance an odometry pose by one sample's ticks (compiled scalar kernel).

    ``method``: 0 Euler, 1 exact arc (RK4 is treated as the exact arc: for a constant
    twist over the sample the arc is already exact), 3 semi-implicit Euler (the heading
    first, then the position along the new heading).
    """
    s_l = ticks_left * metres_per_tick
    s_r = ticks_right * metres_per_tick
    ds = 0.5 * (s_l + s_r)
    dtheta = (s_r - s_l) / wheel_separation
    if method == 0:
        return x + ds * math.cos(theta), y + ds * math.sin(theta), theta + dtheta
    if method == 3:
        th = theta + dtheta
        return x + ds * math.cos(th), y + ds * math.sin(th), th
    dx, dy = arc_increment(theta, ds, dtheta)
    return x + dx, y + dy, theta + dtheta


def odometry_update(
    pose: ArrayLike,
    ticks: ArrayLike,
    wheel_radius: float = 0.019,
    wheel_separation: float = 0.099,
    ticks_per_rev: int = 20,
    method: Integrator = "arc",
) -> NDArray[np.float64]:
    """Integrate a sequence of per-sample tick counts into poses.

    Parameters
    ----------
    pose : array_like, shape (3,)
        Start pose ``x`` [m], ``y`` [m], ``theta`` [rad].
    ticks : array_like, shape (K, 2) or (2,)
        Signed ticks ``(left, right)`` counted in each of K samples.
    wheel_radius, wheel_separation : float
        [m], both > 0.
    ticks_per_rev : int
        Encoder ticks per wheel revolution, > 0.
    method : {"euler", "arc", "rk4", "semi_implicit"}
        Euler (3.16-3.18) or exact arc (3.19-3.21); ``"rk4"`` is the exact arc;
        ``"semi_implicit"`` turns first, then moves along the new heading.

    Returns
    -------
    ndarray, shape (K, 3) or (3,)
        The pose after each sample (unwrapped heading).

    Examples
    --------
    >>> # 20 ticks on both wheels = one revolution = 2 pi R straight ahead
    >>> odometry_update([0, 0, 0], [20, 20], 0.019, 0.099, 20).round(6)
    array([0.119381, 0.      , 0.      ])
    """
    if method not in INTEGRATORS:
        raise ValueError(f"method must be one of {sorted(INTEGRATORS)}, got {method!r}")
    if not (wheel_radius > 0 and wheel_separation > 0 and ticks_per_rev > 0):
        raise ValueError("wheel_radius, wheel_separation and ticks_per_rev must be positive")
    p = np.asarray(pose, dtype=float)
    t = np.asarray(ticks, dtype=float)
    single = t.ndim == 1
    t = np.atleast_2d(t)
    if p.shape != (3,) or t.shape[-1] != 2:
        raise ValueError(f"pose must be (3,) and ticks (K, 2); got {p.shape}, {t.shape}")
    mpt = 2.0 * math.pi * wheel_radius / ticks_per_rev
    out = np.empty((t.shape[0], 3))
    x, y, th = p
    code = INTEGRATORS[method]
    for k in range(t.shape[0]):
        x, y, th = odometry_increment(x, y, th, t[k, 0], t[k, 1], mpt, wheel_separation, code)
        out[k] = (x, y, th)
    return out[0] if single else out

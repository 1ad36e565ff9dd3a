"""Unicycle kinematics and the differential-drive wheel map.

Thesis references: the wheel map M of eq 3.1 and its inverse (eq 4.5), the non-holonomic
unicycle model of eq 3.4, and its discretisations: Euler (eqs 3.16-3.18), the exact
arc (eqs 3.19-3.21), classical RK4 and the semi-implicit Euler step of listings A.6-A.8
(the heading is advanced first and the position moves along the new heading).

Conventions
-----------
* pose ``(..., 3)``: ``x`` [m], ``y`` [m], ``theta`` [rad];
* twist ``(..., 2)``: ``v`` [m/s], ``omega`` [rad/s];
* wheel speeds ``(..., 2)``: ``(left, right)`` [rad/s], positive rolls the robot forward.

The exact arc is written in the form ``d * sinc(h) * cos(theta + h)`` with ``h = omega dt / 2``,
which equals eq 3.19 for ``omega != 0`` and stays exact and continuous as ``omega -> 0``
(a Taylor series replaces ``sin(h)/h`` for tiny ``h``), so no Euler branch is needed.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "INTEGRATORS",
    "Integrator",
    "arc_increment",
    "twist_to_wheels",
    "unicycle_step",
    "wheel_matrix",
    "wheels_to_twist",
]

Integrator = Literal["euler", "arc", "rk4", "semi_implicit"]
#: Integrator names and the integer codes the compiled kernels use.
INTEGRATORS: dict[str, int] = {"euler": 0, "arc": 1, "rk4": 2, "semi_implicit": 3}


def wheel_matrix(wheel_radius: float, wheel_separation: float) -> NDArray[np.float64]:
    """Return M of eq 3.1 with columns ordered ``(left, right)``.

    ``[v, omega] = M @ [omega_left, omega_right]``.

    Examples
    --------
    >>> wheel_matrix(0.02, 0.1)
    array([[ 0.01,  0.01],
           [-0.2 ,  0.2 ]])
    """
    r, sep = float(wheel_radius), float(wheel_separation)
    return np.array([[r / 2.0, r / 2.0], [-r / sep, r / sep]])


def wheels_to_twist(
    wheel_speeds: ArrayLike, wheel_radius: float, wheel_separation: float
) -> NDArray[np.float64]:
    """Map wheel speeds ``(..., 2)`` ``(left, right)`` [rad/s] to a twist ``(..., 2)`` (eq 3.1)."""
    w = np.asarray(wheel_speeds, dtype=float)
    v = 0.5 * wheel_radius * (w[..., 0] + w[..., 1])
    omega = wheel_radius / wheel_separation * (w[..., 1] - w[..., 0])
    return np.stack([v, omega], axis=-1)


def twist_to_wheels(
    twist: ArrayLike, wheel_radius: float, wheel_separation: float
) -> NDArray[np.float64]:
    """Map a twist ``(..., 2)`` to wheel speeds ``(..., 2)`` ``(left, right)`` (eq 4.5)."""
    t = np.asarray(twist, dtype=float)
    half = 0.5 * wheel_separation * t[..., 1]
    return np.stack([(t[..., 0] - half) / wheel_radius, (t[..., 0] + half) / wheel_radius], -1)


@njit(cache=True)
def sinc_half(h: float) -> float:  # pragma: no cover - compiled
    """Return ``sin(h) / h``, exact to double precision near zero."""
    if abs(h) < 1e-4:
        h2 = h * h
        return 1.0 - h2 / 6.0 + h2 * h2 / 120.0
    return math.sin(h) / h


@njit(cache=True)
def arc_increment(
    theta: float, ds: float, dtheta: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(dx, dy)`` of a circular arc of length ``ds`` turning by ``dtheta``."""
    h = 0.5 * dtheta
    f = ds * sinc_half(h)
    return f * math.cos(theta + h), f * math.sin(theta + h)


@njit(cache=True)
def step_pose(
    x: float, y: float, theta: float, v: float, omega: float, dt: float, method: int
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Advance one pose by a constant twist over ``dt`` (compiled scalar kernel).

    ``method``: 0 Euler (eqs 3.16-3.18), 1 exact arc (3.19-3.21), 2 classical RK4,
    3 semi-implicit Euler (heading first, then the position along the new heading, as
    listings A.6-A.8 update).
    """
    if method == 0:
        return x + v * dt * math.cos(theta), y + v * dt * math.sin(theta), theta + omega * dt
    if method == 3:
        th = theta + omega * dt
        return x + v * dt * math.cos(th), y + v * dt * math.sin(th), th
    if method == 1:
        dx, dy = arc_increment(theta, v * dt, omega * dt)
        return x + dx, y + dy, theta + omega * dt
    # RK4 of (x, y, theta)' = (v cos theta, v sin theta, omega) with constant (v, omega)
    k1x, k1y = v * math.cos(theta), v * math.sin(theta)
    t2 = theta + 0.5 * dt * omega
    k2x, k2y = v * math.cos(t2), v * math.sin(t2)
    t4 = theta + dt * omega
    k4x, k4y = v * math.cos(t4), v * math.sin(t4)
    return (
        x + dt / 6.0 * (k1x + 4.0 * k2x + k4x),
        y + dt / 6.0 * (k1y + 4.0 * k2y + k4y),
        theta + omega * dt,
    )


@njit(cache=True)
def _step_many(
    poses: NDArray[np.float64], twists: NDArray[np.float64], dt: float, method: int
) -> NDArray[np.float64]:  # pragma: no cover - compiled
    out = np.empty_like(poses)
    for i in range(poses.shape[0]):
        x, y, th = step_pose(
            poses[i, 0], poses[i, 1], poses[i, 2], twists[i, 0], twists[i, 1], dt, method
        )
        out[i, 0] = x
        out[i, 1] = y
        out[i, 2] = th
    return out


def unicycle_step(
    pose: ArrayLike, twist: ArrayLike, dt: float, method: Integrator = "euler"
) -> NDArray[np.float64]:
    """Advance poses by one step of the unicycle model (eq 3.4) with a constant twist.

    Parameters
    ----------
    pose : array_like, shape (..., 3)
        ``x`` [m], ``y`` [m], ``theta`` [rad].
    twist : array_like, shape (..., 2)
        ``v`` [m/s], ``omega`` [rad/s]; broadcast against ``pose``.
    dt : float
        Step [s], > 0.
    method : {"euler", "arc", "rk4", "semi_implicit"}
        Euler (eqs 3.16-3.18), the exact arc (3.19-3.21), classical RK4, or semi-implicit
        Euler (heading first, then the position along the new heading: listings A.6-A.8).

    Returns
    -------
    ndarray, shape (..., 3)
        The new poses; headings are not wrapped.

    Examples
    --------
    >>> unicycle_step([0.0, 0.0, 0.0], [1.0, 0.0], 0.5)
    array([0.5, 0. , 0. ])
    """
    if method not in INTEGRATORS:
        raise ValueError(f"method must be one of {sorted(INTEGRATORS)}, got {method!r}")
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt must be a positive finite number of seconds, got {dt!r}")
    p = np.asarray(pose, dtype=float)
    t = np.asarray(twist, dtype=float)
    if p.shape[-1:] != (3,) or t.shape[-1:] != (2,):
        raise ValueError(f"pose must be (..., 3) and twist (..., 2); got {p.shape}, {t.shape}")
    shape = np.broadcast_shapes(p.shape[:-1], t.shape[:-1])
    pb = np.ascontiguousarray(np.broadcast_to(p, (*shape, 3)).reshape(-1, 3))
    tb = np.ascontiguousarray(np.broadcast_to(t, (*shape, 2)).reshape(-1, 2))
    return _step_many(pb, tb, float(dt), INTEGRATORS[method]).reshape(*shape, 3)

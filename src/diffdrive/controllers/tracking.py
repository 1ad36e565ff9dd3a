"""Tracking a time-parameterised reference: the Kanayama law, with circle and figure eight.

A reference robot moves along ``(x_r(t), y_r(t))`` with heading ``theta_r``, speed ``v_r`` and
turn rate ``omega_r`` (all from the reference's closed form at the observation's time). The
tracking error in the robot's frame is

    e_x     =  cos(theta) (x_r - x) + sin(theta) (y_r - y)
    e_y     = -sin(theta) (x_r - x) + cos(theta) (y_r - y)
    e_theta =  wrap(theta_r - theta)

and the law (Kanayama, Kimura, Miyazaki and Noguchi, 1990) is

    v     = v_r cos(e_theta) + k_x e_x
    omega = omega_r + v_r (k_y e_y + k_theta sin(e_theta))

With ``k_x, k_y, k_theta > 0`` and ``v_r > 0`` the error converges to zero (a Lyapunov
function ``(e_x^2 + e_y^2)/2 + (1 - cos e_theta)/k_y`` decreases). Linearised about zero
error on a reference of constant ``v_r`` and ``omega_r`` (a line or a circle) the error obeys
``de/dt = A e`` with

    A = [[-k_x,      omega_r,  0         ],
         [-omega_r,  0,        v_r       ],
         [ 0,       -v_r k_y, -v_r k_theta]]

so on a straight line the lateral and heading errors have the characteristic polynomial
``s^2 + v_r k_theta s + v_r^2 k_y``: critically damped for ``k_theta = 2 sqrt(k_y)``.

This law is written with the package's public route only (:mod:`diffdrive.law`): a
declared config, one compiled step, a registry entry.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..law import Law, declare, index_of, param
from ..observation import O_T, O_THETA, O_X, O_Y

__all__ = ["TRACKING", "TrackingConfig", "reference_pose", "tracking_step"]

REFERENCES = ("line", "circle", "eight")


@declare
class TrackingConfig:
    """A reference trajectory and the gains of the Kanayama tracking law."""

    reference: str = param(
        "circle",
        kind="choice",
        choices=REFERENCES,
        doc="The reference: a line along the x axis, a circle, or a figure eight "
        "(Gerono's lemniscate)",
    )
    speed: float = param(0.1, unit="m/s", gt=0, le=10.0, doc="The reference's speed v_r")
    size: float = param(
        0.5,
        unit="m",
        gt=0,
        doc="Radius of the circle, half-width of the figure eight (unused by the line)",
    )
    center_x: float = param(0.0, unit="m", doc="Centre of the circle or eight, x")
    center_y: float = param(0.0, unit="m", doc="Centre of the circle or eight, y")
    k_x: float = param(1.0, unit="1/s", gt=0, doc="Gain on the along-track error e_x")
    k_y: float = param(4.0, unit="1/m^2", gt=0, doc="Gain on the cross-track error e_y")
    k_theta: float = param(4.0, unit="1/m", gt=0, doc="Gain on the heading error e_theta")
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")


P = index_of(TrackingConfig)
_LINE, _CIRCLE, _EIGHT = 0, 1, 2


@njit(cache=True)
def reference_pose(
    params: NDArray[np.float64], t: float
) -> tuple[float, float, float, float, float]:  # pragma: no cover - compiled
    """``(x_r, y_r, theta_r, v_r, omega_r)`` of the reference at time ``t`` [s].

    The circle starts at ``(cx, cy - R)`` heading +x and turns counter-clockwise; the eight
    ``x = cx + A sin(w t)``, ``y = cy + (A/2) sin(2 w t)`` is run at the speed it has at its
    centre, ``w = v / (sqrt(2) A)`` (its speed varies along it); the line starts at the
    centre heading +x.
    """
    kind = int(params[P.reference])
    v = params[P.speed]
    a = params[P.size]
    cx, cy = params[P.center_x], params[P.center_y]
    if kind == _LINE:
        return cx + v * t, cy, 0.0, v, 0.0
    if kind == _CIRCLE:
        w = v / a
        return cx + a * math.sin(w * t), cy - a * math.cos(w * t), w * t, v, w
    # Gerono's lemniscate; at the centre dx/dt = A w and dy/dt = A w, so |v| = sqrt(2) A w
    w = v / (math.sqrt(2.0) * a)
    dx = a * w * math.cos(w * t)
    dy = a * w * math.cos(2.0 * w * t)
    ddx = -a * w * w * math.sin(w * t)
    ddy = -2.0 * a * w * w * math.sin(2.0 * w * t)
    speed = math.sqrt(dx * dx + dy * dy)
    x = cx + a * math.sin(w * t)
    y = cy + 0.5 * a * math.sin(2.0 * w * t)
    return x, y, math.atan2(dy, dx), speed, (dx * ddy - dy * ddx) / (speed * speed)


@njit(cache=True)
def tracking_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """One sample of the Kanayama law (see the module notes); the mode is always 0."""
    xr, yr, thr, vr, wr = reference_pose(params, obs[O_T])
    x, y, th = obs[O_X], obs[O_Y], obs[O_THETA]
    c, s = math.cos(th), math.sin(th)
    ex = c * (xr - x) + s * (yr - y)
    ey = -s * (xr - x) + c * (yr - y)
    eth = wrap_angle(thr - th)
    v = vr * math.cos(eth) + params[P.k_x] * ex
    w = wr + vr * (params[P.k_y] * ey + params[P.k_theta] * math.sin(eth))
    v = min(max(v, -params[P.v_max]), params[P.v_max])
    w = min(max(w, -params[P.omega_max]), params[P.omega_max])
    return v, w, 0


#: The tracking law's declaration (registered with the built-ins).
TRACKING = Law(
    "tracking",
    TrackingConfig,
    "track a time-parameterised reference: line, circle, figure eight (Kanayama)",
    tracking_step,
)

"""Cruise control: hold a commanded speed and heading (section 4.1).

The speed is passed straight through (on the dynamic model the wheel loops of eq 4.2 follow
it through ``M^-1``, eqs 4.5-4.8); the heading loop is the proportional law of eq 4.10,

    omega = g wrap(heading - theta),

with the heading error wrapped to (-pi, pi] so that the robot always turns the short way.
With the inner loop ``H(s)`` in front of the integrator the heading plant is ``H(s)/s``
(eq 4.9); on the kinematic model ``H = 1`` and the heading error decays as ``exp(-g t)``.
The goal is not used, except that with ``stop_radius > 0`` the robot stops once it is that
close to it.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..law import declare, index_of, param
from .cartesian import saturate

__all__ = ["CruiseConfig", "cruise_command"]


@declare
class CruiseConfig:
    """Commanded speed and heading, and the heading gain."""

    speed: float = param(
        0.1,
        unit="m/s",
        doc="Commanded forward speed; negative drives backwards (which a robot with "
        "single-channel encoders cannot do). Clipped to v_max",
    )
    heading: float = param(0.0, unit="rad", doc="Commanded heading, measured from the x axis")
    k_theta: float = param(
        1.0,
        unit="1/s",
        gt=0,
        doc="Heading gain g of eq 4.10 (thesis figures: 0.5, 1, 2). Too low and the robot "
        "drifts long on a wrong heading; with the inner loop in the heading plant, a high gain "
        "loses phase margin and overshoots (section 4.1.4)",
    )
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")
    stop_radius: float = param(
        0.0,
        unit="m",
        ge=0,
        doc="Distance to the goal inside which the command is zero; zero (the default) "
        "cruises for ever",
    )


P = index_of(CruiseConfig)


@njit(cache=True)
def cruise_command(
    params: NDArray[np.float64], x: float, y: float, theta: float, gx: float, gy: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)``: the commanded speed and the heading loop of eq 4.10."""
    if params[P.stop_radius] > 0.0:
        ex, ey = gx - x, gy - y
        if ex * ex + ey * ey <= params[P.stop_radius] * params[P.stop_radius]:
            return 0.0, 0.0
    omega = params[P.k_theta] * wrap_angle(params[P.heading] - theta)
    return saturate(params[P.speed], params[P.v_max]), saturate(omega, params[P.omega_max])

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
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..params import LimitsMixin, ParameterError, check_positive
from .cartesian import saturate

__all__ = ["CRUISE_KIND", "CruiseConfig", "cruise_command"]

CRUISE_KIND = 6


@dataclass(frozen=True)
class CruiseConfig(LimitsMixin):
    """Commanded speed and heading, and the heading gain.

    Attributes
    ----------
    speed : float
        Commanded forward speed [m/s], finite; negative drives backwards (which a robot with
        single-channel encoders cannot do). Clipped to ``v_max``.
    heading : float
        Commanded heading [rad], finite, measured from the x axis.
    k_theta : float
        Heading gain ``g`` of eq 4.10 [1/s], > 0 (thesis figures: 0.5, 1, 2). Too low and the
        robot drifts long on a wrong heading; with the inner loop in the heading plant, a high
        gain loses phase margin and overshoots (section 4.1.4).
    v_max : float
        Speed limit [m/s], > 0; ``inf`` (the default) means no limit.
    omega_max : float
        Turn-rate limit [rad/s], > 0; ``inf`` means no limit.
    stop_radius : float
        Distance to the goal [m] inside which the command is zero, >= 0; zero (the default)
        cruises for ever.
    """

    speed: float = 0.1
    heading: float = 0.0
    k_theta: float = 1.0
    v_max: float = math.inf
    omega_max: float = math.inf
    stop_radius: float = 0.0

    def __post_init__(self) -> None:
        for name in ("speed", "heading"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ParameterError(f"{name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ParameterError(f"{name} must be finite, got {value!r}")
        check_positive(self, "k_theta")
        self.check_limits()

    def pack(self) -> NDArray[np.float64]:
        """Parameters in the order :func:`cruise_command` reads them."""
        return np.array(
            [
                self.speed,
                self.heading,
                self.k_theta,
                self.v_max,
                self.omega_max,
                self.stop_radius,
            ]
        )


@njit(cache=True)
def cruise_command(
    params: NDArray[np.float64], x: float, y: float, theta: float, gx: float, gy: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)``: the commanded speed and the heading loop of eq 4.10."""
    if params[5] > 0.0:
        ex, ey = gx - x, gy - y
        if ex * ex + ey * ey <= params[5] * params[5]:
            return 0.0, 0.0
    omega = params[2] * wrap_angle(params[1] - theta)
    return saturate(params[0], params[3]), saturate(omega, params[4])

"""Cartesian stabilisation: drive to a point, heading free (thesis section 4.3).

With ``d`` the distance to the goal (eq 4.20), ``beta`` the pointing angle (4.21) and
``e_theta = wrap(beta - theta)`` (4.22, wrapped to (-pi, pi] where the listings do not wrap):

    v     = k_s d cos(e_theta)    (4.23, 4.26)
    omega = k_theta e_theta       (4.27)

Near the goal ``beta`` is undefined; inside ``singular_radius`` the law becomes
``v = k_s d, omega = 0`` (4.28, 4.29). Inside ``stop_radius`` the robot stops. The linearised
error dynamics (4.32) are stable for ``k_theta > k_s > 0`` (4.33).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..params import LimitsMixin, check_positive

__all__ = ["CARTESIAN_KIND", "CartesianConfig", "cartesian_command"]

CARTESIAN_KIND = 1


@dataclass(frozen=True)
class CartesianConfig(LimitsMixin):
    """Gains and limits of the cartesian (go-to-point) law.

    Attributes
    ----------
    k_s : float
        Distance gain [1/s], > 0: ``v = k_s d cos(e_theta)``.
    k_theta : float
        Heading gain [1/s], > 0. Below ``k_s`` the linearisation (eq 4.32) is unstable: the
        robot circles instead of turning onto the goal (a warning names eq 4.33).
    v_max : float
        Speed limit [m/s], > 0; ``inf`` (the default) means no limit.
    omega_max : float
        Turn-rate limit [rad/s], > 0; ``inf`` means no limit.
    stop_radius : float
        Distance to the goal [m] inside which the command is zero, >= 0 (firmware: 0.04).
    singular_radius : float
        Distance [m] inside which the pointing angle is ignored (eqs 4.28-4.29), >= 0.
    """

    k_s: float = 0.4
    k_theta: float = 0.5
    v_max: float = math.inf
    omega_max: float = math.inf
    stop_radius: float = 0.0
    singular_radius: float = 1e-3

    def __post_init__(self) -> None:
        check_positive(self, "k_s", "k_theta")
        self.check_limits()
        if self.k_theta <= self.k_s:
            warnings.warn(
                f"cartesian gains k_theta={self.k_theta} <= k_s={self.k_s}: outside the "
                "stability region k_theta > k_s > 0 of eq 4.33",
                RuntimeWarning,
                stacklevel=3,
            )

    def pack(self) -> NDArray[np.float64]:
        """Parameters in the order :func:`cartesian_command` reads them."""
        return np.array(
            [
                self.k_s,
                self.k_theta,
                self.v_max,
                self.omega_max,
                self.stop_radius,
                self.singular_radius,
            ]
        )


@njit(cache=True)
def saturate(value: float, limit: float) -> float:  # pragma: no cover - compiled
    """Clamp ``value`` to ``[-limit, limit]`` (``limit`` may be ``inf``)."""
    if value > limit:
        return limit
    if value < -limit:
        return -limit
    return value


@njit(cache=True)
def cartesian_command(
    params: NDArray[np.float64], x: float, y: float, theta: float, gx: float, gy: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)`` of the cartesian law for pose ``(x, y, theta)``, goal ``(gx, gy)``."""
    k_s, k_theta = params[0], params[1]
    ex, ey = gx - x, gy - y
    d = math.sqrt(ex * ex + ey * ey)
    if d <= params[4]:
        return 0.0, 0.0
    if d <= params[5]:
        return saturate(k_s * d, params[2]), 0.0
    e_theta = wrap_angle(math.atan2(ey, ex) - theta)
    v = k_s * d * math.cos(e_theta)
    omega = k_theta * e_theta
    return saturate(v, params[2]), saturate(omega, params[3])

"""Cartesian stabilisation: drive to a point, heading free (thesis section 4.3).

With ``d`` the distance to the goal (eq 4.20), ``beta`` the pointing angle (4.21) and
``e_theta = wrap(beta - theta)`` (4.22, wrapped to (-pi, pi]; listing A.4 does not wrap, and
``wrap_heading_error: false`` reproduces it):

    v     = k_s d cos(e_theta)    (4.23, 4.26)
    omega = k_theta e_theta       (4.27)

Near the goal ``beta`` is undefined; inside ``singular_radius`` the thesis's law becomes
``v = k_s d, omega = 0`` (4.28, 4.29), which drives the robot out of the radius again so that
it circles the goal at about that distance with its heading turning for ever. Ours stops
there instead (``v = omega = 0``), as it does inside ``stop_radius``: the robot comes to rest
at most ``singular_radius`` from the goal. The linearised
error dynamics (4.32) are stable for ``k_theta > k_s > 0`` (4.33).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..law import declare, index_of, param

__all__ = ["C", "CartesianConfig", "cartesian_command", "saturate"]


@declare
class CartesianConfig:
    """Gains and limits of the cartesian (go-to-point) law."""

    k_s: float = param(0.4, unit="1/s", gt=0, doc="Distance gain: v = k_s d cos(e_theta)")
    k_theta: float = param(
        0.5,
        unit="1/s",
        gt=0,
        doc="Heading gain; below k_s the linearisation (eq 4.32) is unstable and the robot "
        "circles instead of turning onto the goal (a warning names eq 4.33)",
    )
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")
    stop_radius: float = param(
        0.0,
        unit="m",
        ge=0,
        doc="Distance to the goal inside which the command is zero (firmware: 0.04)",
    )
    singular_radius: float = param(
        1e-3,
        unit="m",
        ge=0,
        doc="Distance inside which the pointing angle is meaningless and the robot stops "
        "(eqs 4.28-4.29 drive on at v = k_s d, which circles the goal)",
    )
    wrap_heading_error: bool = param(
        True,
        kind="bool",
        doc="Wrap e_theta = beta - theta to (-pi, pi]. Off, the error is taken as it comes "
        "(listing A.4): once the heading has turned past the pointing angle by more than pi "
        "the robot turns the long way and, at k_s >= 0.5, stalls on a line short of the goal. "
        "Packed last, after the six numbers the C twin reads; the C law always wraps",
    )

    def check(self) -> None:
        """Warn outside the stability region of eq 4.33."""
        if self.k_theta <= self.k_s:
            warnings.warn(
                f"cartesian gains k_theta={self.k_theta} <= k_s={self.k_s}: outside the "
                "stability region k_theta > k_s > 0 of eq 4.33",
                RuntimeWarning,
                stacklevel=4,
            )


#: Offsets of the cartesian parameters in a packed array (shared by the laws that reuse
#: :func:`cartesian_command` on a prefix of their own parameters).
C = index_of(CartesianConfig)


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
    params: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    gx: float,
    gy: float,
    wrap: bool = True,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)`` of the cartesian law for pose ``(x, y, theta)``, goal ``(gx, gy)``.

    Only the first six parameters are read (the prefix other laws share); ``wrap`` says
    whether the heading error is wrapped to (-pi, pi] (the cartesian step passes its
    ``wrap_heading_error``).
    """
    k_s, k_theta = params[C.k_s], params[C.k_theta]
    ex, ey = gx - x, gy - y
    d = math.sqrt(ex * ex + ey * ey)
    if d <= params[C.stop_radius]:
        return 0.0, 0.0
    if d <= params[C.singular_radius]:
        # eqs 4.28-4.29 drive on at v = k_s d with omega = 0, which carries the robot out of
        # the radius again: it then circles the goal for ever. It stops here instead.
        return 0.0, 0.0
    e_theta = math.atan2(ey, ex) - theta
    if wrap:
        e_theta = wrap_angle(e_theta)
    v = k_s * d * math.cos(e_theta)
    omega = k_theta * e_theta
    return saturate(v, params[C.v_max]), saturate(omega, params[C.omega_max])

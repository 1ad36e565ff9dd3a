"""Posture stabilisation by a running reference: reach a point with a given heading (section 4.4).

With ``d`` the distance to the goal, ``beta`` the pointing angle, ``theta_ref`` the goal
heading, ``alpha = beta - theta`` and ``alpha_d = beta - theta_ref`` (eqs 4.34-4.37), the
running reference is the goal rotated about the robot by ``alpha_d``:

    x_t = x + d cos(2 beta - theta_ref),  y_t = y + d sin(2 beta - theta_ref)   (4.38, 4.39)

and the cartesian law is applied to it (4.40-4.44):

    e_theta = wrap(2 beta - theta_ref - theta) = wrap(alpha + alpha_d)
    v       = k_s d cos(e_theta)
    omega   = k_theta e_theta

Two slips of the thesis are corrected here: eq 4.34 writes ``(x_ref - x)^2`` twice where the
distance is meant, and the posture sketch puts ``cos`` where ``sin`` belongs in ``y_t``.

Linearised about the goal the errors obey ``d' = -k_s d`` and

    alpha_d' = k_s alpha,   alpha' = -k_theta alpha_d + (k_s - k_theta) alpha     (4.52)

whose characteristic polynomial is ``(s + k_s)(s^2 - (k_s - k_theta) s + k_s k_theta)``: stable
for ``k_theta > k_s > 0`` (4.53). The thesis calls the roots real; they are complex whenever
``(k_theta - k_s)^2 < 4 k_s k_theta``, which does not change the condition.

Beyond the thesis: the ray ahead of the goal (``alpha_d = alpha = pi``) is invariant under the
law, and on it ``d' = +k_s d``: a robot placed in front of the goal, facing away from it, drives
off for ever (a saddle of the angle dynamics). With ``allow_reverse`` the controller drives
backwards whenever the robot is in front of the goal (``|alpha_d| > pi/2``, with hysteresis):
the same law written for the robot turned by pi, which leaves ``e_theta`` unchanged and flips
the sign of ``v``. Inside ``singular_radius`` the pointing angle is meaningless and the law of
eqs 4.45-4.46 takes over, with the speed projected on the heading so that it never drives away:
``v = k_s d cos(beta - theta)``, ``omega = k_theta wrap(theta_ref - theta)``.

A goal without a heading (``has_theta = 0``) makes ``alpha_d = 0``: the law is then the
cartesian one. The last float of the state is the mode code (:data:`POSTURE_MODES`).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..law import declare, index_of, param
from .cartesian import saturate

__all__ = ["POSTURE_MODES", "PostureConfig", "posture_command"]


#: Mode codes written to the last float of the controller state.
POSTURE_MODES = ("forward", "reverse", "final-turn", "stopped")

#: Hysteresis [rad] on the forward / reverse choice: a direction is kept until ``|alpha_d|``
#: measured in its own frame exceeds ``pi/2`` by this much.
REVERSE_HYSTERESIS = math.pi / 6.0


@declare
class PostureConfig:
    """Gains and limits of the running-reference posture law."""

    k_s: float = param(
        0.4,
        unit="1/s",
        gt=0,
        doc="Distance gain: v = k_s d cos(e_theta); the distance decays at this rate near the goal",
    )
    k_theta: float = param(
        1.0,
        unit="1/s",
        gt=0,
        doc="Heading gain. At or below k_s the angle dynamics of eq 4.52 are unstable (a "
        "warning names eq 4.53): the pointing and approach errors grow instead of dying out. "
        "Just above k_s they are barely damped (damping ratio (k_theta - k_s) / (2 sqrt(k_s "
        "k_theta)): 0.58 at k_theta = 3 k_s)",
    )
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")
    stop_radius: float = param(
        0.0,
        unit="m",
        ge=0,
        doc="Distance to the goal inside which the command is zero. Any value above zero "
        "leaves the final heading where it is on arrival",
    )
    singular_radius: float = param(
        1e-3,
        unit="m",
        ge=0,
        doc="Distance inside which the pointing angle is ignored and the robot turns onto the "
        "goal heading (eqs 4.45-4.46). Too large and the final turn starts far from the goal; "
        "zero and the pointing angle of a robot sitting on the goal is arbitrary",
    )
    allow_reverse: bool = param(
        True,
        kind="bool",
        doc="Drive backwards when the robot is in front of the goal. Without it (the thesis's "
        "law) a robot on the ray ahead of the goal and facing away from it is driven away for "
        "ever (see the module notes), and one that starts near that ray makes a long detour "
        "first",
    )

    def check(self) -> None:
        """Warn outside the stability region of eq 4.53."""
        if self.k_theta <= self.k_s:
            warnings.warn(
                f"posture gains k_theta={self.k_theta} <= k_s={self.k_s}: outside the "
                "stability region k_theta > k_s > 0 of eq 4.53",
                RuntimeWarning,
                stacklevel=4,
            )


P = index_of(PostureConfig)


@njit(cache=True)
def posture_command(
    params: NDArray[np.float64],
    state: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)`` of the posture law; ``state[0]`` keeps the driving direction.

    ``state[0]`` is 0 before the first decision, +1 forwards, -1 backwards.
    """
    k_s, k_theta = params[P.k_s], params[P.k_theta]
    mode_slot = state.shape[0] - 1
    ex, ey = goal[0] - x, goal[1] - y
    d = math.sqrt(ex * ex + ey * ey)
    has_theta = goal[3] != 0.0
    if d < params[P.stop_radius]:
        state[mode_slot] = 3.0
        return 0.0, 0.0
    beta = math.atan2(ey, ex)
    if d <= params[P.singular_radius]:
        state[mode_slot] = 2.0
        v = k_s * d * math.cos(beta - theta)
        omega = k_theta * wrap_angle(goal[2] - theta) if has_theta else 0.0
        return saturate(v, params[P.v_max]), saturate(omega, params[P.omega_max])
    theta_ref = goal[2] if has_theta else beta
    alpha_d = wrap_angle(beta - theta_ref)
    direction = state[0]
    if params[P.allow_reverse] == 0.0:
        direction = 1.0
    elif direction == 0.0:
        direction = 1.0 if abs(alpha_d) <= 0.5 * math.pi else -1.0
    elif direction > 0.0 and abs(alpha_d) > 0.5 * math.pi + REVERSE_HYSTERESIS:
        direction = -1.0
    elif direction < 0.0 and abs(alpha_d) < 0.5 * math.pi - REVERSE_HYSTERESIS:
        direction = 1.0
    state[0] = direction
    state[mode_slot] = 0.0 if direction > 0.0 else 1.0
    # Turning the robot and the goal heading by pi leaves 2 beta - theta_ref - theta unchanged.
    e_theta = wrap_angle(2.0 * beta - theta_ref - theta)
    v = direction * k_s * d * math.cos(e_theta)
    omega = k_theta * e_theta
    return saturate(v, params[P.v_max]), saturate(omega, params[P.omega_max])

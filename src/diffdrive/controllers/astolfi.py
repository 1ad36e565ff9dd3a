"""Posture stabilisation in polar coordinates, after Astolfi (the thesis's reference [2]).

In the goal's frame the robot's position is described by the distance ``rho``, the angle
``alpha`` between its heading and the line to the goal, and ``beta``, the angle that line makes
with the goal heading (sign chosen so that the goal heading is reached when ``alpha`` and
``beta`` vanish):

    rho   = |goal - position|
    alpha = wrap(atan2(gy - y, gx - x) - theta)
    beta  = wrap(theta_goal - atan2(gy - y, gx - x))

The law ``v = k_rho rho``, ``omega = k_alpha alpha + k_beta beta`` gives the closed loop

    rho' = -k_rho rho cos(alpha)
    alpha' = k_rho sin(alpha) - k_alpha alpha - k_beta beta
    beta'  = -k_rho sin(alpha)

whose linearisation has the characteristic polynomial
``(s + k_rho)(s^2 + (k_alpha - k_rho) s - k_rho k_beta)``: exponentially stable exactly when
``k_rho > 0``, ``k_beta < 0`` and ``k_alpha - k_rho > 0``. These are checked when the
configuration is built. The stronger condition ``k_alpha + 5/3 k_beta - 2/pi k_rho > 0``
keeps ``alpha`` inside the half-plane it starts in, so the robot never has to change its
driving direction on the way; gains that miss it are allowed, with a warning.

The robot drives backwards when the goal is behind it (``alpha`` outside ``(-pi/2, pi/2]``):
the law is applied to the robot turned by pi (``alpha -> alpha - pi``, ``beta -> beta + pi``,
both wrapped) and ``v`` changes sign. The direction chosen at the first call is kept in the
state until ``|alpha|`` in that direction's frame passes ``pi/2`` by a hysteresis margin.
For a goal without a heading, ``beta`` is taken as zero. Inside ``singular_radius`` the polar
angles are meaningless and the robot turns onto the goal heading with
``omega = (k_alpha - k_rho) wrap(theta_goal - theta)``, its speed projected on its heading.
The last float of the state is the mode code (:data:`ASTOLFI_MODES`).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..law import declare, index_of, param
from ..params import ParameterError
from .cartesian import saturate

__all__ = ["ASTOLFI_MODES", "AstolfiConfig", "astolfi_command"]


#: Mode codes written to the last float of the controller state.
ASTOLFI_MODES = ("forward", "reverse", "final-turn", "stopped")

#: Hysteresis [rad] on the forward / reverse choice.
DIRECTION_HYSTERESIS = math.pi / 6.0


@declare
class AstolfiConfig:
    """Gains and limits of the polar-coordinates posture law."""

    k_rho: float = param(
        0.5, unit="1/s", gt=0, doc="Distance gain: v = k_rho rho, the rate the distance decays"
    )
    k_alpha: float = param(
        1.5,
        unit="1/s",
        doc="Pointing gain; must exceed k_rho, or the linearised closed loop is unstable and "
        "construction fails",
    )
    k_beta: float = param(
        -0.5,
        unit="1/s",
        lt=0,
        doc="Approach-angle gain (a positive value turns the robot away from the goal heading; "
        "construction fails). Too negative a value against k_alpha breaks the strong-stability "
        "condition and the robot may reverse its direction on the way",
    )
    v_max: float = param(
        math.inf,
        unit="m/s",
        gt=0,
        inf=True,
        doc="Speed limit. Saturation is outside the stability analysis: with a tight limit the "
        "path is longer but still converges",
    )
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")
    stop_radius: float = param(
        0.0,
        unit="m",
        ge=0,
        doc="Distance to the goal inside which the command is zero; above zero it leaves "
        "whatever heading error remains on arrival",
    )
    singular_radius: float = param(
        1e-4,
        unit="m",
        ge=0,
        doc="Distance inside which the polar angles are ignored and the robot turns onto the "
        "goal heading",
    )

    def check(self) -> None:
        """Refuse gains outside the stability conditions; warn off the strong ones."""
        k_rho, k_alpha, k_beta = self.k_rho, self.k_alpha, self.k_beta
        if not k_alpha - k_rho > 0:
            raise ParameterError(
                f"astolfi needs k_alpha - k_rho > 0 for stability, got k_alpha={k_alpha}, "
                f"k_rho={k_rho}",
                field="k_alpha",
            )
        if not k_alpha + 5.0 / 3.0 * k_beta - 2.0 / math.pi * k_rho > 0:
            warnings.warn(
                f"astolfi gains k_rho={k_rho}, k_alpha={k_alpha}, k_beta={k_beta} miss the "
                "strong-stability condition k_alpha + 5/3 k_beta - 2/pi k_rho > 0: the robot "
                "may change its driving direction on the way",
                RuntimeWarning,
                stacklevel=4,
            )


P = index_of(AstolfiConfig)


@njit(cache=True)
def astolfi_command(
    params: NDArray[np.float64],
    state: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)`` of the polar law; ``state[0]`` keeps the driving direction.

    ``state[0]`` is 0 before the first decision, +1 forwards, -1 backwards.
    """
    k_rho, k_alpha, k_beta = params[P.k_rho], params[P.k_alpha], params[P.k_beta]
    mode_slot = state.shape[0] - 1
    ex, ey = goal[0] - x, goal[1] - y
    rho = math.sqrt(ex * ex + ey * ey)
    has_theta = goal[3] != 0.0
    if rho < params[P.stop_radius]:
        state[mode_slot] = 3.0
        return 0.0, 0.0
    pointing = math.atan2(ey, ex)
    if rho <= params[P.singular_radius]:
        state[mode_slot] = 2.0
        v = k_rho * rho * math.cos(pointing - theta)
        omega = (k_alpha - k_rho) * wrap_angle(goal[2] - theta) if has_theta else 0.0
        return saturate(v, params[P.v_max]), saturate(omega, params[P.omega_max])
    alpha = wrap_angle(pointing - theta)
    beta = wrap_angle(goal[2] - pointing) if has_theta else 0.0
    direction = state[0]
    half = 0.5 * math.pi
    if direction == 0.0:
        direction = 1.0 if -half < alpha <= half else -1.0
    elif direction > 0.0 and abs(alpha) > half + DIRECTION_HYSTERESIS:
        direction = -1.0
    elif direction < 0.0 and abs(alpha) < half - DIRECTION_HYSTERESIS:
        direction = 1.0
    state[0] = direction
    state[mode_slot] = 0.0 if direction > 0.0 else 1.0
    if direction < 0.0:
        alpha = wrap_angle(alpha - math.pi)
        if has_theta:
            beta = wrap_angle(beta + math.pi)
    v = direction * k_rho * rho
    omega = k_alpha * alpha + k_beta * beta
    return saturate(v, params[P.v_max]), saturate(omega, params[P.omega_max])

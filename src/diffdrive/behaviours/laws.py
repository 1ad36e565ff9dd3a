"""The memoryless behaviours of thesis chapter 5: go to goal, avoid, and their blend.

Go to goal (eqs 5.1-5.2)
    The cartesian law of section 4.3 (:func:`diffdrive.controllers.cartesian.cartesian_command`):
    ``v = k_s d cos(e_theta)``, ``omega = k_theta e_theta``. It ignores the range readings.

Avoid (eqs 5.3-5.7)
    With ``(x_o, y_o)`` the nearest obstacle point seen and ``d_o`` its distance (5.4), the
    avoid heading points from the obstacle to the robot, ``beta_ao = atan2(y - y_o, x - x_o)``
    (5.3: the opposite of the pointing angle to the obstacle), ``e_ao = wrap(beta_ao - theta)``
    (5.5) and

        v = k_o d_o cos(e_ao)^+        (5.6, projected on the heading)
        omega = k_theta_o e_ao          (5.7)

    The listings write the same turn as a negative gain on the unwrapped pointing error,
    ``omega = -k (atan2(y_o - y, x_o - x) - theta)``: the same sense of turn, but a rate that
    vanishes when the robot faces the obstacle head-on, where ours is largest. They also drive
    at ``k_o d_o`` whatever the heading; ours waits until it points away (``cos^+``).
    With nothing in sight the robot stops: avoiding is all this behaviour does.

Blending (eqs 5.8-5.10)
    ``sigma(d_o) = 1 - exp(-gamma d_o)`` weighs the two laws (the thesis calls it an
    exponential decay; as a function of ``d_o`` it rises from 0 at the obstacle towards 1):

        v     = k_s sigma d_goal - k_o (1 - sigma) d_o
        omega = sigma k_theta e_theta + (1 - sigma) k_theta_o e_ao

    With nothing in sight ``sigma = 1``. Listing A.7 squares ``d_o`` in ``v`` where eq 5.9
    takes the distance; we follow the equation. The thesis works in centimetres, so its
    ``gamma`` is per centimetre: the text's 0.5 is 50 /m here and listing A.7's 0.2 is 20 /m.

None of the three has modes: the mode code stays 0.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..controllers.cartesian import CartesianConfig, cartesian_command
from ..law import declare, fixed, index_of, param, require_prefix
from .common import (
    AvoidLimits,
    away_error,
    finish_command,
    nearest_obstacle,
)

__all__ = [
    "AVOID_KIND",
    "BLENDING_KIND",
    "GO_TO_GOAL_KIND",
    "AvoidConfig",
    "BlendingConfig",
    "GoToGoalConfig",
    "GoalBlockConfig",
    "avoid_command",
    "blending_command",
    "blending_sigma",
    "go_to_goal_command",
]

GO_TO_GOAL_KIND = 20
AVOID_KIND = 21
BLENDING_KIND = 23


def blending_sigma(d_o: float | NDArray[np.float64], gamma: float) -> NDArray[np.float64]:
    """The blending function ``sigma(d_o) = 1 - exp(-gamma d_o)`` (eq 5.8).

    Examples
    --------
    >>> float(blending_sigma(0.0, 20.0)), round(float(blending_sigma(0.05, 20.0)), 4)
    (0.0, 0.6321)
    """
    return np.asarray(1.0 - np.exp(-gamma * np.asarray(d_o, dtype=float)))


_OPEN = "open: the behaviour applies the shared limits after"


@declare
class GoalBlockConfig(AvoidLimits):
    """The shared block, then the go-to-goal law's: the cartesian law's packing, limits open.

    The behaviours that go to the goal hand the six floats from :data:`GOAL_LAW` on to
    :func:`~diffdrive.controllers.cartesian.cartesian_command` (C: ``goal_law``, a
    ``ddc_cartesian_config_t``); only the two gains are parameters.
    """

    k_s: float = param(0.3, unit="1/s", gt=0, doc="Go-to-goal distance gain")
    k_theta: float = param(
        1.0,
        unit="1/s",
        gt=0,
        doc="Go-to-goal heading gain; below k_s the robot circles the goal (eq 4.33)",
    )
    goal_v_max: float = fixed(
        math.inf, unit="m/s", doc=f"The go-to-goal law's speed limit, {_OPEN}"
    )
    goal_omega_max: float = fixed(
        math.inf, unit="rad/s", doc=f"The go-to-goal law's turn-rate limit, {_OPEN}"
    )
    goal_stop_radius: float = fixed(0.0, unit="m", doc=f"The go-to-goal law's stop radius, {_OPEN}")
    goal_singular_radius: float = fixed(
        1e-3, unit="m", doc="The go-to-goal law's singular radius (the cartesian default)"
    )


#: Offsets of the go-to-goal block's parameters.
G = index_of(GoalBlockConfig)
#: Offset of the packed cartesian law inside a behaviour's parameters.
GOAL_LAW = G.k_s
require_prefix(
    GoalBlockConfig,
    CartesianConfig,
    at=GOAL_LAW,
    names=(
        "k_s",
        "k_theta",
        "goal_v_max",
        "goal_omega_max",
        "goal_stop_radius",
        "goal_singular_radius",
    ),
)


@declare
class GoToGoalConfig(GoalBlockConfig):
    """Go to goal: the cartesian law (eqs 5.1-5.2, 4.20-4.29), blind to obstacles."""

    guard_distance: float = fixed(0.0, unit="m", doc="Blind to obstacles: no guard")
    guard_gain: float = fixed(1.0, unit="1/s", doc="Unused (no guard)")


@declare
class AvoidConfig(AvoidLimits):
    """Avoid: drive away from the nearest obstacle point seen (eqs 5.3-5.7)."""

    k_o: float = param(
        0.5, unit="1/s", ge=0, doc="Speed gain: v = k_o d_o cos(e_ao)^+ once pointing away"
    )
    k_theta_o: float = param(
        1.0, unit="1/s", gt=0, doc="Turn gain on the heading error to the avoid heading"
    )


A = index_of(AvoidConfig)


@declare
class BlendingConfig(GoalBlockConfig):
    """Blending: go to goal and avoid weighed by ``sigma(d_o)`` (eqs 5.8-5.10)."""

    guard_distance: float = param(
        0.075,
        unit="m",
        ge=0,
        doc="Distance from the centre below which no obstacle point seen may be approached "
        "(0 turns the guard off; see diffdrive.behaviours.common). On by default: the blend "
        "alone lets the goal term drive the robot into clutter",
    )
    k_o: float = param(
        0.1, unit="1/s", ge=0, doc="Gain of the backing-off speed -k_o (1 - sigma) d_o"
    )
    k_theta_o: float = param(3.0, unit="1/s", gt=0, doc="Turn gain of the avoid term")
    gamma: float = param(
        10.0,
        unit="1/m",
        gt=0,
        doc="Rate of the blending function. Large values let the goal term dominate until "
        "the robot is almost on the obstacle (it then cuts corners and may touch); small ones "
        "make it shy of obstacles far away. The thesis's 0.5 /cm is 50 /m; listing A.7 uses "
        "0.2 /cm = 20 /m, which suits its point robot; the default (10 /m, with k_theta_o = 3) "
        "keeps the default footprint off the thesis's wall",
    )


B = index_of(BlendingConfig)


@njit(cache=True)
def go_to_goal_command(
    params: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
    obs: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """The cartesian law towards ``goal`` with the shared limits."""
    v, omega = cartesian_command(params[GOAL_LAW:], x, y, theta, goal[0], goal[1])
    d_goal = math.hypot(goal[0] - x, goal[1] - y)
    return finish_command(params, obs, x, y, theta, v, omega, d_goal)


@njit(cache=True)
def avoid_command(
    params: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
    obs: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Eqs 5.3-5.7: turn away from the nearest obstacle point and drive off."""
    d_o, xo, yo = nearest_obstacle(obs, x, y, theta)
    d_goal = math.hypot(goal[0] - x, goal[1] - y)
    if not d_o < math.inf:
        return finish_command(params, obs, x, y, theta, 0.0, 0.0, d_goal)
    k_o, k_theta_o = params[A.k_o], params[A.k_theta_o]
    e = away_error(x, y, theta, xo, yo)
    v = k_o * d_o * max(0.0, math.cos(e))
    return finish_command(params, obs, x, y, theta, v, k_theta_o * e, d_goal)


@njit(cache=True)
def blending_command(
    params: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
    obs: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Eqs 5.8-5.10: the blend of go to goal and avoid."""
    k_s, k_theta = params[B.k_s], params[B.k_theta]
    k_o, k_theta_o, gamma = params[B.k_o], params[B.k_theta_o], params[B.gamma]
    ex, ey = goal[0] - x, goal[1] - y
    d_goal = math.hypot(ex, ey)
    e_goal = (
        0.0 if d_goal <= params[B.goal_singular_radius] else wrap_angle(math.atan2(ey, ex) - theta)
    )
    d_o, xo, yo = nearest_obstacle(obs, x, y, theta)
    if d_o < math.inf:
        sigma = 1.0 - math.exp(-gamma * d_o)
        e_ao = away_error(x, y, theta, xo, yo)
    else:
        sigma, e_ao, d_o = 1.0, 0.0, 0.0
    v = k_s * sigma * d_goal - k_o * (1.0 - sigma) * d_o
    omega = sigma * k_theta * e_goal + (1.0 - sigma) * k_theta_o * e_ao
    return finish_command(params, obs, x, y, theta, v, omega, d_goal)

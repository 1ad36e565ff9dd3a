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
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..controllers.cartesian import cartesian_command
from ..params import LimitsMixin, check_nonnegative, check_positive
from .common import (
    P_FIRST,
    away_error,
    check_guard,
    finish_command,
    nearest_obstacle,
    pack_common,
)

__all__ = [
    "AVOID_KIND",
    "BLENDING_KIND",
    "GO_TO_GOAL_KIND",
    "AvoidConfig",
    "BlendingConfig",
    "GoToGoalConfig",
    "avoid_command",
    "blending_command",
    "blending_sigma",
    "go_to_goal_command",
    "goal_block",
]

GO_TO_GOAL_KIND = 20
AVOID_KIND = 21
BLENDING_KIND = 23

#: Floats of the go-to-goal block (the cartesian law's own packing, limits left open).
GOAL_BLOCK = 6


def goal_block(k_s: float, k_theta: float) -> list[float]:
    """The cartesian law's packed gains with open limits (its limits are applied after)."""
    return [k_s, k_theta, math.inf, math.inf, 0.0, 1e-3]


def blending_sigma(d_o: float | NDArray[np.float64], gamma: float) -> NDArray[np.float64]:
    """The blending function ``sigma(d_o) = 1 - exp(-gamma d_o)`` (eq 5.8).

    Examples
    --------
    >>> float(blending_sigma(0.0, 20.0)), round(float(blending_sigma(0.05, 20.0)), 4)
    (0.0, 0.6321)
    """
    return np.asarray(1.0 - np.exp(-gamma * np.asarray(d_o, dtype=float)))


@dataclass(frozen=True)
class GoToGoalConfig(LimitsMixin):
    """Go to goal: the cartesian law (eqs 5.1-5.2, 4.20-4.29), blind to obstacles.

    Attributes
    ----------
    k_s : float
        Distance gain [1/s], > 0.
    k_theta : float
        Heading gain [1/s], > 0; below ``k_s`` the robot circles the goal (eq 4.33).
    v_max : float
        Speed limit [m/s], > 0 (default 0.15; ``inf`` for none).
    omega_max : float
        Turn-rate limit [rad/s], > 0; ``inf`` means no limit.
    stop_radius : float
        Distance to the goal [m] inside which the command is zero, >= 0.
    """

    k_s: float = 0.3
    k_theta: float = 1.0
    v_max: float = 0.15
    omega_max: float = math.inf
    stop_radius: float = 0.0

    def __post_init__(self) -> None:
        check_positive(self, "k_s", "k_theta")
        self.check_limits()

    def pack(self) -> NDArray[np.float64]:
        """Shared parameters, then the cartesian block."""
        return np.array(pack_common(self) + goal_block(self.k_s, self.k_theta))


@dataclass(frozen=True)
class AvoidConfig(LimitsMixin):
    """Avoid: drive away from the nearest obstacle point seen (eqs 5.3-5.7).

    Attributes
    ----------
    k_o : float
        Speed gain [1/s], >= 0: ``v = k_o d_o`` once pointing away.
    k_theta_o : float
        Turn gain [1/s], > 0, on the heading error to the avoid heading.
    guard_distance : float
        Distance [m] from the centre below which no obstacle point may be approached, >= 0
        (0 turns the guard off). Smaller than the footprint radius and the guard cannot
        prevent a touch.
    guard_gain : float
        Rate [1/s] at which an obstacle point may be approached beyond ``guard_distance``.
    v_max, omega_max, stop_radius : float
        The common limits (``stop_radius`` is measured to the goal).
    """

    k_o: float = 0.5
    k_theta_o: float = 1.0
    guard_distance: float = 0.075
    guard_gain: float = 1.0
    v_max: float = 0.15
    omega_max: float = math.inf
    stop_radius: float = 0.0

    def __post_init__(self) -> None:
        check_nonnegative(self, "k_o")
        check_positive(self, "k_theta_o")
        check_guard(self)
        self.check_limits()

    def pack(self) -> NDArray[np.float64]:
        """Shared parameters, then ``k_o, k_theta_o``."""
        return np.array([*pack_common(self), self.k_o, self.k_theta_o])


@dataclass(frozen=True)
class BlendingConfig(LimitsMixin):
    """Blending: go to goal and avoid weighed by ``sigma(d_o)`` (eqs 5.8-5.10).

    Attributes
    ----------
    k_s, k_theta : float
        The go-to-goal gains [1/s], > 0.
    k_o : float
        Gain [1/s] of the backing-off speed ``-k_o (1 - sigma) d_o``, >= 0.
    k_theta_o : float
        Turn gain [1/s] of the avoid term, > 0.
    gamma : float
        Rate [1/m] of the blending function, > 0. Large values let the goal term dominate
        until the robot is almost on the obstacle (it then cuts corners and may touch);
        small ones make it shy of obstacles far away. The thesis's 0.5 /cm is 50 /m;
        listing A.7 uses 0.2 /cm = 20 /m, which suits its point robot; the default (10 /m,
        with ``k_theta_o = 3``) keeps the default footprint off the thesis's wall.
    guard_distance : float
        Distance [m] from the centre below which no obstacle point seen may be approached,
        >= 0 (0 turns the guard off; see :mod:`diffdrive.behaviours.common`). On by default:
        the blend alone lets the goal term drive the robot into clutter.
    guard_gain : float
        Rate [1/s] at which an obstacle point may be approached beyond ``guard_distance``.
    v_max, omega_max, stop_radius : float
        The common limits.
    """

    k_s: float = 0.3
    k_theta: float = 1.0
    k_o: float = 0.1
    k_theta_o: float = 3.0
    gamma: float = 10.0
    v_max: float = 0.15
    omega_max: float = math.inf
    stop_radius: float = 0.0
    guard_distance: float = 0.075
    guard_gain: float = 1.0

    def __post_init__(self) -> None:
        check_positive(self, "k_s", "k_theta", "k_theta_o", "gamma")
        check_nonnegative(self, "k_o")
        check_guard(self)
        self.check_limits()

    def pack(self) -> NDArray[np.float64]:
        """Shared parameters, the cartesian block, then ``k_o, k_theta_o, gamma``."""
        return np.array(
            pack_common(self)
            + goal_block(self.k_s, self.k_theta)
            + [self.k_o, self.k_theta_o, self.gamma]
        )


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
    v, omega = cartesian_command(params[P_FIRST:], x, y, theta, goal[0], goal[1])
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
    k_o, k_theta_o = params[P_FIRST], params[P_FIRST + 1]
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
    g = params[P_FIRST:]
    k_s, k_theta = g[0], g[1]
    k_o, k_theta_o, gamma = g[GOAL_BLOCK], g[GOAL_BLOCK + 1], g[GOAL_BLOCK + 2]
    ex, ey = goal[0] - x, goal[1] - y
    d_goal = math.hypot(ex, ey)
    e_goal = 0.0 if d_goal <= g[5] else wrap_angle(math.atan2(ey, ex) - theta)
    d_o, xo, yo = nearest_obstacle(obs, x, y, theta)
    if d_o < math.inf:
        sigma = 1.0 - math.exp(-gamma * d_o)
        e_ao = away_error(x, y, theta, xo, yo)
    else:
        sigma, e_ao, d_o = 1.0, 0.0, 0.0
    v = k_s * sigma * d_goal - k_o * (1.0 - sigma) * d_o
    omega = sigma * k_theta * e_goal + (1.0 - sigma) * k_theta_o * e_ao
    return finish_command(params, obs, x, y, theta, v, omega, d_goal)

"""Switching control (thesis section 5.1): go to goal, or avoid when an obstacle is near.

The law in each mode is that of :mod:`diffdrive.behaviours.laws` (go to goal: eqs 5.1-5.2;
avoid: eqs 5.3-5.7). The switch has a hysteresis band ``d_avoid <= d_o <= d_clear`` in which
the robot keeps its mode, so that a robot on the threshold does not chatter between the two.
Listing A.6 names two thresholds (10 and 12 cm) but tests the first one before the second, so
its switch has no band; ``d_clear = d_avoid`` reproduces that.

States (:data:`SWITCHING_MODES`, the mode code is the index)::

    go_to_goal (0)   the cartesian law towards the goal
    avoid      (1)   turn away from the nearest obstacle point and back off

Transitions, checked once per control sample in this order::

    from        to          when
    go_to_goal  avoid       d_o < d_avoid
    avoid       go_to_goal  d_o > d_clear (or nothing in sight)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..controllers.cartesian import cartesian_command
from ..params import LimitsMixin, ParameterError, check_nonnegative, check_positive
from .common import (
    P_FIRST,
    away_error,
    check_guard,
    check_hold_band,
    finish_command,
    held_away_error,
    nearest_obstacle,
    pack_common,
)
from .laws import GOAL_BLOCK, goal_block

__all__ = ["SWITCHING_KIND", "SWITCHING_MODES", "SwitchingConfig", "switching_command"]

SWITCHING_KIND = 22
SWITCHING_MODES = ("go_to_goal", "avoid")
GO, AVOID = 0.0, 1.0


@dataclass(frozen=True)
class SwitchingConfig(LimitsMixin):
    """Switching between go to goal and avoid, with a hysteresis band.

    Attributes
    ----------
    k_s, k_theta : float
        Go-to-goal gains [1/s], > 0.
    k_o : float
        Avoid speed gain [1/s], >= 0 (``v = k_o d_o`` once pointing away).
    k_theta_o : float
        Avoid turn gain [1/s], > 0.
    d_avoid : float
        Switch to avoid below this obstacle distance [m] (from the centre), > 0. It must leave
        room to turn: at or below the footprint radius the robot touches before it switches.
    d_clear : float
        Switch back to go to goal above this distance [m], >= ``d_avoid``. Equal values make
        a switch without hysteresis (as listing A.6), which chatters along an obstacle.
    hold_band : float
        Held-turn band [rad], in ``[0, pi/2)``: while the obstacle point is within this of
        dead ahead the avoid turn keeps the sense chosen on entry (towards the goal's side).
        0 turns the rule off (eq 5.7 alone), and then the turn flips sign from sample to
        sample when a single forward sensor puts the point dead ahead; a band narrower than
        the jitter of the point's bearing (sensor noise, heading noise) still lets it flip.
        Wider bands make the robot turn the long way round, through up to ``pi +
        hold_band``, when the point lies just off the other side of dead ahead.
    guard_distance, guard_gain : float
        The approach guard (see :mod:`diffdrive.behaviours.common`); ``guard_distance = 0``
        turns it off, as the thesis has none.
    v_max, omega_max, stop_radius : float
        The common limits.
    """

    k_s: float = 0.3
    k_theta: float = 1.0
    k_o: float = 0.5
    k_theta_o: float = 1.0
    d_avoid: float = 0.12
    d_clear: float = 0.15
    hold_band: float = 0.35
    guard_distance: float = 0.075
    guard_gain: float = 1.0
    v_max: float = 0.15
    omega_max: float = math.inf
    stop_radius: float = 0.0

    def __post_init__(self) -> None:
        check_positive(self, "k_s", "k_theta", "k_theta_o", "d_avoid", "d_clear")
        check_nonnegative(self, "k_o")
        check_guard(self)
        check_hold_band(self)
        self.check_limits()
        if self.d_clear < self.d_avoid:
            raise ParameterError(
                f"d_clear ({self.d_clear} m) must be at least d_avoid ({self.d_avoid} m)"
            )

    def pack(self) -> NDArray[np.float64]:
        """Shared parameters, cartesian block, ``k_o, k_theta_o, d_avoid, d_clear, hold_band``."""
        return np.array(
            pack_common(self)
            + goal_block(self.k_s, self.k_theta)
            + [self.k_o, self.k_theta_o, self.d_avoid, self.d_clear, self.hold_band]
        )


@njit(cache=True)
def switching_command(
    params: NDArray[np.float64],
    state: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
    obs: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """One sample of the switching machine: mode in ``state[-1]``, held turn in ``state[0]``."""
    mode_slot = state.shape[0] - 1
    g = params[P_FIRST:]
    k_o, k_theta_o = g[GOAL_BLOCK], g[GOAL_BLOCK + 1]
    d_avoid, d_clear = g[GOAL_BLOCK + 2], g[GOAL_BLOCK + 3]
    hold_band = g[GOAL_BLOCK + 4]
    d_o, xo, yo = nearest_obstacle(obs, x, y, theta)
    mode = state[mode_slot]
    if mode == GO and d_o < d_avoid:
        mode = AVOID
    elif mode == AVOID and d_o > d_clear:
        mode = GO
    state[mode_slot] = mode
    d_goal = math.hypot(goal[0] - x, goal[1] - y)
    if mode == AVOID:
        e = away_error(x, y, theta, xo, yo)
        side = wrap_angle(math.atan2(goal[1] - y, goal[0] - x) - theta)
        e, state[0] = held_away_error(e, state[0], 1.0 if side >= 0.0 else -1.0, hold_band)
        v = k_o * d_o * max(0.0, math.cos(e))
        return finish_command(params, obs, x, y, theta, v, k_theta_o * e, d_goal)
    state[0] = 0.0
    v, omega = cartesian_command(g, x, y, theta, goal[0], goal[1])
    return finish_command(params, obs, x, y, theta, v, omega, d_goal)

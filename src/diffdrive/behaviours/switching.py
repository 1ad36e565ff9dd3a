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

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..controllers.cartesian import cartesian_command
from ..law import declare, index_of, offsets, param
from ..params import ParameterError
from .common import (
    away_error,
    finish_command,
    held_away_error,
    hold_band_param,
    nearest_obstacle,
)
from .laws import GOAL_LAW, GoalBlockConfig

__all__ = [
    "SWITCHING_KIND",
    "SWITCHING_MODES",
    "SWITCHING_STATE",
    "SwitchingConfig",
    "switching_command",
]

SWITCHING_KIND = 22
SWITCHING_MODES = ("go_to_goal", "avoid")
#: The state floats: the held sense of the avoid turn (+1, -1, 0 for none), then the mode
#: (``ddc_switching_t``'s ``turn`` and ``mode``).
SWITCHING_STATE = ("turn", "mode")
_M = offsets(SWITCHING_MODES)
GO, AVOID = float(_M.go_to_goal), float(_M.avoid)
S = offsets(SWITCHING_STATE)


@declare
class SwitchingConfig(GoalBlockConfig):
    """Switching between go to goal and avoid, with a hysteresis band."""

    k_o: float = param(
        0.5, unit="1/s", ge=0, doc="Avoid speed gain (v = k_o d_o once pointing away)"
    )
    k_theta_o: float = param(1.0, unit="1/s", gt=0, doc="Avoid turn gain")
    d_avoid: float = param(
        0.12,
        unit="m",
        gt=0,
        doc="Switch to avoid below this obstacle distance (from the centre). It must leave "
        "room to turn: at or below the footprint radius the robot touches before it switches",
    )
    d_clear: float = param(
        0.15,
        unit="m",
        gt=0,
        doc="Switch back to go to goal above this distance, >= d_avoid. Equal values make a "
        "switch without hysteresis (as listing A.6), which chatters along an obstacle",
    )
    hold_band: float = hold_band_param(
        "Held-turn band: while the obstacle point is within this of dead ahead the avoid turn "
        "keeps the sense chosen on entry (towards the goal's side). A band narrower than the "
        "jitter of the point's bearing (sensor noise, heading noise) still lets the turn "
        "flip; wider bands make the robot turn the long way round, through up to pi + "
        "hold_band, when the point lies just off the other side of dead ahead"
    )

    def check(self) -> None:
        """``d_clear >= d_avoid``."""
        if self.d_clear < self.d_avoid:
            raise ParameterError(
                f"d_clear ({self.d_clear} m) must be at least d_avoid ({self.d_avoid} m)",
                field="d_clear",
            )


P = index_of(SwitchingConfig)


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
    """One sample of the switching machine (state :data:`SWITCHING_STATE`, by name)."""
    k_o, k_theta_o = params[P.k_o], params[P.k_theta_o]
    d_avoid, d_clear = params[P.d_avoid], params[P.d_clear]
    hold_band = params[P.hold_band]
    d_o, xo, yo = nearest_obstacle(obs, x, y, theta)
    mode = state[S.mode]
    if mode == GO and d_o < d_avoid:
        mode = AVOID
    elif mode == AVOID and d_o > d_clear:
        mode = GO
    state[S.mode] = mode
    d_goal = math.hypot(goal[0] - x, goal[1] - y)
    if mode == AVOID:
        e = away_error(x, y, theta, xo, yo)
        side = wrap_angle(math.atan2(goal[1] - y, goal[0] - x) - theta)
        e, state[S.turn] = held_away_error(
            e, state[S.turn], 1.0 if side >= 0.0 else -1.0, hold_band
        )
        v = k_o * d_o * max(0.0, math.cos(e))
        return finish_command(params, obs, x, y, theta, v, k_theta_o * e, d_goal)
    state[S.turn] = 0.0
    v, omega = cartesian_command(params[GOAL_LAW:], x, y, theta, goal[0], goal[1])
    return finish_command(params, obs, x, y, theta, v, omega, d_goal)

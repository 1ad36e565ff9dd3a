"""Boundary following (thesis section 5.3) and Bug2, one state machine with two leave rules.

Laws, with ``(x_o, y_o)`` the nearest obstacle point seen, ``d_o`` its distance and
``beta_ao`` the avoid heading (eq 5.3):

go_to_goal
    The cartesian law (eqs 5.1-5.2).
follow
    Drive along the boundary, ``beta = beta_ao + s (pi/2 + delta)`` with ``s = +1``
    counter-clockwise (eq 5.11: the obstacle on the robot's left) or ``-1`` clockwise (5.12).
    Beyond the thesis, ``delta = clip(k_d (d_o - d_ref), -pi/3, pi/3)`` steers back towards
    the middle of the band ``d_ref = (d_avoid + d_follow) / 2``: without it a robot moving
    exactly perpendicular to the nearest point drifts off a convex boundary. Speed
    ``v = k_o d_o cos(e)^+`` (eq 5.6 projected on the heading), turn ``omega = k_theta_o e``.
avoid
    Eqs 5.3-5.7: turn away and back off, when closer than ``d_avoid``. Beyond the thesis,
    while the away-heading error is within ``hold_band`` of ``+-pi`` (the obstacle point
    about dead ahead) the turn keeps one sense (:mod:`diffdrive.behaviours.common`):
    clockwise for ``s = +1`` and counter-clockwise for ``s = -1``, the way that puts the
    boundary on the side that following it keeps (``s = 0``, never chosen, counts as
    ``-1``).

The direction ``s`` is chosen once, when the robot leaves go_to_goal, and kept until it
returns to it (the thesis's fix for a robot that runs up and down a wall). ``auto`` takes
the side whose follow heading is closer to the goal's bearing; listing A.8 instead chooses
by the sign of the goal's absolute bearing at every step, with the avoid bearing pointing
towards the obstacle: in the Fig 5.9 world that is the other side, clockwise into the pocket,
where ``auto`` goes counter-clockwise under it (``thesis/fig5.9`` fixes ``cw`` to take the
listing's route, ``thesis/fig5.9-ccw`` keeps ``auto``). ``d_tau`` is the distance to the
goal when the robot left go_to_goal.

States (:data:`BOUNDARY_MODES`, the mode code is the index)::

    go_to_goal (0), follow (1), avoid (2)

Transitions, checked once per control sample in this order ("blocked": the goal lies beyond
the nearest obstacle point, ``cos(goal bearing - obstacle bearing) > 0``; "clear": not
blocked)::

    from        to          when
    go_to_goal  avoid       d_o < d_avoid                      (records d_tau, chooses s)
    go_to_goal  follow      d_o <= d_follow and blocked        (records d_tau, chooses s)
    follow      go_to_goal  nothing in sight, or d_goal < d_tau - progress and clear
                            (bug2 also: within mline_tolerance of the start-goal line)
    follow      avoid       d_o < d_avoid
    avoid       go_to_goal  nothing in sight
    avoid       follow      d_o > d_ref

Bug2 (beyond the thesis) differs only in the leave rule: it leaves the boundary where it
meets the line from its start to the goal again, closer to the goal than where it hit. Its
start is the first pose it is fed after a reset.

The state floats: ``[0]`` the direction ``s`` (0 before the first choice), ``[1]`` ``d_tau``,
``[2]`` 1 once the start is recorded (bug2), ``[3], [4]`` the start, ``[5]`` the held turn of
avoid (+1, -1; 0 outside the band and outside avoid), ``[-1]`` the mode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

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

__all__ = [
    "BOUNDARY_KIND",
    "BOUNDARY_MODES",
    "BUG2_KIND",
    "BoundaryFollowingConfig",
    "Bug2Config",
    "boundary_command",
]

BOUNDARY_KIND = 24
BUG2_KIND = 26
BOUNDARY_MODES = ("go_to_goal", "follow", "avoid")
GO, FOLLOW, AVOID = 0.0, 1.0, 2.0
_DIRECTIONS = {"auto": 0.0, "ccw": 1.0, "cw": 2.0}
_DELTA_MAX = math.pi / 3.0


@dataclass(frozen=True)
class BoundaryFollowingConfig(LimitsMixin):
    """Boundary following with guard distances, a fixed direction and the d_tau rule.

    Attributes
    ----------
    k_s, k_theta : float
        Go-to-goal gains [1/s], > 0.
    k_o : float
        Speed gain [1/s] along the boundary and when avoiding, > 0 (``v = k_o d_o``).
    k_theta_o : float
        Turn gain [1/s] in follow and avoid, > 0. Too small and the robot cannot turn with
        the boundary at corners.
    d_avoid : float
        Inner guard [m]: closer than this the robot avoids, > 0. Must exceed the footprint
        radius.
    d_follow : float
        Outer guard [m]: inside it an obstacle that blocks the goal starts boundary following,
        > ``d_avoid``.
    k_d : float
        Distance-keeping gain [rad/m], >= 0 (0 is the thesis's pure perpendicular heading).
    direction : {"auto", "ccw", "cw"}
        How the robot goes round: chosen at entry, or always one way.
    progress : float
        How much closer [m] than ``d_tau`` the robot must be to leave, >= 0.
    hold_band : float
        Held-turn band of avoid [rad], in ``[0, pi/2)``: while the obstacle point is within
        this of dead ahead the avoid turn keeps the sense that goes round the boundary the
        chosen way. 0 turns the rule off (eq 5.7 alone), and then the turn flips sign from
        sample to sample when a single forward sensor puts the point dead ahead; a band
        narrower than the jitter of the point's bearing still lets it flip. Wider bands make
        the robot turn the long way round, through up to ``pi + hold_band``, when the point
        lies just off the other side of dead ahead.
    guard_distance, guard_gain : float
        The approach guard (:mod:`diffdrive.behaviours.common`); 0 turns it off.
    v_max, omega_max, stop_radius : float
        The common limits.
    """

    k_s: float = 0.3
    k_theta: float = 1.0
    k_o: float = 0.5
    k_theta_o: float = 3.0
    d_avoid: float = 0.09
    d_follow: float = 0.15
    k_d: float = 10.0
    direction: Literal["auto", "ccw", "cw"] = "auto"
    progress: float = 0.01
    hold_band: float = 0.35
    guard_distance: float = 0.07
    guard_gain: float = 1.0
    v_max: float = 0.15
    omega_max: float = math.inf
    stop_radius: float = 0.0

    def __post_init__(self) -> None:
        check_positive(self, "k_s", "k_theta", "k_o", "k_theta_o", "d_avoid", "d_follow")
        check_nonnegative(self, "k_d", "progress")
        check_guard(self)
        check_hold_band(self)
        self.check_limits()
        if self.d_follow <= self.d_avoid:
            raise ParameterError(
                f"d_follow ({self.d_follow} m) must be larger than d_avoid ({self.d_avoid} m)"
            )
        if self.direction not in _DIRECTIONS:
            raise ParameterError(
                f"direction must be one of {', '.join(_DIRECTIONS)}, got {self.direction!r}"
            )

    def mline_tolerance_value(self) -> float:
        """0: boundary following has no start-goal line."""
        return 0.0

    def pack(self) -> NDArray[np.float64]:
        """Shared parameters, the cartesian block, then the boundary parameters."""
        return np.array(
            pack_common(self)
            + goal_block(self.k_s, self.k_theta)
            + [
                self.k_o,
                self.k_theta_o,
                self.d_avoid,
                self.d_follow,
                self.k_d,
                _DIRECTIONS[self.direction],
                self.progress,
                self.mline_tolerance_value(),
                self.hold_band,
            ]
        )


@dataclass(frozen=True)
class Bug2Config(BoundaryFollowingConfig):
    """Bug2: boundary following that leaves on the start-goal line (the m-line).

    Attributes
    ----------
    mline_tolerance : float
        How near [m] the line the robot must be to leave the boundary, > 0. Smaller than
        the distance the robot moves in one control sample and it may step over the line.
    """

    mline_tolerance: float = 0.02

    def __post_init__(self) -> None:
        super().__post_init__()
        check_positive(self, "mline_tolerance")

    def mline_tolerance_value(self) -> float:
        """The m-line tolerance [m]."""
        return self.mline_tolerance


@njit(cache=True)
def _blocked(
    x: float, y: float, gx: float, gy: float, xo: float, yo: float
) -> bool:  # pragma: no cover - compiled
    """Whether the goal lies beyond the obstacle point ``(xo, yo)`` seen from ``(x, y)``."""
    return math.cos(math.atan2(gy - y, gx - x) - math.atan2(yo - y, xo - x)) > 0.0


@njit(cache=True)
def boundary_command(
    params: NDArray[np.float64],
    state: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
    obs: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """One sample of the boundary-following (or, with an m-line tolerance, Bug2) machine."""
    ms = state.shape[0] - 1
    g = params[P_FIRST:]
    b = GOAL_BLOCK
    k_o, k_theta_o, d_avoid, d_follow = g[b], g[b + 1], g[b + 2], g[b + 3]
    k_d, direction, progress, mline = g[b + 4], g[b + 5], g[b + 6], g[b + 7]
    hold_band = g[b + 8]
    gx, gy = goal[0], goal[1]
    if mline > 0.0 and state[2] == 0.0:
        state[2] = 1.0
        state[3] = x
        state[4] = y
    d_goal = math.hypot(gx - x, gy - y)
    d_o, xo, yo = nearest_obstacle(obs, x, y, theta)
    seen = d_o < math.inf
    d_ref = 0.5 * (d_avoid + d_follow)
    mode = state[ms]
    new = mode
    if mode == GO:
        if seen and d_o < d_avoid:
            new = AVOID
        elif seen and d_o <= d_follow and _blocked(x, y, gx, gy, xo, yo):
            new = FOLLOW
        if new != GO:  # a boundary episode starts: d_tau and the direction
            state[1] = d_goal
            if direction == 1.0:
                state[0] = 1.0
            elif direction == 2.0:
                state[0] = -1.0
            else:
                bearing = math.atan2(gy - y, gx - x)
                bao = math.atan2(y - yo, x - xo)
                ccw = abs(wrap_angle(bao + 0.5 * math.pi - bearing))
                cw = abs(wrap_angle(bao - 0.5 * math.pi - bearing))
                state[0] = 1.0 if ccw <= cw else -1.0
    elif mode == FOLLOW:
        if not seen:
            new = GO
        elif d_goal < state[1] - progress and not _blocked(x, y, gx, gy, xo, yo):
            on_line = True
            if mline > 0.0:
                sx, sy = state[3], state[4]
                lx, ly = gx - sx, gy - sy
                length = math.hypot(lx, ly)
                if length > 0.0:
                    on_line = abs(lx * (y - sy) - ly * (x - sx)) / length <= mline
            if on_line:
                new = GO
        if new == FOLLOW and d_o < d_avoid:
            new = AVOID
    elif mode == AVOID:
        if not seen:
            new = GO
        elif d_o > d_ref:
            new = FOLLOW
    state[ms] = new
    if new != AVOID:
        state[5] = 0.0
    if new == GO:
        v, omega = cartesian_command(g, x, y, theta, gx, gy)
        return finish_command(params, obs, x, y, theta, v, omega, d_goal)
    bao = math.atan2(y - yo, x - xo)
    if new == AVOID:
        e = away_error(x, y, theta, xo, yo)
        e, state[5] = held_away_error(e, state[5], -1.0 if state[0] > 0.0 else 1.0, hold_band)
    else:
        delta = min(max(k_d * (d_o - d_ref), -_DELTA_MAX), _DELTA_MAX)
        e = wrap_angle(bao + state[0] * (0.5 * math.pi + delta) - theta)
    v = k_o * d_o * max(0.0, math.cos(e))
    return finish_command(params, obs, x, y, theta, v, k_theta_o * e, d_goal)

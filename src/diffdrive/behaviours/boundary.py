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

The state floats (:data:`BOUNDARY_STATE`, read by name): ``direction`` the direction ``s``
(0 before the first choice), ``d_tau``, ``has_start`` 1 once the start is recorded (bug2),
``start_x, start_y`` the start, ``turn`` the held turn of avoid (+1, -1; 0 outside the band
and outside avoid), and ``mode`` (the fields of ``ddc_boundary_t``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..controllers.cartesian import cartesian_command
from ..law import declare, fixed, index_of, offsets, param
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
    "BOUNDARY_KIND",
    "BOUNDARY_MODES",
    "BOUNDARY_STATE",
    "BUG2_KIND",
    "DIRECTIONS",
    "BoundaryFollowingConfig",
    "Bug2Config",
    "boundary_command",
]

BOUNDARY_KIND = 24
BUG2_KIND = 26
BOUNDARY_MODES = ("go_to_goal", "follow", "avoid")
BOUNDARY_STATE = ("direction", "d_tau", "has_start", "start_x", "start_y", "turn", "mode")
_M = offsets(BOUNDARY_MODES)
GO, FOLLOW, AVOID = float(_M.go_to_goal), float(_M.follow), float(_M.avoid)
S = offsets(BOUNDARY_STATE)
#: ``direction``'s choices, packed as their index (``DDC_BOUNDARY_AUTO``, ``_CCW``, ``_CW``).
DIRECTIONS = ("auto", "ccw", "cw")
_CCW, _CW = float(DIRECTIONS.index("ccw")), float(DIRECTIONS.index("cw"))
_DELTA_MAX = math.pi / 3.0


@declare
class BoundaryFollowingConfig(GoalBlockConfig):
    """Boundary following with guard distances, a fixed direction and the d_tau rule."""

    guard_distance: float = param(
        0.07,
        unit="m",
        ge=0,
        doc="The approach guard's distance (see diffdrive.behaviours.common); 0 turns it off",
    )
    k_o: float = param(
        0.5, unit="1/s", gt=0, doc="Speed gain along the boundary and when avoiding (v = k_o d_o)"
    )
    k_theta_o: float = param(
        3.0,
        unit="1/s",
        gt=0,
        doc="Turn gain in follow and avoid. Too small and the robot cannot turn with the "
        "boundary at corners",
    )
    d_avoid: float = param(
        0.09,
        unit="m",
        gt=0,
        doc="Inner guard: closer than this the robot avoids. Must exceed the footprint radius",
    )
    d_follow: float = param(
        0.15,
        unit="m",
        gt=0,
        doc="Outer guard: inside it an obstacle that blocks the goal starts boundary "
        "following, > d_avoid",
    )
    k_d: float = param(
        10.0,
        unit="rad/m",
        ge=0,
        doc="Distance-keeping gain (0 is the thesis's pure perpendicular heading)",
    )
    direction: str = param(
        "auto",
        kind="choice",
        choices=DIRECTIONS,
        doc="How the robot goes round: chosen at entry, or always one way",
    )
    progress: float = param(
        0.01, unit="m", ge=0, doc="How much closer than d_tau the robot must be to leave"
    )
    mline_tolerance: float = fixed(0.0, unit="m", doc="Boundary following has no m-line")
    hold_band: float = hold_band_param(
        "Held-turn band of avoid: while the obstacle point is within this of dead ahead the "
        "avoid turn keeps the sense that goes round the boundary the chosen way. A band "
        "narrower than the jitter of the point's bearing still lets the turn flip; wider "
        "bands make the robot turn the long way round, through up to pi + hold_band, when "
        "the point lies just off the other side of dead ahead"
    )

    def check(self) -> None:
        """``d_follow > d_avoid``."""
        if self.d_follow <= self.d_avoid:
            raise ParameterError(
                f"d_follow ({self.d_follow} m) must be larger than d_avoid ({self.d_avoid} m)",
                field="d_follow",
            )


@declare
class Bug2Config(BoundaryFollowingConfig):
    """Bug2: boundary following that leaves on the start-goal line (the m-line)."""

    mline_tolerance: float = param(
        0.02,
        unit="m",
        gt=0,
        doc="How near the line the robot must be to leave the boundary. Smaller than the "
        "distance the robot moves in one control sample and it may step over the line",
    )


P = index_of(BoundaryFollowingConfig)
if index_of(Bug2Config) != P:  # one machine reads both
    raise TypeError("Bug2Config must pack as BoundaryFollowingConfig does")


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
    k_o, k_theta_o = params[P.k_o], params[P.k_theta_o]
    d_avoid, d_follow = params[P.d_avoid], params[P.d_follow]
    k_d, direction = params[P.k_d], params[P.direction]
    progress, mline = params[P.progress], params[P.mline_tolerance]
    hold_band = params[P.hold_band]
    gx, gy = goal[0], goal[1]
    if mline > 0.0 and state[S.has_start] == 0.0:
        state[S.has_start] = 1.0
        state[S.start_x] = x
        state[S.start_y] = y
    d_goal = math.hypot(gx - x, gy - y)
    d_o, xo, yo = nearest_obstacle(obs, x, y, theta)
    seen = d_o < math.inf
    d_ref = 0.5 * (d_avoid + d_follow)
    mode = state[S.mode]
    new = mode
    if mode == GO:
        if seen and d_o < d_avoid:
            new = AVOID
        elif seen and d_o <= d_follow and _blocked(x, y, gx, gy, xo, yo):
            new = FOLLOW
        if new != GO:  # a boundary episode starts: d_tau and the direction
            state[S.d_tau] = d_goal
            if direction == _CCW:
                state[S.direction] = 1.0
            elif direction == _CW:
                state[S.direction] = -1.0
            else:
                bearing = math.atan2(gy - y, gx - x)
                bao = math.atan2(y - yo, x - xo)
                ccw = abs(wrap_angle(bao + 0.5 * math.pi - bearing))
                cw = abs(wrap_angle(bao - 0.5 * math.pi - bearing))
                state[S.direction] = 1.0 if ccw <= cw else -1.0
    elif mode == FOLLOW:
        if not seen:
            new = GO
        elif d_goal < state[S.d_tau] - progress and not _blocked(x, y, gx, gy, xo, yo):
            on_line = True
            if mline > 0.0:
                sx, sy = state[S.start_x], state[S.start_y]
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
    state[S.mode] = new
    if new != AVOID:
        state[S.turn] = 0.0
    if new == GO:
        v, omega = cartesian_command(params[GOAL_LAW:], x, y, theta, gx, gy)
        return finish_command(params, obs, x, y, theta, v, omega, d_goal)
    bao = math.atan2(y - yo, x - xo)
    if new == AVOID:
        e = away_error(x, y, theta, xo, yo)
        entry = -1.0 if state[S.direction] > 0.0 else 1.0
        e, state[S.turn] = held_away_error(e, state[S.turn], entry, hold_band)
    else:
        delta = min(max(k_d * (d_o - d_ref), -_DELTA_MAX), _DELTA_MAX)
        e = wrap_angle(bao + state[S.direction] * (0.5 * math.pi + delta) - theta)
    v = k_o * d_o * max(0.0, math.cos(e))
    return finish_command(params, obs, x, y, theta, v, k_theta_o * e, d_goal)

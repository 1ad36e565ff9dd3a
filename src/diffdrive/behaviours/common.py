"""What the obstacle-avoidance behaviours share: the obstacle estimate, the guard and limits.

Every behaviour's config derives from :class:`AvoidLimits`, the shared block declared once:
the limits ``v_max``, ``omega_max``, ``stop_radius`` and the guard's ``guard_distance`` and
``guard_gain``, packed first (their offsets ``P_*`` below come from the declaration, the C
twins' ``ddc_avoid_limits_t``); a behaviour's own parameters follow from :data:`P_FIRST`.

Obstacle estimate
    Each reading becomes a world point as the firmware computes it (``x_o = x + d cos(theta +
    a)`` plus the mount offset, :func:`diffdrive.observation.reading_point`) from the pose the
    controller is fed. A "too close" reading is put at the sensor itself (range 0): the sensor
    can only say that something is nearer than its minimum range, and the behaviours take the
    worst case. Readings without an echo are skipped. ``d_o`` is the distance from the
    robot's centre to the nearest such point (eq 5.4).

Guard (beyond the thesis)
    With ``guard_distance > 0`` the forward speed is limited, for every obstacle point seen,
    so that the robot approaches that point no faster than ``guard_gain (d - guard_distance)``
    (and not at all inside ``guard_distance``). For a point at bearing ``a`` from the heading
    the approach speed is ``v cos(a)``, so the limit is on ``v`` only where ``cos(a) > 0``
    (points ahead; behind for a reversing robot). Under the kinematic model the distance to
    the nearest point seen then cannot fall below ``guard_distance`` by more than one control
    step's travel: a guarantee of clearance as long as the sensors see the obstacle that
    matters (the ideal ``nearest`` sensor always does).

Period guard (beyond the thesis)
    The approach rule above bounds the approach to each point seen, but a command holds for a
    whole control period ``T`` and other obstacles are not seen: with the nearest-point
    sensor only the nearest one is, so a robot backing away from it, or sliding past it,
    between two obstacles closes on the other one unseen. In the 1,000-world benchmark every
    collision of ``blending`` and ``vfh`` came that way: wedged between two obstacles inside
    the guard distance, the nearest point flipping from one to the other at each sample,
    each flip a period's travel towards the one not seen, until one last full-speed period
    sideways to the point seen touched the other. :func:`guard_period` closes that, for every
    behaviour, after :func:`finish_command`:

    * Nothing is nearer than ``d_o`` (exactly so for the ``nearest`` sensor), and a command
      held for ``T`` moves the centre at most ``|v| T`` in any direction, so ``|v| T <= d_o -
      r`` keeps the centre at least ``r = guard_distance - v_max T`` from every obstacle,
      seen or not: the guard distance less one period's travel at full speed, the margin
      the approach rule already allows itself. The rule binds only inside the guard
      distance (above it ``d_o - r >= v_max T``). The footprint never touches as long as
      ``guard_distance > footprint radius + v_max T`` (0.075 > 0.0595 + 0.15 m/s x 0.1 s for
      the default robot even at the firmware's 100 ms period); at or inside ``r`` the robot
      only turns. With ``v_max = inf`` the rule is off.
    * The turn: inside the guard distance, while driving, ``omega`` is limited so that the
      heading does not swing the direction of travel towards the nearest point within the
      period (its bearing from the direction of travel stays at least ``pi/2``): turning on
      the spot is always safe for a disc, driving on an arc into the obstacle is not.

    With range beams (a ring) ``d_o`` is the nearest point the beams hit; an obstacle between
    beams can be nearer, so the guarantee holds only as far as the beams see it.

Held turn (beyond the thesis)
    Facing the obstacle point head-on, the away-heading error ``e_ao`` (eq 5.5) is ``+-pi``,
    and its sign, hence the sense of the avoid turn ``k_theta_o e_ao``, flips with the least
    noise in the reading or the heading. With one forward-looking sensor the point seen is
    always dead ahead, so the turn chatters from sample to sample and the robot hardly turns
    at all. :func:`held_away_error` keeps the sense of the turn fixed while ``|e_ao| >
    pi - hold_band``: the behaviour picks it when the error enters that band (each behaviour
    says how) and turns that way, at the rate of ``|e_ao|``, until the error leaves the
    band. ``hold_band < pi/2`` keeps the rule to headings where the avoid speed ``k_o d_o
    cos(e_ao)^+`` is zero, so it changes which way the robot turns on the spot and nothing
    else; ``hold_band = 0`` turns the rule off.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..law import declare, index_of, param
from ..observation import (
    FLAG_NONE,
    FLAG_TOO_CLOSE,
    N_READINGS_AT,
    READING_FIELDS,
    READINGS_AT,
    reading_point,
)

__all__ = [
    "LIMITS",
    "P_FIRST",
    "P_GUARD",
    "P_GUARD_GAIN",
    "P_OMEGA_MAX",
    "P_STOP",
    "P_V_MAX",
    "AvoidLimits",
    "away_error",
    "finish_command",
    "guard_period",
    "guard_speed",
    "held_away_error",
    "hold_band_param",
    "nearest_obstacle",
    "obstacle_point",
]

_HALF_PI = 0.5 * math.pi


@declare
class AvoidLimits:
    """The block every behaviour's parameters start with: the limits and the approach guard."""

    v_max: float = param(0.15, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")
    stop_radius: float = param(
        0.0, unit="m", ge=0, doc="Distance to the goal inside which the command is zero"
    )
    guard_distance: float = param(
        0.075,
        unit="m",
        ge=0,
        doc="Distance from the centre below which no obstacle point seen may be approached "
        "(see diffdrive.behaviours.common; 0 turns the guard off). Smaller than the "
        "footprint radius and the guard cannot prevent a touch",
    )
    guard_gain: float = param(
        1.0,
        unit="1/s",
        gt=0,
        doc="Rate at which an obstacle point may be approached beyond guard_distance",
    )


#: Offsets of the shared block (``ddc_avoid_limits_t`` in C).
LIMITS = index_of(AvoidLimits)
P_V_MAX, P_OMEGA_MAX, P_STOP = LIMITS.v_max, LIMITS.omega_max, LIMITS.stop_radius
P_GUARD, P_GUARD_GAIN = LIMITS.guard_distance, LIMITS.guard_gain
#: Offset of a behaviour's first own parameter.
P_FIRST = len(LIMITS)


def hold_band_param(doc: str) -> float:
    """The held-turn band (module notes) of a behaviour that avoids: ``[0, pi/2)`` [rad]."""
    return param(
        0.35,
        unit="rad",
        ge=0,
        lt=_HALF_PI,
        doc=doc + "; 0 turns the rule off (eq 5.7 alone)",
    )


@njit(cache=True)
def obstacle_point(
    obs: NDArray[np.float64], i: int, x: float, y: float, theta: float
) -> tuple[float, float, bool]:  # pragma: no cover - compiled
    """World point of reading ``i`` and whether there is one (see the module notes)."""
    base = READINGS_AT + READING_FIELDS * i
    flag = obs[base + 4]
    if flag == FLAG_NONE or not obs[base] < math.inf:
        return 0.0, 0.0, False
    if flag == FLAG_TOO_CLOSE:
        c, s = math.cos(theta), math.sin(theta)
        mx, my = obs[base + 2], obs[base + 3]
        return x + c * mx - s * my, y + s * mx + c * my, True
    px, py = reading_point(obs, i, x, y, theta)
    return px, py, True


@njit(cache=True)
def nearest_obstacle(
    obs: NDArray[np.float64], x: float, y: float, theta: float
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """``(d_o, x_o, y_o)``: the nearest obstacle point seen and its distance from the centre.

    ``d_o`` is ``inf`` (and the point ``(0, 0)``) when nothing is seen.
    """
    best, bx, by = math.inf, 0.0, 0.0
    for i in range(int(obs[N_READINGS_AT])):
        px, py, ok = obstacle_point(obs, i, x, y, theta)
        if ok:
            d = math.hypot(px - x, py - y)
            if d < best:
                best, bx, by = d, px, py
    return best, bx, by


@njit(cache=True)
def guard_speed(
    params: NDArray[np.float64],
    obs: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    v: float,
) -> float:  # pragma: no cover - compiled
    """Limit ``v`` so that no obstacle point seen is approached too fast (module notes)."""
    d_guard = params[P_GUARD]
    if d_guard <= 0.0:
        return v
    gain = params[P_GUARD_GAIN]
    for i in range(int(obs[N_READINGS_AT])):
        px, py, ok = obstacle_point(obs, i, x, y, theta)
        if not ok:
            continue
        d = math.hypot(px - x, py - y)
        if d < 1e-12:
            continue
        c = math.cos(wrap_angle(math.atan2(py - y, px - x) - theta))
        allowed = max(0.0, gain * (d - d_guard))
        if v * c > allowed:  # approaching faster than allowed (ahead when v > 0)
            v = allowed / c
    return v


@njit(cache=True)
def finish_command(
    params: NDArray[np.float64],
    obs: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    v: float,
    omega: float,
    d_goal: float,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Apply ``stop_radius``, ``v_max``, ``omega_max`` and then the guard to a command."""
    if d_goal <= params[P_STOP]:
        return 0.0, 0.0
    vm, wm = params[P_V_MAX], params[P_OMEGA_MAX]
    v = min(max(v, -vm), vm)
    omega = min(max(omega, -wm), wm)
    return guard_speed(params, obs, x, y, theta, v), omega


@njit(cache=True)
def guard_period(
    params: NDArray[np.float64],
    obs: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    v: float,
    omega: float,
    period: float,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Limit a command held for ``period`` [s] to the known free disc (module notes).

    Returns ``(v, omega)``: ``|v| period <= d_o - (guard_distance - v_max period)`` and,
    inside the guard distance while driving, ``omega`` kept from turning the direction of
    travel towards the nearest point seen within the period.
    """
    d_guard = params[P_GUARD]
    if d_guard <= 0.0 or not period > 0.0:
        return v, omega
    d_o, xo, yo = nearest_obstacle(obs, x, y, theta)
    if not d_o < d_guard:
        return v, omega
    reach = d_o - (d_guard - params[P_V_MAX] * period)  # travel [m] the free disc allows
    if reach < abs(v) * period:
        v = math.copysign(max(0.0, reach) / period, v)
    if v == 0.0 or d_o < 1e-12:
        return v, omega
    # bearing of the point from the direction of travel; |b| >= pi/2 (the approach rule)
    b = wrap_angle(math.atan2(yo - y, xo - x) - theta + (math.pi if v < 0.0 else 0.0))
    spare = max(0.0, abs(b) - _HALF_PI)  # turn [rad] left before the travel points at it
    if b > 0.0 and omega * period > spare:  # a left turn brings a point on the left ahead
        omega = spare / period
    elif b < 0.0 and -omega * period > spare:
        omega = -spare / period
    return v, omega


@njit(cache=True)
def away_error(x: float, y: float, theta: float, xo: float, yo: float) -> float:  # pragma: no cover
    """Heading error to the direction pointing away from ``(xo, yo)`` (eqs 5.3, 5.5), wrapped."""
    return wrap_angle(math.atan2(y - yo, x - xo) - theta)


@njit(cache=True)
def held_away_error(
    e: float, held: float, entry: float, hold_band: float
) -> tuple[float, float]:  # pragma: no cover - compiled
    """The away-heading error ``e`` [rad] with the held-turn rule (module notes).

    ``held`` is the sense of turn kept so far (+1 counter-clockwise, -1 clockwise, 0 for
    none) and ``entry`` the one to take if ``e`` enters the band now. Returns the error to
    steer by, ``held |e|`` inside the band and ``e`` outside it, and the new ``held`` (0
    outside the band).
    """
    if not abs(e) > math.pi - hold_band:
        return e, 0.0
    if held == 0.0:
        held = entry
    return held * abs(e), held

"""Vector Field Histogram, VFH+ style, from range readings (the thesis's future work, 6.2.2).

Each control sample builds a polar histogram of ``sectors`` equal sectors in the world frame
(sector ``k`` centred on the bearing ``k * 2 pi / sectors``):

1. every obstacle point seen within ``window`` of the centre, at distance ``d`` and bearing
   ``b``, has magnitude ``m = 1 - (d / window)^2`` and covers every sector within
   ``asin(min(1, enlarge / d))`` of ``b`` (VFH+'s enlargement by the robot's radius plus a
   margin); a sector's density ``H_k`` is the largest magnitude covering it;
2. binary histogram with hysteresis: a sector is blocked above ``tau_high``, free below
   ``tau_low`` and keeps its last value in between (VFH+'s two thresholds; the last binary
   histogram is kept as a bit mask in the state);
3. candidate directions: in each run of free sectors (a valley) wider than ``s_max``
   sectors, the two directions ``s_max / 2`` sectors in from its edges and the goal's
   bearing if it lies in the valley; in a narrower valley, its centre;
4. the candidate of least cost ``mu_goal |c - goal| + mu_heading |c - theta| + mu_previous |c
   - previous|`` is steered to: ``omega = k_theta e``, ``v = min(k_s d_goal, v_max)
   cos(e)^+ (1 - H_c)``.

VFH+'s masked histogram (sectors a car-like robot cannot turn into) is not needed: a
differential-drive robot can turn on the spot.

States (:data:`VFH_MODES`, recomputed every sample from the histogram)::

    goal (0)      the goal's bearing is a candidate and is chosen
    detour (1)    another candidate is chosen
    blocked (2)   no free sector: the robot stops and turns towards the least dense sector

Transitions (any state to any other, at each sample)::

    from           to        when
    goal/blocked   detour    free sectors exist but the goal's bearing is not chosen
    detour/blocked goal      the goal's bearing is free and has the least cost
    goal/detour    blocked   every sector is blocked

The state floats (:data:`VFH_STATE`, read by name): ``has_direction`` 1 once a direction was
chosen, ``mask`` the binary histogram as a bit mask, ``direction`` the previous direction,
``mode``.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..law import declare, index_of, offsets, param
from ..observation import N_READINGS_AT
from ..params import ParameterError
from .common import P_V_MAX, finish_command, obstacle_point
from .laws import GoalBlockConfig

__all__ = ["MAX_SECTORS", "VFH_KIND", "VFH_MODES", "VFH_STATE", "VFHConfig", "vfh_command"]

VFH_KIND = 25
VFH_MODES = ("goal", "detour", "blocked")
VFH_STATE = ("has_direction", "mask", "direction", "mode")
_M = offsets(VFH_MODES)
GOAL, DETOUR, BLOCKED = float(_M.goal), float(_M.detour), float(_M.blocked)
S = offsets(VFH_STATE)
#: Most sectors: the binary histogram is a bit mask in one float (exact below 2^53).
MAX_SECTORS = 48


@declare
class VFHConfig(GoalBlockConfig):
    """VFH+-style steering from a polar histogram of the range readings."""

    k_s: float = param(0.3, unit="1/s", gt=0, doc="Speed gain on the goal distance")
    k_theta: float = param(2.0, unit="1/s", gt=0, doc="Turn gain: omega = k_theta e")
    sectors: int = param(
        36,
        kind="int",
        ge=8,
        le=MAX_SECTORS,
        doc="Histogram sectors. Coarse sectors close narrow gaps; fine ones need many "
        "readings to fill",
    )
    window: float = param(0.6, unit="m", gt=0, doc="Readings further than this are ignored")
    enlarge: float = param(
        0.09,
        unit="m",
        gt=0,
        doc="Robot radius plus margin by which obstacles are enlarged. Below the footprint "
        "radius the robot steers through gaps it does not fit",
    )
    tau_low: float = param(0.4, ge=0, doc="Free threshold of the density, <= tau_high")
    tau_high: float = param(0.6, ge=0, lt=1, doc="Blocked threshold of the density")
    s_max: int = param(8, kind="int", ge=1, le=MAX_SECTORS, doc="Sectors of a wide valley")
    mu_goal: float = param(
        5.0,
        ge=0,
        doc="Cost weight of the goal direction; VFH+ keeps mu_goal > mu_heading + "
        "mu_previous so that the goal wins in open space",
    )
    mu_heading: float = param(2.0, ge=0, doc="Cost weight of the present heading")
    mu_previous: float = param(2.0, ge=0, doc="Cost weight of the previous direction")

    def check(self) -> None:
        """``tau_low <= tau_high``."""
        if not self.tau_low <= self.tau_high:
            raise ParameterError(
                f"thresholds must satisfy 0 <= tau_low <= tau_high < 1, got "
                f"tau_low={self.tau_low}, tau_high={self.tau_high}",
                field="tau_low",
            )

    def check_sensors(self, sensors: tuple[object, ...]) -> None:
        """Refuse a sensor set VFH cannot work with: without readings it would run blind.

        Raises
        ------
        ParameterError
            If ``sensors`` is empty: the histogram would stay empty and the robot would drive
            straight at the goal through whatever lies in between.
        """
        if not sensors:
            raise ParameterError(
                "vfh needs range sensors (e.g. sensors: [{type: nearest}] or a ring); "
                "with none its histogram is empty and it drives blind"
            )


P = index_of(VFHConfig)


@njit(cache=True)
def _sector_of(a: float, n: int) -> int:  # pragma: no cover - compiled
    width = 2.0 * math.pi / n
    k = math.floor(a / width + 0.5) % n
    return k + n if k < 0 else k


@njit(cache=True)
def vfh_command(
    params: NDArray[np.float64],
    state: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
    obs: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """One sample of VFH+: histogram, candidates, the cheapest direction, the command."""
    n = int(params[P.sectors])
    window, enlarge = params[P.window], params[P.enlarge]
    tau_low, tau_high = params[P.tau_low], params[P.tau_high]
    s_max = int(params[P.s_max])
    mu_goal, mu_heading, mu_prev = params[P.mu_goal], params[P.mu_heading], params[P.mu_previous]
    k_s, k_theta = params[P.k_s], params[P.k_theta]
    width = 2.0 * math.pi / n
    gx, gy = goal[0], goal[1]
    d_goal = math.hypot(gx - x, gy - y)
    goal_bearing = math.atan2(gy - y, gx - x)

    density = np.zeros(n)
    for i in range(int(obs[N_READINGS_AT])):
        px, py, ok = obstacle_point(obs, i, x, y, theta)
        if not ok:
            continue
        d = math.hypot(px - x, py - y)
        if d >= window:
            continue
        m = 1.0 - (d / window) ** 2
        bearing = math.atan2(py - y, px - x)
        half = 0.5 * math.pi if d <= enlarge else math.asin(enlarge / d)
        k0 = _sector_of(bearing, n)
        reach = math.ceil(half / width) + 1
        for j in range(-reach, reach + 1):
            k = (k0 + j) % n
            if abs(wrap_angle(k * width - bearing)) <= half + 0.5 * width and m > density[k]:
                density[k] = m

    old = int(state[S.mask])
    mask = 0
    n_free = 0
    for k in range(n):
        was = (old >> k) & 1
        blocked = density[k] > tau_high or (was == 1 and density[k] >= tau_low)
        if blocked:
            mask |= 1 << k
        else:
            n_free += 1
    state[S.mask] = float(mask)

    if n_free == 0:
        state[S.mode] = BLOCKED
        best = 0
        for k in range(n):
            if density[k] < density[best]:
                best = k
        e = wrap_angle(best * width - theta)
        return finish_command(params, obs, x, y, theta, 0.0, k_theta * e, d_goal)

    prev = state[S.direction] if state[S.has_direction] != 0.0 else theta
    best_cost, best_dir, best_is_goal = math.inf, theta, False
    goal_k = _sector_of(goal_bearing, n)
    # start scanning just after a blocked sector so that valleys do not wrap round
    start = 0
    if n_free < n:
        while ((mask >> start) & 1) == 0:
            start += 1
    k = 0
    while k < n:
        idx = (start + k) % n
        if ((mask >> idx) & 1) == 1:
            k += 1
            continue
        run = 0
        while k + run < n and ((mask >> ((start + k + run) % n)) & 1) == 0:
            run += 1
        lo = start + k  # first free sector (unwrapped index)
        hi = lo + run - 1
        cands = np.empty(3)
        is_goal = np.zeros(3, dtype=np.bool_)
        nc = 0
        if run == n:  # everything free
            cands[0] = goal_bearing
            is_goal[0] = True
            nc = 1
        elif run > s_max:
            cands[0] = (lo + 0.5 * s_max) * width
            cands[1] = (hi - 0.5 * s_max) * width
            nc = 2
        else:
            cands[0] = 0.5 * (lo + hi) * width
            nc = 1
        if 0 < run < n:
            rel = (goal_k - lo) % n
            if rel < run:
                cands[nc] = goal_bearing
                is_goal[nc] = True
                nc += 1
        for c in range(nc):
            direction = cands[c]
            cost = (
                mu_goal * abs(wrap_angle(direction - goal_bearing))
                + mu_heading * abs(wrap_angle(direction - theta))
                + mu_prev * abs(wrap_angle(direction - prev))
            )
            if cost < best_cost:
                best_cost, best_dir, best_is_goal = cost, direction, is_goal[c]
        k += run
    state[S.has_direction] = 1.0
    state[S.direction] = wrap_angle(best_dir)
    state[S.mode] = GOAL if best_is_goal else DETOUR
    e = wrap_angle(best_dir - theta)
    h = density[_sector_of(best_dir, n)]
    v = min(k_s * d_goal, params[P_V_MAX]) * max(0.0, math.cos(e)) * (1.0 - h)
    return finish_command(params, obs, x, y, theta, v, k_theta * e, d_goal)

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

The state floats: ``[0]`` 1 once a direction was chosen, ``[1]`` the binary histogram as a
bit mask, ``[2]`` the previous direction, ``[-1]`` the mode.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..observation import N_READINGS_AT
from ..params import LimitsMixin, ParameterError, check_nonnegative, check_positive
from .common import P_FIRST, check_guard, finish_command, obstacle_point, pack_common
from .laws import GOAL_BLOCK, goal_block

__all__ = ["MAX_SECTORS", "VFH_KIND", "VFH_MODES", "VFHConfig", "vfh_command"]

VFH_KIND = 25
VFH_MODES = ("goal", "detour", "blocked")
GOAL, DETOUR, BLOCKED = 0.0, 1.0, 2.0
#: Most sectors: the binary histogram is a bit mask in one float (exact below 2^53).
MAX_SECTORS = 48


@dataclass(frozen=True)
class VFHConfig(LimitsMixin):
    """VFH+-style steering from a polar histogram of the range readings.

    Attributes
    ----------
    k_s, k_theta : float
        Speed gain on the goal distance [1/s] and turn gain [1/s], > 0.
    sectors : int
        Histogram sectors, 8 to 48. Coarse sectors close narrow gaps; fine ones need many
        readings to fill.
    window : float
        Readings further than this [m] are ignored, > 0.
    enlarge : float
        Robot radius plus margin [m] by which obstacles are enlarged, > 0. Below the
        footprint radius the robot steers through gaps it does not fit.
    tau_low, tau_high : float
        Free and blocked thresholds of the density, ``0 <= tau_low <= tau_high < 1``.
    s_max : int
        Sectors of a wide valley, >= 1.
    mu_goal, mu_heading, mu_previous : float
        Cost weights, >= 0; VFH+ keeps ``mu_goal > mu_heading + mu_previous`` so that the goal
        wins in open space.
    guard_distance, guard_gain : float
        The approach guard (:mod:`diffdrive.behaviours.common`); 0 turns it off.
    v_max, omega_max, stop_radius : float
        The common limits.
    """

    k_s: float = 0.3
    k_theta: float = 2.0
    sectors: int = 36
    window: float = 0.6
    enlarge: float = 0.09
    tau_low: float = 0.4
    tau_high: float = 0.6
    s_max: int = 8
    mu_goal: float = 5.0
    mu_heading: float = 2.0
    mu_previous: float = 2.0
    guard_distance: float = 0.075
    guard_gain: float = 1.0
    v_max: float = 0.15
    omega_max: float = math.inf
    stop_radius: float = 0.0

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

    def __post_init__(self) -> None:
        check_positive(self, "k_s", "k_theta", "window", "enlarge")
        check_nonnegative(self, "tau_low", "tau_high", "mu_goal", "mu_heading", "mu_previous")
        check_guard(self)
        self.check_limits()
        for name, lo, hi in (("sectors", 8, MAX_SECTORS), ("s_max", 1, MAX_SECTORS)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
                raise ParameterError(f"{name} must be an integer in [{lo}, {hi}], got {value!r}")
        if not self.tau_low <= self.tau_high < 1.0:
            raise ParameterError(
                f"thresholds must satisfy 0 <= tau_low <= tau_high < 1, got "
                f"tau_low={self.tau_low}, tau_high={self.tau_high}"
            )

    def pack(self) -> NDArray[np.float64]:
        """Shared parameters, the cartesian block, then the histogram parameters."""
        return np.array(
            pack_common(self)
            + goal_block(self.k_s, self.k_theta)
            + [
                float(self.sectors),
                self.window,
                self.enlarge,
                self.tau_low,
                self.tau_high,
                float(self.s_max),
                self.mu_goal,
                self.mu_heading,
                self.mu_previous,
            ]
        )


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
    ms = state.shape[0] - 1
    g = params[P_FIRST:]
    b = GOAL_BLOCK
    n = int(g[b])
    window, enlarge, tau_low, tau_high = g[b + 1], g[b + 2], g[b + 3], g[b + 4]
    s_max = int(g[b + 5])
    mu_goal, mu_heading, mu_prev = g[b + 6], g[b + 7], g[b + 8]
    k_s, k_theta = g[0], g[1]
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

    old = int(state[1])
    mask = 0
    n_free = 0
    for k in range(n):
        was = (old >> k) & 1
        blocked = density[k] > tau_high or (was == 1 and density[k] >= tau_low)
        if blocked:
            mask |= 1 << k
        else:
            n_free += 1
    state[1] = float(mask)

    if n_free == 0:
        state[ms] = BLOCKED
        best = 0
        for k in range(n):
            if density[k] < density[best]:
                best = k
        e = wrap_angle(best * width - theta)
        return finish_command(params, obs, x, y, theta, 0.0, k_theta * e, d_goal)

    prev = state[2] if state[0] != 0.0 else theta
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
    state[0] = 1.0
    state[2] = wrap_angle(best_dir)
    state[ms] = GOAL if best_is_goal else DETOUR
    e = wrap_angle(best_dir - theta)
    h = density[_sector_of(best_dir, n)]
    v = min(k_s * d_goal, params[0]) * max(0.0, math.cos(e)) * (1.0 - h)
    return finish_command(params, obs, x, y, theta, v, k_theta * e, d_goal)

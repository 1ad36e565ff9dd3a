"""The compiled step of N robots: one call steps, rewards, observes and resets them all.

Each robot runs the simulator's own plant (:mod:`diffdrive.sim.kernel`: ``init_state``,
``set_command``, ``plant_step``, ``sample_odometry``, ``check_goal``), senses with
:func:`diffdrive.sim.sensing.sense_all` and checks collisions with
:func:`diffdrive.world.queries.world_distance_kernel`, in the same order as
:func:`diffdrive.simulate` with a Python controller: at each control sample sense, sample the
odometry, take the action, then ``control_every`` plant steps. The robots are independent,
so ``prange`` runs them in parallel and the result does not depend on the thread count.

Randomness is counter-based, as in the simulator: robot ``i`` has a 64-bit ``base`` key drawn
once from its ``reset(seed=...)`` generator; episode ``e`` uses the key ``mix(base, e)`` for
everything random in it (start, goal, obstacles, sensor noise, faults), so an episode is the
same bit for bit whoever runs it and whenever.

Episode table (``E_*``, float64)
--------------------------------
``E_KIND``: 0 the scenario's start and goal, 1 free space (random start heading and goal),
2 a random cluttered arena. ``E_START`` (3) and ``E_GOAL`` (4, ``[x, y, theta, has_theta]``)
are the scenario's. Kind 1 draws the goal at a distance in ``[E_DMIN, E_DMAX]`` [m] from the
origin, at a uniform bearing; kind 2 draws start and goal in the arena ``E_ARENA``
(``[xmin, ymin, xmax, ymax]`` [m]) at least ``E_DMIN`` apart, then ``E_NCIRC`` discs of radius
in ``[E_RMIN, E_RMAX]`` [m] kept at least ``E_CLEAR`` [m] plus the robot's radius from a path
start -> random waypoint -> goal, so a way through always exists. ``E_HEADING`` (0 or 1): the
random goal has a heading (uniform).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from .._jit import NO_REFCOUNT
from ..angles import wrap_angle
from ..observation import FLAG_NONE, READING_FIELDS
from ..sim.kernel import (
    P_FEEDBACK,
    P_INV_R,
    P_R,
    P_RADIUS,
    P_SEP,
    S_OM,
    S_PATH,
    S_STATUS,
    S_TH,
    S_THO,
    S_V,
    S_X,
    S_XO,
    S_Y,
    S_YO,
    SENSE_COUNTER,
    STATUS_RUNNING,
    check_goal,
    init_state,
    plant_step,
    sample_odometry,
    set_command,
)
from ..sim.noise import uniform
from ..sim.sensing import T_NEAREST, sense_all
from ..world.queries import world_distance_kernel
from ..world.world import WorldArrays

__all__ = [
    "ACTION_TWIST",
    "ACTION_WHEELS",
    "EPISODE_COUNTER",
    "E_SIZE",
    "N_BASE_OBS",
    "W_SIZE",
    "episode_key",
    "reset_parallel",
    "reset_serial",
    "step_parallel",
    "step_serial",
]

# --- episode table ------------------------------------------------------------------------
E_KIND, E_START, E_GOAL = 0, 1, 4
E_DMIN, E_DMAX, E_HEADING, E_ARENA = 8, 9, 10, 11
E_NCIRC, E_RMIN, E_RMAX, E_CLEAR = 15, 16, 17, 18
E_SIZE = 19
KIND_FIXED, KIND_FREE, KIND_CLUTTER = 0, 1, 2

# --- reward weights -----------------------------------------------------------------------
W_PROGRESS, W_HEADING, W_TIME, W_GOAL, W_COLLISION = 0, 1, 2, 3, 4
W_SIZE = 5

# --- limits -------------------------------------------------------------------------------
L_VMAX, L_OMMAX, L_WMAX = 0, 1, 2

ACTION_TWIST, ACTION_WHEELS = 0, 1

#: Options of the loop entry points: no reference counting (they allocate nothing), as
#: the simulator's loop (:mod:`diffdrive._jit`).
_LOOP: dict[str, Any] = {"cache": True, "error_model": "numpy", **NO_REFCOUNT}

#: Observation columns before the readings: distance, bearing (cos, sin), heading error
#: (cos, sin), held v and omega.
N_BASE_OBS = 7

#: Counter space of an episode's own draws (start, goal, obstacles); the plant uses
#: ``k * 16 + ...`` and sensing ``2**40 + k * 128 + ...``, far below.
EPISODE_COUNTER = 1 << 52

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)


@njit(cache=True)
def episode_key(base: np.uint64, episode: int) -> np.uint64:  # pragma: no cover - compiled
    """The key of episode ``episode`` of a robot whose base key is ``base`` (SplitMix64)."""
    z = base + np.uint64(episode + 1) * _GOLDEN
    z = (z ^ (z >> np.uint64(30))) * _M1
    z = (z ^ (z >> np.uint64(27))) * _M2
    return z ^ (z >> np.uint64(31))


@njit(cache=True, inline="always")
def _u(key: np.uint64, j: int, lo: float, hi: float) -> float:  # pragma: no cover - compiled
    return lo + (hi - lo) * uniform(key, EPISODE_COUNTER + j)


@njit(cache=True, inline="always")
def _seg_dist(
    px: float, py: float, ax: float, ay: float, bx: float, by: float
) -> float:  # pragma: no cover - compiled
    dx, dy = bx - ax, by - ay
    den = dx * dx + dy * dy
    t = 0.0 if den == 0.0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / den))
    ex, ey = ax + t * dx - px, ay + t * dy - py
    return math.sqrt(ex * ex + ey * ey)


@njit(cache=True)
def _draw_episode(
    ep: NDArray[np.float64],
    p: NDArray[np.float64],
    key: np.uint64,
    start: NDArray[np.float64],
    goal: NDArray[np.float64],
    circles: NDArray[np.float64],
) -> None:  # pragma: no cover - compiled
    """Fill ``start`` (3), ``goal`` (4) and, for a cluttered arena, ``circles`` (C, 3)."""
    kind = int(ep[E_KIND])
    for j in range(3):
        start[j] = ep[E_START + j]
    for j in range(4):
        goal[j] = ep[E_GOAL + j]
    if kind == KIND_FIXED:
        return
    heading = ep[E_HEADING] != 0.0
    if kind == KIND_FREE:
        start[0], start[1] = 0.0, 0.0
        start[2] = _u(key, 0, -math.pi, math.pi)
        d = _u(key, 1, ep[E_DMIN], ep[E_DMAX])
        bearing = _u(key, 2, -math.pi, math.pi)
        goal[0] = d * math.cos(bearing)
        goal[1] = d * math.sin(bearing)
        goal[2] = _u(key, 3, -math.pi, math.pi) if heading else 0.0
        goal[3] = 1.0 if heading else 0.0
        return
    x0, y0, x1, y1 = ep[E_ARENA], ep[E_ARENA + 1], ep[E_ARENA + 2], ep[E_ARENA + 3]
    m = p[P_RADIUS] + ep[E_CLEAR]
    j = 0
    for _ in range(64):  # start and goal far enough apart (the last try is kept anyway)
        sx, sy = _u(key, j, x0 + m, x1 - m), _u(key, j + 1, y0 + m, y1 - m)
        gx, gy = _u(key, j + 2, x0 + m, x1 - m), _u(key, j + 3, y0 + m, y1 - m)
        j += 4
        if (gx - sx) ** 2 + (gy - sy) ** 2 >= ep[E_DMIN] ** 2:
            break
    start[0], start[1], start[2] = sx, sy, _u(key, j, -math.pi, math.pi)
    goal[0], goal[1] = gx, gy
    goal[2] = _u(key, j + 1, -math.pi, math.pi) if heading else 0.0
    goal[3] = 1.0 if heading else 0.0
    wx, wy = _u(key, j + 2, x0 + m, x1 - m), _u(key, j + 3, y0 + m, y1 - m)
    j += 4
    for c in range(circles.shape[0]):
        placed = False
        for _ in range(64):
            cx, cy = _u(key, j, x0, x1), _u(key, j + 1, y0, y1)
            r = _u(key, j + 2, ep[E_RMIN], ep[E_RMAX])
            j += 3
            clear = min(_seg_dist(cx, cy, sx, sy, wx, wy), _seg_dist(cx, cy, wx, wy, gx, gy))
            if clear >= r + m:
                placed = True
                break
        if not placed:  # park it outside the arena, where the walls hide it
            cx, cy, r = x1 + 10.0 + c, y1 + 10.0, ep[E_RMIN]
        circles[c, 0], circles[c, 1], circles[c, 2] = cx, cy, r


@njit(cache=True, inline="always")
def _world(wb: WorldArrays, circles: NDArray[np.float64]) -> WorldArrays:  # pragma: no cover
    return WorldArrays(
        wb.segments,
        circles,
        wb.poly_vertices,
        wb.poly_offsets,
        wb.poly_bboxes,
        wb.bounds,
        wb.grid,
        wb.grid_shape,
        wb.cell_start,
        wb.cell_items,
    )


@njit(cache=True, inline="always")
def _potential(
    x: float, y: float, th: float, goal: NDArray[np.float64], w: NDArray[np.float64]
) -> float:  # pragma: no cover - compiled
    d = math.sqrt((goal[0] - x) ** 2 + (goal[1] - y) ** 2)
    if goal[3] != 0.0:
        d += w[W_HEADING] * abs(wrap_angle(goal[2] - th))
    return d


@njit(cache=True)
def _observe(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    goal: NDArray[np.float64],
    sensors: NDArray[np.float64],
    caps: NDArray[np.float64],
    buf: NDArray[np.float64],
    high: NDArray[np.float32],
    out: NDArray[np.float32],
) -> None:  # pragma: no cover - compiled
    """Write one observation row (see :mod:`diffdrive.gym.env` for the columns)."""
    if p[P_FEEDBACK] == 0.0:
        x, y, th = st[S_X], st[S_Y], st[S_TH]
    else:
        x, y, th = st[S_XO], st[S_YO], st[S_THO]
    dx, dy = goal[0] - x, goal[1] - y
    out[0] = math.sqrt(dx * dx + dy * dy)
    alpha = math.atan2(dy, dx) - th
    out[1] = math.cos(alpha)
    out[2] = math.sin(alpha)
    if goal[3] != 0.0:
        out[3] = math.cos(goal[2] - th)
        out[4] = math.sin(goal[2] - th)
    else:
        out[3], out[4] = 1.0, 0.0
    out[5] = st[S_V]
    out[6] = st[S_OM]
    col = N_BASE_OBS
    for i in range(sensors.shape[0]):
        base = 1 + READING_FIELDS * i
        r = buf[base]
        if buf[base + 4] == FLAG_NONE or not r <= caps[i]:
            r = caps[i]
        out[col] = r
        col += 1
        if int(sensors[i, 0]) == T_NEAREST:
            out[col] = math.cos(buf[base + 1])
            out[col + 1] = math.sin(buf[base + 1])
            col += 2
    for c in range(out.shape[0]):  # keep inside the space (float32 rounding, odd excursions)
        if out[c] > high[c]:
            out[c] = high[c]
        elif out[c] < -high[c]:
            out[c] = -high[c]


@njit(cache=True)
def _reset_one(
    i: int,
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    ep: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    ks: NDArray[np.int64],
    bases: NDArray[np.uint64],
    episodes: NDArray[np.int64],
    keys: NDArray[np.uint64],
    phi: NDArray[np.float64],
    clr: NDArray[np.float64],
    pool: NDArray[np.float64],
    widx: NDArray[np.int64],
    wb: WorldArrays,
    sensors: NDArray[np.float64],
    caps: NDArray[np.float64],
    wts: NDArray[np.float64],
    buf: NDArray[np.float64],
    high: NDArray[np.float32],
    obs: NDArray[np.float32],
) -> None:  # pragma: no cover - compiled
    key = episode_key(bases[i], episodes[i])
    keys[i] = key
    circles = pool[widx[i]]
    if int(ep[E_KIND]) == KIND_CLUTTER:
        _draw_episode(ep, p, key, starts[i], goals[i], circles)
    else:
        _draw_episode(ep, p, key, starts[i], goals[i], circles[:0])
    s = st[i]
    init_state(s, starts[i])
    ks[i] = 0
    b = buf[i]
    b[0] = 0.0
    if sensors.shape[0] > 0:
        sense_all(_world(wb, circles), sensors, s[S_X], s[S_Y], s[S_TH], key, SENSE_COUNTER, b)
    sample_odometry(s, p)
    phi[i] = _potential(s[S_X], s[S_Y], s[S_TH], goals[i], wts)
    clr[i, 0] = -math.inf  # no clearance known yet: the first step computes it
    _observe(s, p, goals[i], sensors, caps, b, high, obs[i])


@njit(**_LOOP)
def reset_serial(
    mask: NDArray[np.bool_],
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    ep: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    ks: NDArray[np.int64],
    bases: NDArray[np.uint64],
    episodes: NDArray[np.int64],
    keys: NDArray[np.uint64],
    phi: NDArray[np.float64],
    clr: NDArray[np.float64],
    pool: NDArray[np.float64],
    widx: NDArray[np.int64],
    wb: WorldArrays,
    sensors: NDArray[np.float64],
    caps: NDArray[np.float64],
    wts: NDArray[np.float64],
    buf: NDArray[np.float64],
    high: NDArray[np.float32],
    obs: NDArray[np.float32],
) -> None:  # pragma: no cover - compiled
    """Start episode ``episodes[i]`` of every robot ``i`` with ``mask[i]``."""
    for i in range(st.shape[0]):
        if mask[i]:
            _reset_one(
                i,
                st,
                p,
                ep,
                goals,
                starts,
                ks,
                bases,
                episodes,
                keys,
                phi,
                clr,
                pool,
                widx,
                wb,
                sensors,
                caps,
                wts,
                buf,
                high,
                obs,
            )


@njit(parallel=True, **_LOOP)
def reset_parallel(
    mask: NDArray[np.bool_],
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    ep: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    ks: NDArray[np.int64],
    bases: NDArray[np.uint64],
    episodes: NDArray[np.int64],
    keys: NDArray[np.uint64],
    phi: NDArray[np.float64],
    clr: NDArray[np.float64],
    pool: NDArray[np.float64],
    widx: NDArray[np.int64],
    wb: WorldArrays,
    sensors: NDArray[np.float64],
    caps: NDArray[np.float64],
    wts: NDArray[np.float64],
    buf: NDArray[np.float64],
    high: NDArray[np.float32],
    obs: NDArray[np.float32],
) -> None:  # pragma: no cover - compiled
    """Start episode ``episodes[i]`` of every robot ``i`` with ``mask[i]``."""
    for i in prange(st.shape[0]):
        if mask[i]:
            _reset_one(
                i,
                st,
                p,
                ep,
                goals,
                starts,
                ks,
                bases,
                episodes,
                keys,
                phi,
                clr,
                pool,
                widx,
                wb,
                sensors,
                caps,
                wts,
                buf,
                high,
                obs,
            )


@njit(cache=True)
def _step_one(
    i: int,
    actions: NDArray[np.float64],
    action_kind: int,
    lim: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    autoreset: NDArray[np.bool_],
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    ep: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    ks: NDArray[np.int64],
    bases: NDArray[np.uint64],
    episodes: NDArray[np.int64],
    keys: NDArray[np.uint64],
    phi: NDArray[np.float64],
    clr: NDArray[np.float64],
    pool: NDArray[np.float64],
    widx: NDArray[np.int64],
    wb: WorldArrays,
    sensors: NDArray[np.float64],
    caps: NDArray[np.float64],
    wts: NDArray[np.float64],
    buf: NDArray[np.float64],
    high: NDArray[np.float32],
    obs: NDArray[np.float32],
    reward: NDArray[np.float64],
    terms: NDArray[np.float64],
    terminated: NDArray[np.bool_],
    truncated: NDArray[np.bool_],
    success: NDArray[np.bool_],
    collided: NDArray[np.bool_],
) -> None:  # pragma: no cover - compiled
    has_world = wb.segments.shape[0] + pool.shape[1] > 0 or math.isfinite(wb.bounds[0])
    radius, half_sep = p[P_RADIUS], 0.5 * p[P_SEP]
    for t in range(W_SIZE):
        terms[i, t] = 0.0
    if autoreset[i]:
        episodes[i] += 1
        _reset_one(
            i,
            st,
            p,
            ep,
            goals,
            starts,
            ks,
            bases,
            episodes,
            keys,
            phi,
            clr,
            pool,
            widx,
            wb,
            sensors,
            caps,
            wts,
            buf,
            high,
            obs,
        )
        reward[i] = 0.0
        terminated[i] = False
        truncated[i] = False
        success[i] = False
        collided[i] = False
        return
    s = st[i]
    a0 = min(1.0, max(-1.0, actions[i, 0]))
    a1 = min(1.0, max(-1.0, actions[i, 1]))
    if action_kind == ACTION_TWIST:
        v, om = a0 * lim[L_VMAX], a1 * lim[L_OMMAX]
        wl = abs(v - half_sep * om) * p[P_INV_R]
        wr = abs(v + half_sep * om) * p[P_INV_R]
        over = max(wl, wr) / lim[L_WMAX]
        if over > 1.0:
            v, om = v / over, om / over
    else:
        wl, wr = a0 * lim[L_WMAX], a1 * lim[L_WMAX]
        v = 0.5 * p[P_R] * (wl + wr)
        om = p[P_R] * (wr - wl) / p[P_SEP]
    set_command(s, p, v, om)
    key = keys[i]
    goal = goals[i]
    circles = pool[widx[i]]
    w = _world(wb, circles)
    k = ks[i]
    hit = False
    reached = False
    for _ in range(control_every):
        plant_step(s, p, k, key)
        k += 1
        # the distance to the obstacles changes no faster than the robot moves, so while the
        # last distance minus the path since exceeds the radius there is no contact to find
        if has_world and clr[i, 0] - (s[S_PATH] - clr[i, 1]) - radius <= 1e-9:
            d = world_distance_kernel(w, s[S_X], s[S_Y])[0]
            clr[i, 0] = d
            clr[i, 1] = s[S_PATH]
            if d - radius <= 0.0:
                hit = True
                break
        reached = check_goal(s, p, goal)
        if reached or k >= n_steps:
            break
    ks[i] = k
    b = buf[i]
    if sensors.shape[0] > 0:
        sense_all(w, sensors, s[S_X], s[S_Y], s[S_TH], key, SENSE_COUNTER + k * 128, b)
    sample_odometry(s, p)
    new_phi = _potential(s[S_X], s[S_Y], s[S_TH], goal, wts)
    terms[i, W_PROGRESS] = wts[W_PROGRESS] * (phi[i] - new_phi)
    terms[i, W_TIME] = -wts[W_TIME]
    if reached:
        terms[i, W_GOAL] = wts[W_GOAL]
    if hit:
        terms[i, W_COLLISION] = -wts[W_COLLISION]
    reward[i] = terms[i, W_PROGRESS] + terms[i, W_TIME] + terms[i, W_GOAL]
    reward[i] += terms[i, W_COLLISION]
    phi[i] = new_phi
    broken = s[S_STATUS] != STATUS_RUNNING  # a non-finite command: stop the episode
    terminated[i] = reached or hit or broken
    truncated[i] = not terminated[i] and k >= n_steps
    success[i] = reached
    collided[i] = hit
    _observe(s, p, goal, sensors, caps, b, high, obs[i])


@njit(**_LOOP)
def step_serial(
    actions: NDArray[np.float64],
    action_kind: int,
    lim: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    autoreset: NDArray[np.bool_],
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    ep: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    ks: NDArray[np.int64],
    bases: NDArray[np.uint64],
    episodes: NDArray[np.int64],
    keys: NDArray[np.uint64],
    phi: NDArray[np.float64],
    clr: NDArray[np.float64],
    pool: NDArray[np.float64],
    widx: NDArray[np.int64],
    wb: WorldArrays,
    sensors: NDArray[np.float64],
    caps: NDArray[np.float64],
    wts: NDArray[np.float64],
    buf: NDArray[np.float64],
    high: NDArray[np.float32],
    obs: NDArray[np.float32],
    reward: NDArray[np.float64],
    terms: NDArray[np.float64],
    terminated: NDArray[np.bool_],
    truncated: NDArray[np.bool_],
    success: NDArray[np.bool_],
    collided: NDArray[np.bool_],
) -> None:  # pragma: no cover - compiled
    """One control period of every robot; robots flagged in ``autoreset`` start anew instead.

    ``actions (N, 2)`` are in ``[-1, 1]`` (clipped): ``(v / v_max, omega / omega_max)`` or
    ``(left, right) / wheel_max``. A twist that asks a wheel for more than ``wheel_max`` is
    scaled down as a whole (the turn radius is kept). ``terms (N, W_SIZE)`` receives each
    reward term; ``reward`` their sum.
    """
    for i in range(st.shape[0]):
        _step_one(
            i,
            actions,
            action_kind,
            lim,
            n_steps,
            control_every,
            autoreset,
            st,
            p,
            ep,
            goals,
            starts,
            ks,
            bases,
            episodes,
            keys,
            phi,
            clr,
            pool,
            widx,
            wb,
            sensors,
            caps,
            wts,
            buf,
            high,
            obs,
            reward,
            terms,
            terminated,
            truncated,
            success,
            collided,
        )


@njit(parallel=True, **_LOOP)
def step_parallel(
    actions: NDArray[np.float64],
    action_kind: int,
    lim: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    autoreset: NDArray[np.bool_],
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    ep: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    ks: NDArray[np.int64],
    bases: NDArray[np.uint64],
    episodes: NDArray[np.int64],
    keys: NDArray[np.uint64],
    phi: NDArray[np.float64],
    clr: NDArray[np.float64],
    pool: NDArray[np.float64],
    widx: NDArray[np.int64],
    wb: WorldArrays,
    sensors: NDArray[np.float64],
    caps: NDArray[np.float64],
    wts: NDArray[np.float64],
    buf: NDArray[np.float64],
    high: NDArray[np.float32],
    obs: NDArray[np.float32],
    reward: NDArray[np.float64],
    terms: NDArray[np.float64],
    terminated: NDArray[np.bool_],
    truncated: NDArray[np.bool_],
    success: NDArray[np.bool_],
    collided: NDArray[np.bool_],
) -> None:  # pragma: no cover - compiled
    """One control period of every robot; robots flagged in ``autoreset`` start anew instead.

    ``actions (N, 2)`` are in ``[-1, 1]`` (clipped): ``(v / v_max, omega / omega_max)`` or
    ``(left, right) / wheel_max``. A twist that asks a wheel for more than ``wheel_max`` is
    scaled down as a whole (the turn radius is kept). ``terms (N, W_SIZE)`` receives each
    reward term; ``reward`` their sum.
    """
    for i in prange(st.shape[0]):
        _step_one(
            i,
            actions,
            action_kind,
            lim,
            n_steps,
            control_every,
            autoreset,
            st,
            p,
            ep,
            goals,
            starts,
            ks,
            bases,
            episodes,
            keys,
            phi,
            clr,
            pool,
            widx,
            wb,
            sensors,
            caps,
            wts,
            buf,
            high,
            obs,
            reward,
            terms,
            terminated,
            truncated,
            success,
            collided,
        )

"""The compiled loop of a team world: several robots, each a moving disc to the others.

Every robot has the single-robot loop's state and parameter layouts (:mod:`diffdrive.sim.kernel`)
and goes through the same compiled pieces (odometry sample, command, plant step, goal check,
record); what is new is the order across robots and what they see of each other. Per plant
step ``k``:

1. at a control sample, a snapshot of every robot's pose and held command is taken; then
   each robot still running senses (the world and the other robots' discs, found through
   the sample grid), gets its team block (leader, nearest neighbours) from the snapshot,
   and runs its law. Nothing a robot reads was written in this sample, so the order the
   robots are computed in does not matter;
2. rows are recorded (every ``record_every`` steps), then every running robot takes its
   plant step (each robot's row and step right after its own control: no robot reads
   another's state in them);
3. the step grid is rebuilt and every running robot's clearance to the world and to the
   other robots' discs (stopped ones included) is found; only then are the statuses set
   (collided with the world; collided with a robot when ``on_collision`` is ``stop`` — both
   robots stop —, otherwise the contact is logged; goal reached).

A robot that has stopped (goal, collision) stays where it is as a disc. A team of one runs
exactly the single-robot loop's arithmetic (the tests compare the bits).

Threads: in phases 1 and 2 each robot reads only its own state and the snapshot, and in
phase 3's clearances only the step's positions, so both run over blocks of consecutive
robots (:func:`robots_phase`, :func:`clearance_phase`), each block with its own scratch;
``run_world_parallel`` runs the blocks of a sample step and of every step's clearances on
numba's threads (the steps between samples on the calling thread: too little work for a
launch), ``run_world`` one after the other. Contacts are logged after the clearances, in
index order, and the statuses set after that, so neither depends on the blocks: a world
gives the same bits on any number of threads. A batch of worlds (``run_worlds``) runs
one world per thread instead.

Sensing skips what cannot change a reading: a beam is cast only as far as a hit can still
change it (:func:`~diffdrive.sim.sensing.beam_far`), and not into the world at all when the
world is farther from the robot than that (its distance from the step's clearance).

Two uniform grids (:mod:`diffdrive.multi.grid`) index the robots: one rebuilt every step with
cells of the largest collision distance, for the contacts; one rebuilt at each sample with
cells of the largest sensing or neighbour reach. Each query visits at most 3 x 3 cells.

Laws: up to :data:`LAW_SLOTS` different laws share one world; the loop is compiled once per
tuple of laws (:func:`team_loop`), each bound as a global ``law_step0`` .. as in the
single-robot loop, and a robot picks its slot by index.
"""

from __future__ import annotations

import hashlib
import math
import types
from typing import Any, NamedTuple

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from .._jit import NO_ALLOC, NO_REFCOUNT
from ..observation import (
    FLAG_NONE,
    FLAG_VALID,
    N_READINGS_AT,
    OBS_HEADER,
    READING_FIELDS,
    READINGS_AT,
)
from ..sim import kernel as K
from ..sim.kernel import (
    check_goal,
    feedback_pose,
    fill_header,
    finish,
    init_state,
    no_clearance,
    note_mode,
    null_step,
    plant_step,
    record_row,
    sample_odometry,
    set_command,
    world_clearance,
)
from ..sim.sensing import T_NEAREST, beam_far, beam_noise, beam_reading_with
from ..world.queries import inside_kernel, ray_walk_dir_kernel, world_distance_kernel
from ..world.world import WorldArrays
from .block import (
    MAX_NEIGHBOURS,
    NEIGHBOUR_FIELDS,
    T_HAS_LEADER,
    T_ID,
    T_LEADER,
    T_N,
    T_NEIGHBOURS,
    T_OMEGA,
    T_RADIUS,
    T_V,
)
from .grid import grid_build, grid_query

__all__ = ["LAW_SLOTS", "WATCH", "TeamLoop", "team_loop"]

#: Most different laws in one world.
LAW_SLOTS = 4
#: Gaps [m] up to which another robot is checked every plant step (farther ones, within a
#: robot's reach, at every control sample): contacts and small gaps at the plant rate.
WATCH = 0.25
_OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy", **NO_REFCOUNT}
#: Longest law tag in a copy's name (its cache files' names hold it: at most 255 bytes).
_TAG_MAX = 120

# the copies' bindings (see ``team_loop``)
law_step0 = null_step
law_step1 = null_step
law_step2 = null_step
law_step3 = null_step
team_clearance = world_clearance


@njit(cache=True, inline="always", **NO_ALLOC)
def _ray_disc(
    ox: float, oy: float, dx: float, dy: float, cx: float, cy: float, r: float
) -> float:  # pragma: no cover - compiled
    """Distance along the unit ray ``(ox, oy) + t (dx, dy)`` to the disc ``(c, r)``."""
    qx, qy = ox - cx, oy - cy
    q = qx * qx + qy * qy - r * r
    if q <= 0.0:
        return 0.0
    b = qx * dx + qy * dy
    if b >= 0.0:
        return math.inf
    disc = b * b - q
    if disc < 0.0:
        return math.inf
    return -b - math.sqrt(disc)


@njit(cache=True, **NO_ALLOC)
def team_sense(
    w: WorldArrays,
    sensors: NDArray[np.float64],
    n: int,
    x: float,
    y: float,
    theta: float,
    key: np.uint64,
    counter: int,
    block: NDArray[np.float64],
    snap: NDArray[np.float64],
    radii: NDArray[np.float64],
    near: NDArray[np.int64],
    m: int,
    wdist: float,
) -> None:  # pragma: no cover - compiled
    """``sense_all`` with the discs of robots ``near[:m]`` (centres ``snap``) in the world.

    Each beam's true distance is the least of the world's and the discs'; the noise, ADC and
    dropout are then the single-robot sensors' own (:func:`~diffdrive.sim.sensing.beam_reading`).
    ``wdist`` is the distance [m] from ``(x, y)`` to the world's obstacles (0 if not known):
    a beam whose origin lies farther from them than its rays need casting
    (:func:`~diffdrive.sim.sensing.beam_far`) casts none into the world.
    """
    block[N_READINGS_AT] = n
    c, s = math.cos(theta), math.sin(theta)
    for i in range(n):
        kind = int(sensors[i, 0])
        mx, my, mth = sensors[i, 1], sensors[i, 2], sensors[i, 3]
        ox = x + c * mx - s * my
        oy = y + s * mx + c * my
        r, angle, flag = math.inf, mth, FLAG_NONE
        if kind == T_NEAREST:
            d, px, py = world_distance_kernel(w, ox, oy)
            for q in range(m):
                j = near[q]
                ex, ey = snap[j, 0] - ox, snap[j, 1] - oy
                dc = math.sqrt(ex * ex + ey * ey)
                dj = max(0.0, dc - radii[j])
                if dj < d:
                    d = dj
                    if dc > 0.0:
                        px, py = ox + ex * dj / dc, oy + ey * dj / dc
                    else:
                        px, py = ox, oy
            if d <= sensors[i, 5]:
                r = d
                angle = math.atan2(py - oy, px - ox) - theta
                flag = FLAG_VALID
        else:
            half, rays = sensors[i, 7], int(sensors[i, 8])
            heading = theta + mth
            noise = beam_noise(sensors, i, key, counter)
            far = beam_far(sensors, i, noise)
            # as ``_min_ray`` with each ray's direction computed once for the world and
            # the discs; the world is out of reach when it is farther from the robot's
            # centre than the origin's offset and ``far`` (with a margin for rounding)
            blocked = inside_kernel(w, ox, oy)
            out_of_reach = wdist - math.sqrt(mx * mx + my * my) > far * (1.0 + 1e-9) + 1e-9
            d = 0.0 if blocked else math.inf
            for jr in range(rays):
                off = 0.0 if rays == 1 else -half + 2.0 * half * jr / (rays - 1)
                dx, dy = math.cos(heading + off), math.sin(heading + off)
                if not (blocked or out_of_reach):
                    dw = ray_walk_dir_kernel(w, ox, oy, dx, dy, far)
                    if dw < d:
                        d = dw
                for q in range(m):
                    j = near[q]
                    dj = _ray_disc(ox, oy, dx, dy, snap[j, 0], snap[j, 1], radii[j])
                    if dj < d:
                        d = dj
            r, flag = beam_reading_with(sensors, i, d, noise, key, counter)
        base = READINGS_AT + READING_FIELDS * i
        block[base] = r
        block[base + 1] = angle
        block[base + 2] = mx
        block[base + 3] = my
        block[base + 4] = flag


@njit(cache=True, **NO_ALLOC)
def fill_team(
    team: NDArray[np.float64],
    i: int,
    leader: int,
    snap: NDArray[np.float64],
    trig: NDArray[np.float64],
    radii: NDArray[np.float64],
    recip: NDArray[np.float64],
    near: NDArray[np.int64],
    m: int,
    neighbour_range: float,
    nd: NDArray[np.float64],
    ni: NDArray[np.int64],
) -> None:  # pragma: no cover - compiled
    """Write robot ``i``'s team block (``team`` starts at ``team_at``) from the snapshot.

    ``trig[j]`` holds the cosine and sine of robot ``j``'s snapshot heading.
    """
    team[T_ID] = i
    team[T_RADIUS] = radii[i]
    team[T_V] = snap[i, 3]
    team[T_OMEGA] = snap[i, 4]
    if leader >= 0:
        team[T_HAS_LEADER] = 1.0
        for f in range(5):
            team[T_LEADER + f] = snap[leader, f]
    else:
        team[T_HAS_LEADER] = 0.0
    # the nearest MAX_NEIGHBOURS within range, nearest first (ties by index: stable)
    count = 0
    r2 = neighbour_range * neighbour_range
    for q in range(m):
        j = near[q]
        ex, ey = snap[j, 0] - snap[i, 0], snap[j, 1] - snap[i, 1]
        d2 = ex * ex + ey * ey
        if d2 > r2:
            continue
        if count < MAX_NEIGHBOURS:
            pos = count
            count += 1
        elif d2 < nd[count - 1] or (d2 == nd[count - 1] and j < ni[count - 1]):
            pos = count - 1
        else:
            continue
        while pos > 0 and (nd[pos - 1] > d2 or (nd[pos - 1] == d2 and ni[pos - 1] > j)):
            nd[pos] = nd[pos - 1]
            ni[pos] = ni[pos - 1]
            pos -= 1
        nd[pos] = d2
        ni[pos] = j
    team[T_N] = count
    for q in range(count):
        j = ni[q]
        b = T_NEIGHBOURS + NEIGHBOUR_FIELDS * q
        for f in range(5):
            team[b + f] = snap[j, f]
        team[b + 5] = radii[j]
        team[b + 6] = recip[j] if snap[j, 5] != 0.0 else 0.0
        team[b + 7] = trig[j, 0]
        team[b + 8] = trig[j, 1]


@njit(cache=True, inline="always", **NO_REFCOUNT)
def _law(
    slot: int,
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    obs: NDArray[np.float64],
    dt: float,
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    if slot == 0:
        return law_step0(cparams, cstate, obs, dt)
    if slot == 1:
        return law_step1(cparams, cstate, obs, dt)
    if slot == 2:
        return law_step2(cparams, cstate, obs, dt)
    return law_step3(cparams, cstate, obs, dt)


@njit(**_OPTIONS)
def robots_phase(
    k: int,
    record: bool,
    dt: float,
    control_every: int,
    neighbour_range: float,
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    slots: NDArray[np.int64],
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goals: NDArray[np.float64],
    keys: NDArray[np.uint64],
    leaders: NDArray[np.int64],
    recip: NDArray[np.float64],
    sensors: NDArray[np.float64],
    n_sensors: NDArray[np.int64],
    reach: NDArray[np.float64],
    w: WorldArrays,
    obs: NDArray[np.float64],
    events: NDArray[np.float64],
    robot_clearance: NDArray[np.float64],
    rec: NDArray[np.float64],
    rows: NDArray[np.int64],
    snap: NDArray[np.float64],
    radii: NDArray[np.float64],
    h: float,
    s_cells: NDArray[np.int64],
    s_start: NDArray[np.int64],
    s_items: NDArray[np.int64],
    scratch: NDArray[np.float64],
    iscratch: NDArray[np.int64],
) -> None:  # pragma: no cover - compiled
    """Phases 1 and 2 of a sample step ``k``: each running robot's control, row, plant step.

    Sense, team block and law; a row if ``record``; the plant step.

    Each robot reads only its own state and the sample snapshot (the others' poses and
    commands of the sample, :mod:`diffdrive.multi.loop`) and writes only its own rows, so
    the robots are cut into ``C = (iscratch.shape[0] - 1) // 2`` blocks of consecutive
    indices, each with its own query and sort scratch (rows ``1 + 2 c`` and ``2 + 2 c`` of
    ``iscratch``, row ``N + c`` of ``scratch``); the blocks run in parallel in
    ``run_world_parallel``'s copy and one after the other otherwise, with the same results.
    """
    n = st.shape[0]
    chunks = (iscratch.shape[0] - 1) // 2
    table = scratch[:n]
    for c in prange(chunks):
        near = iscratch[1 + 2 * c]
        ni = iscratch[2 + 2 * c]
        nd = scratch[n + c, 0:MAX_NEIGHBOURS]
        for i in range(c * n // chunks, (c + 1) * n // chunks):
            if st[i, K.S_STATUS] != K.STATUS_RUNNING:
                continue
            _control(
                i,
                k,
                dt,
                control_every,
                neighbour_range,
                st,
                p,
                slots,
                cparams,
                cstate,
                goals,
                keys,
                leaders,
                recip,
                sensors,
                n_sensors,
                reach,
                w,
                obs,
                events,
                robot_clearance,
                table,
                radii,
                h,
                s_cells,
                s_start,
                s_items,
                near,
                nd,
                ni,
            )
            if record and rows[i] < rec.shape[1]:
                record_row(st[i], rec[i], rows[i], obs[i])
                rows[i] += 1
            plant_step(st[i], p[i], k, keys[i])


@njit(cache=True, inline="always", **NO_REFCOUNT)
def _control(
    i: int,
    k: int,
    dt: float,
    control_every: int,
    neighbour_range: float,
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    slots: NDArray[np.int64],
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goals: NDArray[np.float64],
    keys: NDArray[np.uint64],
    leaders: NDArray[np.int64],
    recip: NDArray[np.float64],
    sensors: NDArray[np.float64],
    n_sensors: NDArray[np.int64],
    reach: NDArray[np.float64],
    w: WorldArrays,
    obs: NDArray[np.float64],
    events: NDArray[np.float64],
    robot_clearance: NDArray[np.float64],
    table: NDArray[np.float64],
    radii: NDArray[np.float64],
    h: float,
    s_cells: NDArray[np.int64],
    s_start: NDArray[np.int64],
    s_items: NDArray[np.int64],
    near: NDArray[np.int64],
    nd: NDArray[np.float64],
    ni: NDArray[np.int64],
) -> None:  # pragma: no cover - compiled
    """Robot ``i``'s control sample at step ``k``: sense, team block, law, command.

    ``table`` is ``scratch[:N]`` (the snapshot in columns 0..5, its headings' cosines and
    sines in 12..13, the distances to the world in 14; see ``run_world``).
    """
    snap = table[:, 0:6]
    trig = table[:, 12:14]
    m = grid_query(snap, h, s_cells, s_start, s_items, snap[i, 0], snap[i, 1], reach[i], i, near)
    gap = math.inf
    for q in range(m):
        j = near[q]
        ex, ey = snap[j, 0] - snap[i, 0], snap[j, 1] - snap[i, 1]
        gap = min(gap, math.sqrt(ex * ex + ey * ey) - radii[i] - radii[j])
    if gap < robot_clearance[i]:
        robot_clearance[i] = gap
    if gap < st[i, K.S_MINCLR]:
        st[i, K.S_MINCLR] = gap
    o = obs[i]
    block = o[OBS_HEADER:]
    ns = n_sensors[i]
    if ns > 0:
        team_sense(
            w,
            sensors[i],
            ns,
            st[i, K.S_X],
            st[i, K.S_Y],
            st[i, K.S_TH],
            keys[i],
            K.SENSE_COUNTER + k * 128,
            block,
            snap,
            radii,
            near,
            m,
            table[i, 14],
        )
    sample_odometry(st[i], p[i])
    x, y, th = feedback_pose(st[i], p[i])
    fill_header(o, k * dt, x, y, th, goals[i])
    at = OBS_HEADER + READINGS_AT + READING_FIELDS * int(o[OBS_HEADER])
    fill_team(o[at:], i, leaders[i], snap, trig, radii, recip, near, m, neighbour_range, nd, ni)
    v, om, mode = _law(slots[i], cparams[i], cstate[i], o, dt * control_every)
    set_command(st[i], p[i], v, om)
    note_mode(st[i], events[i], k * dt, float(mode))


@njit(**_OPTIONS)
def run_world(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    slots: NDArray[np.int64],
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    keys: NDArray[np.uint64],
    leaders: NDArray[np.int64],
    recip: NDArray[np.float64],
    sensors: NDArray[np.float64],
    n_sensors: NDArray[np.int64],
    reach: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    record_every: int,
    stop_on_contact: int,
    neighbour_range: float,
    w: WorldArrays,
    obs: NDArray[np.float64],
    rec: NDArray[np.float64],
    rows: NDArray[np.int64],
    events: NDArray[np.float64],
    contacts: NDArray[np.float64],
    counts: NDArray[np.int64],
    robot_clearance: NDArray[np.float64],
    scratch: NDArray[np.float64],
    iscratch: NDArray[np.int64],
    grid_c: NDArray[np.int64],
    grid_s: NDArray[np.int64],
    h: NDArray[np.float64],
) -> None:  # pragma: no cover - compiled
    """Run one team world from rest to the end (see the module docstring).

    ``scratch`` is ``(N + C, 15)`` floats: in rows ``< N``, columns 0..5 the sample snapshot
    ``x, y, theta, v, omega, running``, 6..7 the positions of the step grid, 8 the step's
    clearance, 9 the radius, 10..11 the positions a step before, 12..13 the cosine and sine
    of the snapshot's heading, 14 the distance from the robot's centre to the world (at its
    position now, for the sensors); row ``N + c`` the neighbour
    sort's distances of block ``c`` (see :func:`robots_phase`; ``C = 1`` for a serial run).
    ``iscratch`` is ``(1 + 2 C, max(N, MAX_NEIGHBOURS))`` int64: row 0 the robot a step's
    contact is with (-1 none), rows ``1 + 2 c`` a query's output and ``2 + 2 c`` the
    neighbour sort's indices (row 1 also the step's contact queries).
    ``grid_c`` / ``grid_s`` are each ``4 N + B + 1`` int64: cells (2 N), bucket, start,
    items. ``h`` holds the two
    cell sizes. ``counts[0]`` counts contacts (logged in ``contacts`` as ``(t, i, j)``).
    """
    n = st.shape[0]
    dt = p[0, K.P_DT]
    nb = grid_c.shape[0] - 4 * n - 1
    snap = scratch[:n, 0:6]
    trig = scratch[:n, 12:14]
    pos = scratch[:n, 6:8]
    clr = scratch[:n, 8]
    radii = scratch[:n, 9]
    prev = scratch[:n, 10:12]
    other = iscratch[0]
    near = iscratch[1]
    c_cells = grid_c[0 : 2 * n].reshape((n, 2))
    c_bucket = grid_c[2 * n : 3 * n]
    c_start = grid_c[3 * n : 3 * n + nb + 1]
    c_items = grid_c[3 * n + nb + 1 : 4 * n + nb + 1]
    s_cells = grid_s[0 : 2 * n].reshape((n, 2))
    s_bucket = grid_s[2 * n : 3 * n]
    s_start = grid_s[3 * n : 3 * n + nb + 1]
    s_items = grid_s[3 * n + nb + 1 : 4 * n + nb + 1]
    rmax = 0.0
    for i in range(n):
        init_state(st[i], starts[i])
        obs[i, OBS_HEADER] = 0.0
        cstate[i, :] = 0.0
        rows[i] = 0
        radii[i] = p[i, K.P_RADIUS]
        rmax = max(rmax, radii[i])
        robot_clearance[i] = math.inf
        pos[i, 0] = st[i, K.S_X]
        pos[i, 1] = st[i, K.S_Y]
        scratch[i, 14] = team_clearance(w, pos[i, 0], pos[i, 1])
        trig[i, 0] = math.cos(st[i, K.S_TH])
        trig[i, 1] = math.sin(st[i, K.S_TH])
    scratch[n:, :] = 0.0
    counts[0] = 0
    k = 0
    running = n
    next_record = 0
    while k < n_steps and running > 0:
        sample = control_every == 1 or k % control_every == 0
        if sample:
            for i in range(n):
                snap[i, 0] = st[i, K.S_X]
                snap[i, 1] = st[i, K.S_Y]
                snap[i, 2] = st[i, K.S_TH]
                on = st[i, K.S_STATUS] == K.STATUS_RUNNING
                snap[i, 3] = st[i, K.S_V] if on else 0.0
                snap[i, 4] = st[i, K.S_OM] if on else 0.0
                snap[i, 5] = 1.0 if on else 0.0
            grid_build(snap, h[1], s_cells, s_bucket, s_start, s_items)
        record = k == next_record
        if record:
            next_record += record_every
        if not sample:
            # the plant steps between samples are not worth a parallel launch
            for i in range(n):
                if st[i, K.S_STATUS] == K.STATUS_RUNNING:
                    if record and rows[i] < rec.shape[1]:
                        record_row(st[i], rec[i], rows[i], obs[i])
                        rows[i] += 1
                    plant_step(st[i], p[i], k, keys[i])
        else:
            robots_phase(
                k,
                record,
                dt,
                control_every,
                neighbour_range,
                st,
                p,
                slots,
                cparams,
                cstate,
                goals,
                keys,
                leaders,
                recip,
                sensors,
                n_sensors,
                reach,
                w,
                obs,
                events,
                robot_clearance,
                rec,
                rows,
                snap,
                radii,
                h[1],
                s_cells,
                s_start,
                s_items,
                scratch,
                iscratch,
            )
        k += 1
        for i in range(n):
            prev[i, 0] = pos[i, 0]
            prev[i, 1] = pos[i, 1]
            pos[i, 0] = st[i, K.S_X]
            pos[i, 1] = st[i, K.S_Y]
        if n > 1:
            grid_build(pos, h[0], c_cells, c_bucket, c_start, c_items)
        # clearances first, for every robot; contacts and statuses after, so the order
        # does not matter
        clearance_phase(
            control_every == 1 or k % control_every == 0,
            st,
            w,
            pos,
            radii,
            rmax,
            h[0],
            c_cells,
            c_start,
            c_items,
            robot_clearance,
            scratch,
            iscratch,
        )
        for i in range(n):
            if other[i] >= 0:  # touching another: log the contacts that start now
                _log_contacts(
                    i,
                    k * dt,
                    st,
                    pos,
                    prev,
                    radii,
                    rmax,
                    h[0],
                    c_cells,
                    c_start,
                    c_items,
                    near,
                    contacts,
                    counts,
                )
        for i in range(n):
            if st[i, K.S_STATUS] != K.STATUS_RUNNING:
                continue
            c = clr[i]
            if c < st[i, K.S_MINCLR]:
                st[i, K.S_MINCLR] = c
            if c <= 0.0 and (other[i] < 0 or stop_on_contact != 0):
                st[i, K.S_STATUS] = K.STATUS_COLLIDED
                running -= 1
                continue
            reached = check_goal(st[i], p[i], goals[i])
            if st[i, K.S_STATUS] != K.STATUS_RUNNING:
                running -= 1
                continue
            if reached and p[i, K.P_STOP] != 0.0:
                st[i, K.S_STATUS] = K.STATUS_GOAL
                running -= 1
    for i in range(n):
        rows[i] = finish(st[i], n_steps, k, rec[i], rows[i], obs[i])


@njit(**_OPTIONS)
def clearance_phase(
    sample_next: bool,
    st: NDArray[np.float64],
    w: WorldArrays,
    pos: NDArray[np.float64],
    radii: NDArray[np.float64],
    rmax: float,
    h: float,
    c_cells: NDArray[np.int64],
    c_start: NDArray[np.int64],
    c_items: NDArray[np.int64],
    robot_clearance: NDArray[np.float64],
    scratch: NDArray[np.float64],
    iscratch: NDArray[np.int64],
) -> None:  # pragma: no cover - compiled
    """Phase 3's clearances: each running robot's to the world and the others (step grid).

    Writes ``scratch[i, 8]`` (the clearance), ``scratch[i, 14]`` (the distance to the
    world), ``iscratch[0, i]`` (the robot it touches, the nearest of those, or -1) and
    lowers ``robot_clearance[i]``; before a control sample (``sample_next``) every robot's
    heading cosine and sine for the snapshot (``scratch[i, 12:14]``: no robot moves before
    it); in blocks as :func:`robots_phase` (in parallel in ``run_world_parallel``'s copy).
    """
    n = st.shape[0]
    chunks = (iscratch.shape[0] - 1) // 2
    other = iscratch[0]
    for c in prange(chunks):
        near = iscratch[1 + 2 * c]
        for i in range(c * n // chunks, (c + 1) * n // chunks):
            other[i] = -1
            if sample_next:
                scratch[i, 12] = math.cos(st[i, K.S_TH])
                scratch[i, 13] = math.sin(st[i, K.S_TH])
            if st[i, K.S_STATUS] != K.STATUS_RUNNING:
                continue
            x, y = pos[i, 0], pos[i, 1]
            wd = team_clearance(w, x, y)
            scratch[i, 14] = wd
            cl = wd - radii[i]
            if n > 1:
                m = grid_query(
                    pos, h, c_cells, c_start, c_items, x, y, radii[i] + rmax + WATCH, i, near
                )
                best = math.inf
                for q in range(m):
                    j = near[q]
                    ex, ey = pos[j, 0] - x, pos[j, 1] - y
                    gap = math.sqrt(ex * ex + ey * ey) - radii[i] - radii[j]
                    if gap < best:
                        best = gap
                        if gap <= 0.0:
                            other[i] = j
                if best < robot_clearance[i]:
                    robot_clearance[i] = best
                if best < cl:
                    cl = best
            scratch[i, 8] = cl


@njit(cache=True, **NO_ALLOC)
def _log_contacts(
    i: int,
    t: float,
    st: NDArray[np.float64],
    pos: NDArray[np.float64],
    prev: NDArray[np.float64],
    radii: NDArray[np.float64],
    rmax: float,
    h: float,
    c_cells: NDArray[np.int64],
    c_start: NDArray[np.int64],
    c_items: NDArray[np.int64],
    near: NDArray[np.int64],
    contacts: NDArray[np.float64],
    counts: NDArray[np.int64],
) -> None:  # pragma: no cover - compiled
    """Log the contacts of running robot ``i`` that start at ``t`` [s].

    Called before any status of the step is set. A pair's contact is logged once, by its
    lower running index, at the step it starts.
    """
    x, y = pos[i, 0], pos[i, 1]
    m = grid_query(pos, h, c_cells, c_start, c_items, x, y, radii[i] + rmax + WATCH, i, near)
    for q in range(m):
        j = near[q]
        ex, ey = pos[j, 0] - x, pos[j, 1] - y
        gap = math.sqrt(ex * ex + ey * ey) - radii[i] - radii[j]
        if gap <= 0.0 and (j > i or st[j, K.S_STATUS] != K.STATUS_RUNNING):
            fx, fy = prev[j, 0] - prev[i, 0], prev[j, 1] - prev[i, 1]
            if math.sqrt(fx * fx + fy * fy) - radii[i] - radii[j] > 0.0:
                _log_contact(contacts, counts, t, i, j)


@njit(cache=True, **NO_ALLOC)
def _log_contact(
    contacts: NDArray[np.float64], counts: NDArray[np.int64], t: float, i: int, j: int
) -> None:  # pragma: no cover - compiled
    """Log the start of the contact of robots ``i`` and ``j`` at ``t`` [s]."""
    c = counts[0]
    if c < contacts.shape[0]:
        contacts[c, 0] = t
        contacts[c, 1] = min(i, j)
        contacts[c, 2] = max(i, j)
    counts[0] = c + 1


@njit(parallel=True, **_OPTIONS)
def run_worlds(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    slots: NDArray[np.int64],
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    keys: NDArray[np.uint64],
    leaders: NDArray[np.int64],
    recip: NDArray[np.float64],
    sensors: NDArray[np.float64],
    n_sensors: NDArray[np.int64],
    reach: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    record_every: int,
    stop_on_contact: int,
    neighbour_range: float,
    w: WorldArrays,
    obs: NDArray[np.float64],
    rec: NDArray[np.float64],
    rows: NDArray[np.int64],
    events: NDArray[np.float64],
    contacts: NDArray[np.float64],
    counts: NDArray[np.int64],
    robot_clearance: NDArray[np.float64],
    scratch: NDArray[np.float64],
    iscratch: NDArray[np.int64],
    grid_c: NDArray[np.int64],
    grid_s: NDArray[np.int64],
    h: NDArray[np.float64],
) -> None:  # pragma: no cover - compiled
    """Run a batch of team worlds in parallel (a leading world axis on all but ``w``)."""
    for b in prange(st.shape[0]):
        run_world(
            st[b],
            p[b],
            slots[b],
            cparams[b],
            cstate[b],
            goals[b],
            starts[b],
            keys[b],
            leaders[b],
            recip[b],
            sensors[b],
            n_sensors[b],
            reach[b],
            n_steps,
            control_every,
            record_every,
            stop_on_contact,
            neighbour_range,
            w,
            obs[b],
            rec[b],
            rows[b],
            events[b],
            contacts[b],
            counts[b],
            robot_clearance[b],
            scratch[b],
            iscratch[b],
            grid_c[b],
            grid_s[b],
            h[b],
        )


class TeamLoop(NamedTuple):
    """The team loop compiled for one tuple of laws.

    ``run_world`` runs one world on the calling thread, ``run_world_parallel`` the same
    with each control sample's robots in parallel (:func:`robots_phase`; the same bits),
    ``run_worlds`` a batch of worlds in parallel, each on one thread.
    """

    run_world: Any
    run_world_parallel: Any
    run_worlds: Any


_COPIES: dict[tuple[Any, ...], TeamLoop] = {}
_NAMES: dict[str, dict[str, Any]] = {
    "team_sense": {"cache": True, **NO_ALLOC},
    "_law": {"cache": True, "inline": "always", "error_model": "numpy", **NO_REFCOUNT},
    "_control": {"cache": True, "inline": "always", **NO_REFCOUNT},
    "robots_phase": _OPTIONS,
    "clearance_phase": _OPTIONS,
    "run_world": _OPTIONS,
    "run_worlds": {"parallel": True, **_OPTIONS},
}
#: The parallel world's own copies (compiled with the names above bound as for ``run_world``).
_PARALLEL_NAMES: dict[str, tuple[str, dict[str, Any]]] = {
    "robots_phase": ("robots_phase_parallel", {"parallel": True, **_OPTIONS}),
    "clearance_phase": ("clearance_phase_parallel", {"parallel": True, **_OPTIONS}),
    "run_world": ("run_world_parallel", _OPTIONS),
}


def team_loop(steps: tuple[Any, ...], world: bool) -> TeamLoop:
    """The team loop compiled for the law steps ``steps`` (at most :data:`LAW_SLOTS`).

    As :func:`diffdrive.sim.kernel.specialised`: the same code with its own globals, cached
    under a name made of the laws' qualified names and source hashes.
    """
    if not 1 <= len(steps) <= LAW_SLOTS:
        raise ValueError(f"a team world runs 1 to {LAW_SLOTS} different laws, got {len(steps)}")
    key = (*steps, world)
    hit = _COPIES.get(key)
    if hit is not None:
        return hit
    parts = []
    for step in steps:
        py = step.py_func
        parts.append(
            f"{py.__module__}.{py.__qualname__}".replace(".", "_").replace("<", "").replace(">", "")
            + "_"
            + K._source_tag(py)
        )
    tag = "__".join(parts) + ("_w" if world else "_n")
    if len(tag) > _TAG_MAX:  # the cache's file names must stay within the file system's limit
        digest = hashlib.sha256(tag.encode()).hexdigest()[:16]
        tag = f"{tag[: _TAG_MAX - 17]}_{digest}"
    g = dict(globals())
    for s in range(LAW_SLOTS):
        g[f"law_step{s}"] = steps[s] if s < len(steps) else null_step
    g["team_clearance"] = world_clearance if world else no_clearance
    made: dict[str, Any] = {}

    def bind(into: dict[str, Any], name: str, as_name: str, options: dict[str, Any]) -> None:
        original = globals()[name]
        fn = types.FunctionType(original.py_func.__code__, into, name)
        fn.__qualname__ = f"{as_name}__{tag}"
        fn.__doc__ = original.py_func.__doc__
        dispatcher = njit(**options)(fn)
        into[name] = dispatcher
        made[as_name] = dispatcher

    for name, options in _NAMES.items():
        bind(g, name, name, options)
    gp = dict(g)  # the parallel world: the same law and sensing copies, its own two
    for name, (as_name, options) in _PARALLEL_NAMES.items():
        bind(gp, name, as_name, options)
    out = TeamLoop(made["run_world"], made["run_world_parallel"], made["run_worlds"])
    _COPIES[key] = out
    return out

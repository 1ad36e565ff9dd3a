"""The compiled simulation loop.

One robot's whole state is a flat float64 array (layout ``S_*`` below) and its fixed
parameters another (``P_*``), so the same scalar code runs one robot or a batch
(``prange`` over robots). Per plant step: control (at the controller's sample, zero-order
hold) -> wheel loop and motors (dynamic model) -> wheels -> encoders -> pose -> record.

Randomness is counter-based (SplitMix64 of the run's key and a per-step counter), so a run
is reproducible bit for bit whether it runs alone, in a batch, or in pieces from Python.

The loop functions (``advance``, ``run_one``, ``run_batch``) are written once and compiled
once per law (:func:`specialised`): their global ``law_step`` is bound to the law's compiled
step, ``law_sense`` / ``law_clearance`` to sensing and the world query, and ``law_estimate``
/ ``law_estimate_init`` / ``law_record_estimate`` to the pose filter, or each to a stub when a
scenario has no sensors, no obstacles or no filter. Each copy is cached under its own name, so a run
compiles only the law and the features it uses, and a law from outside the package is
inlined like a built-in one.
"""

from __future__ import annotations

import hashlib
import inspect
import math
import types
from typing import Any, NamedTuple

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from .._jit import NO_REFCOUNT, WITH_REFCOUNT
from ..angles import wrap_angle
from ..controllers.wheel_pi import wheel_pi_step
from ..encoders import carry_ticks
from ..estimation.filters import estimator_init, estimator_step, record_estimate
from ..kinematics import step_pose
from ..observation import (
    O_GOAL_THETA,
    O_GOAL_X,
    O_GOAL_Y,
    O_HAS_GOAL_THETA,
    O_T,
    O_THETA,
    O_X,
    O_Y,
    OBS_HEADER,
    READING_FIELDS,
    READINGS_AT,
)
from ..odometry import odometry_increment
from ..world.queries import world_distance_kernel
from ..world.world import WorldArrays
from .noise import uniform
from .sensing import sense_all

# --- state layout -------------------------------------------------------------------------
S_X, S_Y, S_TH = 0, 1, 2  # true pose
S_XO, S_YO, S_THO = 3, 4, 5  # odometry pose
S_WL, S_WR = 6, 7  # wheel speeds [rad/s]
S_IL, S_IR = 8, 9  # motor currents [A]
S_EL, S_ER = 10, 11  # encoder positions [ticks, real]
S_NL, S_NR = 12, 13  # ticks counted since the last sample (as the encoder reports them)
S_V, S_OM = 14, 15  # held command
S_PWL, S_PWR = 16, 17  # PWM duty
S_REFL, S_REFR = 18, 19  # wheel-speed references [rad/s]
S_PATH = 20  # path length [m]
S_T = 21  # time [s]
S_MINCLR = 22  # smallest clearance seen [m] (inf without obstacles)
S_STATUS = 23  # 0 running, 1 goal reached, 2 collided, 3 timed out, 4 invalid command
S_TGOAL = 24  # first time the goal was reached (nan if never)
S_MODE = 25  # current controller mode
S_NSWITCH = 26  # mode switches
S_SAMPLE_TL, S_SAMPLE_TR = 27, 28  # ticks of the last sample (signed, for odometry)
S_WHEEL_LOOP = 32  # 32..39: the two wheel loops' states (left, then right), 4 floats each
STATE_SIZE = 40

# --- parameter layout ---------------------------------------------------------------------
P_R, P_SEP, P_RL, P_RR, P_TPR, P_ENC, P_MODEL, P_DT, P_INTEG = 0, 1, 2, 3, 4, 5, 6, 7, 8
P_SLIP, P_MISS, P_KP, P_SUPPLY, P_GEAR = 9, 10, 11, 12, 13
P_AD = 14  # 14..17: motor Ad row-major
P_BD = 18  # 18..19: motor Bd
P_GTOL, P_HTOL, P_ODOM, P_FEEDBACK, P_RADIUS, P_DCGAIN, P_STOP = 20, 21, 22, 23, 24, 25, 26
P_WLOOP = 27  # wheel loop: 0 feed-forward + P, 1 firmware PI (per sample), 2 eq 4.2 (per step)
P_CTRL_DT = 28  # controller sample time [s]
P_TICKS_PER_RAD, P_INV_R, P_INV_SEP = 29, 30, 31  # derived: N / (2 pi), 1 / R, 1 / L
P_WPARAMS = 32  # 32..63: the wheel loop's packed parameters (``wheel_pi.wheel_pi_step``)
P_WMAX = 64  # the kinematic model's wheel-speed limit [rad/s] (inf: none)
PARAM_SIZE = 65
WHEEL_P, WHEEL_FIRMWARE, WHEEL_CONTINUOUS = 0, 1, 2

STATUS_RUNNING, STATUS_GOAL, STATUS_COLLIDED, STATUS_TIMEOUT, STATUS_INVALID = 0, 1, 2, 3, 4

#: Options of the loop functions (``advance``, ``run_one``, ``run_batch``): no reference
#: counting, see :mod:`diffdrive._jit` (more than halves the time per step, bench/RESULTS.md).
_LOOP_OPTIONS: dict[str, Any] = {"cache": True, "error_model": "numpy", **NO_REFCOUNT}
#: The parts of a plant step that every loop copy calls (``set_command``, ``sample_odometry``,
#: ``plant_step``, ``check_goal``; the team loop and the Gymnasium kernel call them too):
#: compiled once, as functions of their own, and cached, rather than inlined by numba into
#: each copy, where its inliner would type and lower their bodies again for every law (about
#: 1.3 s of the 2.9 s a copy took to compile). ``forceinline`` marks the compiled function
#: for LLVM to inline at its call sites (from the cache too: numba keeps each function's IR
#: for linking), so the loop runs as fast as with numba's inlining, and computes the same.
_STEP_OPTIONS: dict[str, Any] = {**_LOOP_OPTIONS, "forceinline": True}

# recorded columns
REC_COLUMNS = (
    "t",
    "x",
    "y",
    "theta",
    "x_odom",
    "y_odom",
    "theta_odom",
    "v",
    "omega",
    "wheel_left",
    "wheel_right",
    "pwm_left",
    "pwm_right",
    "mode",
)
N_REC = len(REC_COLUMNS)  # then one column per range reading: range_0, range_1, ...
SENSE_COUNTER = 1 << 40  # counter space of the sensor noise (the plant uses k * 16 + ...)
MISS_COUNTER = 1 << 41  # missed-tick stream keys, steps with > 4 edges (< 2^42 for 2^33 steps)
MAX_EVENTS = 4096


@njit(cache=True, inline="always", error_model="numpy")
def _pwm(volts: float, supply: float) -> float:  # pragma: no cover - compiled
    duty = math.floor(volts / supply * 255.0 + 0.5)
    if duty > 255.0:
        return 255.0
    if duty < -255.0:
        return -255.0
    return duty


@njit(cache=True, inline="always", error_model="numpy")
def firmware_wheel_loop(
    st: NDArray[np.float64], p: NDArray[np.float64]
) -> None:  # pragma: no cover - compiled
    """The firmware's PI at a control sample: ticks per sample in, held PWM duty out.

    The reference is the new wheel-speed reference in ticks per sample; the measurement is the
    count of the sample just ended, as the encoder reported it (unsigned on one channel).
    """
    scale = p[P_TPR] * p[P_CTRL_DT] / (2.0 * math.pi)
    wp = p[P_WPARAMS:]
    for side in range(2):
        measured = st[S_SAMPLE_TL + side]
        if p[P_ENC] == 0.0:
            measured = abs(measured)
        ws = st[S_WHEEL_LOOP + 4 * side : S_WHEEL_LOOP + 4 * side + 4]
        out = wheel_pi_step(wp, ws, st[S_REFL + side] * scale, measured, 0.0)
        st[S_PWL + side] = float(int(out))  # analogWrite takes an integer duty


@njit(**_STEP_OPTIONS)
def set_command(
    st: NDArray[np.float64], p: NDArray[np.float64], v: float, omega: float
) -> None:  # pragma: no cover - compiled
    """Hold a new command and the wheel-speed references it implies (eq 4.5).

    With the firmware's wheel loop, its PI runs here too: it is sampled with the controller.
    """
    if not (math.isfinite(v) and math.isfinite(omega)):
        st[S_STATUS] = STATUS_INVALID
        v, omega = 0.0, 0.0
    st[S_V] = v
    st[S_OM] = omega
    half = 0.5 * p[P_SEP] * omega
    st[S_REFL] = (v - half) * p[P_INV_R]
    st[S_REFR] = (v + half) * p[P_INV_R]
    if p[P_MODEL] == 0.0:  # kinematic: the duty the motors would need (for the record)
        st[S_PWL] = _pwm(st[S_REFL] / p[P_DCGAIN], p[P_SUPPLY])
        st[S_PWR] = _pwm(st[S_REFR] / p[P_DCGAIN], p[P_SUPPLY])
    elif p[P_WLOOP] == WHEEL_FIRMWARE:
        firmware_wheel_loop(st, p)


@njit(**_STEP_OPTIONS)
def sample_odometry(
    st: NDArray[np.float64], p: NDArray[np.float64]
) -> None:  # pragma: no cover - compiled
    """Turn the ticks counted since the last sample into an odometry update."""
    nl, nr = st[S_NL], st[S_NR]
    if p[P_ENC] == 0.0:
        # single channel: the count has no sign. Take the direction the wheel is driven in:
        # the sign of its PWM duty (what the firmware knows), or of its reference at zero duty
        if st[S_PWL] < 0.0 or (st[S_PWL] == 0.0 and st[S_REFL] < 0.0):
            nl = -nl
        if st[S_PWR] < 0.0 or (st[S_PWR] == 0.0 and st[S_REFR] < 0.0):
            nr = -nr
    st[S_SAMPLE_TL] = nl
    st[S_SAMPLE_TR] = nr
    if nl == 0.0 and nr == 0.0:  # nothing moved: the update would add exact zeros
        return
    mpt = 2.0 * math.pi * p[P_R] / p[P_TPR]
    x, y, th = odometry_increment(
        st[S_XO], st[S_YO], st[S_THO], nl, nr, mpt, p[P_SEP], int(p[P_ODOM])
    )
    st[S_XO] = x
    st[S_YO] = y
    st[S_THO] = th
    st[S_NL] = 0.0
    st[S_NR] = 0.0


@njit(cache=True, inline="always", error_model="numpy")
def _encoder(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    idx_pos: int,
    idx_count: int,
    dangle: float,
    key: np.uint64,
    counter: int,
) -> None:  # pragma: no cover - compiled
    frac, n = carry_ticks(st[idx_pos], dangle * p[P_TICKS_PER_RAD])
    st[idx_pos] = frac
    if n == 0:
        return
    if p[P_MISS] > 0.0:
        # one independent draw per edge: the step's four counters for the first four edges,
        # then a stream of this encoder step's own (keyed from MISS_COUNTER + counter)
        sub = np.uint64(0)
        if abs(n) > 4:
            sub = np.uint64(uniform(key, MISS_COUNTER + counter) * 9007199254740992.0)
        kept = 0
        for j in range(abs(n)):
            u = uniform(key, counter + j) if j < 4 else uniform(sub, j)
            if u >= p[P_MISS]:
                kept += 1
        n = kept if n > 0 else -kept
    if p[P_ENC] == 0.0:
        st[idx_count] += abs(n)
    else:
        st[idx_count] += n


@njit(**_STEP_OPTIONS)
def plant_step(
    st: NDArray[np.float64], p: NDArray[np.float64], k: int, key: np.uint64
) -> None:  # pragma: no cover - compiled
    """Advance the plant one step ``dt`` under the held command (step index ``k``)."""
    dt = p[P_DT]
    if p[P_MODEL] == 0.0:  # kinematic: the wheels follow their references at once, up to
        lim = p[P_WMAX]  # the motor's top speed (min/max of a value inside is that value)
        wl = min(max(st[S_REFL], -lim), lim)
        wr = min(max(st[S_REFR], -lim), lim)
    else:  # dynamic: wheel loop -> PWM -> armature voltage -> motor
        for side in range(2):
            iw, ii, iref, ipwm = S_WL + side, S_IL + side, S_REFL + side, S_PWL + side
            ref = st[iref]
            loop = p[P_WLOOP]
            if loop == WHEEL_FIRMWARE:  # held since the last control sample
                duty = st[ipwm]
            elif loop == WHEEL_CONTINUOUS:  # eq 4.2 at the plant rate, volts out
                ws = st[S_WHEEL_LOOP + 4 * side : S_WHEEL_LOOP + 4 * side + 4]
                volts = wheel_pi_step(p[P_WPARAMS:], ws, ref, st[iw], dt)
                duty = _pwm(volts, p[P_SUPPLY])
            else:  # feed-forward from the motor's DC gain plus a proportional correction
                volts = ref / p[P_DCGAIN] + p[P_KP] * (ref - st[iw])
                duty = _pwm(volts, p[P_SUPPLY])
            st[ipwm] = duty
            ea = duty / 255.0 * p[P_SUPPLY]
            wm = st[iw] / p[P_GEAR]
            cur = st[ii]
            wm_new = p[P_AD] * wm + p[P_AD + 1] * cur + p[P_BD] * ea
            cur_new = p[P_AD + 2] * wm + p[P_AD + 3] * cur + p[P_BD + 1] * ea
            st[iw] = wm_new * p[P_GEAR]
            st[ii] = cur_new
        wl, wr = st[S_WL], st[S_WR]
    st[S_WL] = wl
    st[S_WR] = wr
    base = k * 16
    _encoder(st, p, S_EL, S_NL, wl * dt, key, base + 4)
    _encoder(st, p, S_ER, S_NR, wr * dt, key, base + 8)
    gl, gr = 1.0, 1.0
    if p[P_SLIP] > 0.0:
        gl = max(0.0, 1.0 - 2.0 * p[P_SLIP] * uniform(key, base))
        gr = max(0.0, 1.0 - 2.0 * p[P_SLIP] * uniform(key, base + 1))
    sl = gl * p[P_RL] * wl
    sr = gr * p[P_RR] * wr
    v = 0.5 * (sl + sr)
    omega = (sr - sl) * p[P_INV_SEP]
    x0, y0 = st[S_X], st[S_Y]
    x, y, th = step_pose(x0, y0, st[S_TH], v, omega, dt, int(p[P_INTEG]))
    st[S_X] = x
    st[S_Y] = y
    st[S_TH] = th
    st[S_PATH] += math.sqrt((x - x0) * (x - x0) + (y - y0) * (y - y0))
    st[S_T] = (k + 1) * dt


@njit(**_STEP_OPTIONS)
def check_goal(
    st: NDArray[np.float64], p: NDArray[np.float64], goal: NDArray[np.float64]
) -> bool:  # pragma: no cover - compiled
    """Record the first time the goal is reached; return whether it is reached now."""
    dx, dy = goal[0] - st[S_X], goal[1] - st[S_Y]
    ok = dx * dx + dy * dy <= p[P_GTOL] * p[P_GTOL]
    if ok and goal[3] != 0.0 and math.isfinite(p[P_HTOL]):
        ok = abs(wrap_angle(st[S_TH] - goal[2])) <= p[P_HTOL]
    if ok and math.isnan(st[S_TGOAL]):
        st[S_TGOAL] = st[S_T]
    return ok


@njit(cache=True, error_model="numpy")
def record_row(
    st: NDArray[np.float64], rec: NDArray[np.float64], row: int, obs: NDArray[np.float64]
) -> None:  # pragma: no cover - compiled
    """Write the recorded columns (``REC_COLUMNS``, then the ranges) into ``rec[row]``."""
    rec[row, 0] = st[S_T]
    rec[row, 1] = st[S_X]
    rec[row, 2] = st[S_Y]
    rec[row, 3] = st[S_TH]
    rec[row, 4] = st[S_XO]
    rec[row, 5] = st[S_YO]
    rec[row, 6] = st[S_THO]
    rec[row, 7] = st[S_V]
    rec[row, 8] = st[S_OM]
    rec[row, 9] = st[S_WL]
    rec[row, 10] = st[S_WR]
    rec[row, 11] = st[S_PWL]
    rec[row, 12] = st[S_PWR]
    rec[row, 13] = st[S_MODE]
    for i in range(rec.shape[1] - N_REC):
        rec[row, N_REC + i] = obs[OBS_HEADER + READINGS_AT + READING_FIELDS * i]


@njit(cache=True, error_model="numpy")
def record_rows(
    st: NDArray[np.float64], rec: NDArray[np.float64], row: int, obs: NDArray[np.float64]
) -> None:  # pragma: no cover - compiled
    """``record_row`` for every robot of a batch: robot ``i``'s row ``row`` of ``rec[i]``."""
    for i in range(st.shape[0]):
        record_row(st[i], rec[i], row, obs[i])


@njit(cache=True, error_model="numpy")
def init_state(
    st: NDArray[np.float64], start: NDArray[np.float64]
) -> None:  # pragma: no cover - compiled
    """Put a robot at rest at ``start`` with its odometry agreeing."""
    st[:] = 0.0
    st[S_X] = start[0]
    st[S_Y] = start[1]
    st[S_TH] = start[2]
    st[S_XO] = start[0]
    st[S_YO] = start[1]
    st[S_THO] = start[2]
    st[S_MINCLR] = math.inf
    st[S_TGOAL] = math.nan


@njit(cache=True, error_model="numpy", **WITH_REFCOUNT)
def null_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """The step of the loop copy that runs no law (a Python controller holds the command)."""
    return math.nan, math.nan, 0


@njit(cache=True, inline="always", error_model="numpy")
def no_sense(
    w: WorldArrays,
    sensors: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    key: np.uint64,
    counter: int,
    block: NDArray[np.float64],
) -> None:  # pragma: no cover - compiled
    """Sensing of a scenario without sensors: nothing."""
    return


@njit(cache=True, inline="always", error_model="numpy")
def no_clearance(w: WorldArrays, x: float, y: float) -> float:  # pragma: no cover - compiled
    """Distance to the obstacles of an empty world."""
    return math.inf


@njit(cache=True, error_model="numpy", **NO_REFCOUNT)
def world_clearance(w: WorldArrays, x: float, y: float) -> float:  # pragma: no cover - compiled
    """Distance from ``(x, y)`` to the nearest obstacle or wall [m]."""
    return world_distance_kernel(w, x, y)[0]


@njit(cache=True, inline="always", error_model="numpy")
def no_estimate(
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    tl: float,
    tr: float,
    x: float,
    y: float,
    th: float,
    key: np.uint64,
    k: int,
) -> None:  # pragma: no cover - compiled
    """The filter step of a scenario without a pose filter: nothing."""
    return


@njit(cache=True, inline="always", error_model="numpy")
def no_estimate_init(
    est: NDArray[np.float64], ep: NDArray[np.float64], key: np.uint64
) -> None:  # pragma: no cover - compiled
    """The filter start of a scenario without a pose filter: nothing."""
    return


@njit(cache=True, inline="always", error_model="numpy")
def no_record_estimate(
    est: NDArray[np.float64], erec: NDArray[np.float64], row: int
) -> None:  # pragma: no cover - compiled
    """The filter record of a scenario without a pose filter: nothing."""
    return


# the loop copies' bindings (see ``specialised``): a law's step, sensing, the world query,
# the pose filter
law_step = null_step
law_sense = sense_all
law_clearance = world_clearance
law_estimate = estimator_step
law_estimate_init = estimator_init
law_record_estimate = record_estimate


@njit(cache=True, inline="always", error_model="numpy")
def fill_header(
    obs: NDArray[np.float64], t: float, x: float, y: float, th: float, goal: NDArray[np.float64]
) -> None:  # pragma: no cover - compiled
    """Write the time, the pose fed to the law and the goal into the observation header."""
    obs[O_T] = t
    obs[O_X] = x
    obs[O_Y] = y
    obs[O_THETA] = th
    obs[O_GOAL_X] = goal[0]
    obs[O_GOAL_Y] = goal[1]
    obs[O_GOAL_THETA] = goal[2]
    obs[O_HAS_GOAL_THETA] = goal[3]


@njit(cache=True, inline="always", error_model="numpy")
def note_mode(
    st: NDArray[np.float64], events: NDArray[np.float64], t: float, mode: float
) -> None:  # pragma: no cover - compiled
    """Record a change of the law's mode as an event ``(t, from, to)``."""
    if mode != st[S_MODE]:
        ne = int(st[S_NSWITCH])
        if ne < events.shape[0]:
            events[ne, 0] = t
            events[ne, 1] = st[S_MODE]
            events[ne, 2] = mode
        st[S_NSWITCH] = ne + 1
        st[S_MODE] = mode


@njit(cache=True, inline="always", error_model="numpy")
def feedback_pose(
    st: NDArray[np.float64], p: NDArray[np.float64]
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """The pose the controller is fed: the true one or odometry's."""
    if p[P_FEEDBACK] == 0.0:
        return st[S_X], st[S_Y], st[S_TH]
    return st[S_XO], st[S_YO], st[S_THO]


@njit(cache=True, inline="always", error_model="numpy")
def take_sample(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    k: int,
    key: np.uint64,
    w: WorldArrays,
    sensors: NDArray[np.float64],
    block: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """A control sample at step ``k``: readings, odometry, the filter; the pose to drive on.

    The readings go into the observation's readings ``block``; the odometry integrates the
    ticks since the last sample and the filter (with ``ep`` not empty) steps on them; the
    pose returned is the truth, the odometry's or the filter's estimate (``P_FEEDBACK``).
    """
    if sensors.shape[0] > 0:
        law_sense(w, sensors, st[S_X], st[S_Y], st[S_TH], key, SENSE_COUNTER + k * 128, block)
    sample_odometry(st, p)
    if ep.shape[0] > 0:  # --- estimation: the filter steps on the sample's ticks
        law_estimate(est, ep, st[S_SAMPLE_TL], st[S_SAMPLE_TR], st[S_X], st[S_Y], st[S_TH], key, k)
    x, y, th = feedback_pose(st, p)
    if p[P_FEEDBACK] == 2.0:  # --- estimation: drive on the filter's estimate
        x, y, th = est[0], est[1], est[2]
    return x, y, th


@njit(**_LOOP_OPTIONS)
def advance(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    run_law: int,
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goal: NDArray[np.float64],
    k0: int,
    k1: int,
    control_every: int,
    record_every: int,
    key: np.uint64,
    rec: NDArray[np.float64],
    row: int,
    events: NDArray[np.float64],
    w: WorldArrays,
    sensors: NDArray[np.float64],
    obs: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    erec: NDArray[np.float64],
) -> tuple[int, int]:  # pragma: no cover - compiled
    """Run plant steps ``k0 .. k1 - 1``; return ``(next step, next record row)``.

    With ``run_law`` the bound law runs at every sample boundary. Without, the caller has set
    the command (a Python controller) and ``k1 - k0`` must not cross a sample boundary. Rows
    are recorded every ``record_every`` steps (``rec`` may have zero rows: then nothing is
    recorded). Stops early when the run ends.

    With a pose filter (``ep`` not empty: :mod:`diffdrive.estimation`), the filter state
    ``est`` steps at every sample after the odometry, ``P_FEEDBACK = 2`` drives on its
    estimate, and ``erec`` gets its record next to ``rec``'s rows.
    """
    n_rows = rec.shape[0]
    k = k0
    dt = p[P_DT]
    block = obs[OBS_HEADER:]
    next_record = k0 + (-k0) % record_every  # the first multiple of record_every >= k0
    while k < k1:
        if run_law != 0 and (control_every == 1 or k % control_every == 0):
            x, y, th = take_sample(st, p, k, key, w, sensors, block, est, ep)
            fill_header(obs, k * dt, x, y, th, goal)
            v, om, mode = law_step(cparams, cstate, obs, dt * control_every)
            set_command(st, p, v, om)
            note_mode(st, events, k * dt, float(mode))
        if k == next_record:
            next_record += record_every
            if row < n_rows:
                record_row(st, rec, row, obs)
                if ep.shape[0] > 0:
                    law_record_estimate(est, erec, row)
                row += 1
        plant_step(st, p, k, key)
        k += 1
        clearance = law_clearance(w, st[S_X], st[S_Y]) - p[P_RADIUS]
        if clearance < st[S_MINCLR]:
            st[S_MINCLR] = clearance
        if clearance <= 0.0:
            st[S_STATUS] = STATUS_COLLIDED
            break
        reached = check_goal(st, p, goal)
        if st[S_STATUS] != STATUS_RUNNING:
            break
        if reached and p[P_STOP] != 0.0:
            st[S_STATUS] = STATUS_GOAL
            break
    return k, row


@njit(**_LOOP_OPTIONS)
def python_sample(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    goal: NDArray[np.float64],
    k0: int,
    k1: int,
    record_every: int,
    key: np.uint64,
    rec: NDArray[np.float64],
    row: int,
    events: NDArray[np.float64],
    w: WorldArrays,
    sensors: NDArray[np.float64],
    obs: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    erec: NDArray[np.float64],
    v: float,
    omega: float,
    mode: float,
    pose: NDArray[np.float64],
    n_steps: int,
) -> tuple[int, int]:  # pragma: no cover - compiled
    """One control period of a Python controller's run, in one compiled call.

    Holds the command ``(v, omega, mode)`` the controller gave at step ``k0`` (the first call
    passes ``k1 = k0`` and only samples), runs the plant to ``k1``, and, if the run goes on,
    takes the next sample as :func:`advance` does with a law: sensing into the observation's
    readings block, odometry, the filter; the pose the controller is fed goes into ``pose``.
    Returns ``(next step, next record row)``.
    """
    dt = p[P_DT]
    if k1 > k0:
        set_command(st, p, v, omega)
        note_mode(st, events, k0 * dt, mode)
        k0, row = advance(
            st, p, 0, pose, pose, goal, k0, k1, 1, record_every, key, rec, row, events,
            w, sensors, obs, est, ep, erec,
        )  # fmt: skip
    if st[S_STATUS] != STATUS_RUNNING or k0 >= n_steps:
        return k0, row
    x, y, th = take_sample(st, p, k0, key, w, sensors, obs[OBS_HEADER:], est, ep)
    pose[0] = x
    pose[1] = y
    pose[2] = th
    return k0, row


@njit(cache=True, error_model="numpy")
def finish(
    st: NDArray[np.float64],
    n_steps: int,
    k: int,
    rec: NDArray[np.float64],
    row: int,
    obs: NDArray[np.float64],
) -> int:  # pragma: no cover - compiled
    """Close a run: timeout status and a final recorded row; return the rows used."""
    if st[S_STATUS] == STATUS_RUNNING and k >= n_steps:
        st[S_STATUS] = STATUS_TIMEOUT if math.isnan(st[S_TGOAL]) else STATUS_GOAL
    if row < rec.shape[0] and (row == 0 or rec[row - 1, 0] != st[S_T]):
        record_row(st, rec, row, obs)
        row += 1
    return row


@njit(cache=True, error_model="numpy")
def start_run(
    st: NDArray[np.float64],
    start: NDArray[np.float64],
    obs: NDArray[np.float64],
    cstate: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    key: np.uint64,
) -> None:  # pragma: no cover - compiled
    """Put a robot at rest at ``start`` with a fresh law state (and filter)."""
    init_state(st, start)
    obs[OBS_HEADER] = 0.0
    cstate[:] = 0.0
    if ep.shape[0] > 0:
        law_estimate_init(est, ep, key)


@njit(cache=True, error_model="numpy")
def start_batch(
    st: NDArray[np.float64],
    starts: NDArray[np.float64],
    obs: NDArray[np.float64],
    cstate: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    keys: NDArray[np.uint64],
) -> None:  # pragma: no cover - compiled
    """``start_run`` for every robot of a batch (a leading robot axis on every array)."""
    for i in range(st.shape[0]):
        start_run(st[i], starts[i], obs[i], cstate[i], est[i], ep[i], keys[i])


@njit(cache=True, error_model="numpy")
def finish_batch(
    st: NDArray[np.float64],
    n_steps: int,
    ks: NDArray[np.int64],
    rec: NDArray[np.float64],
    rows: NDArray[np.int64],
    obs: NDArray[np.float64],
) -> None:  # pragma: no cover - compiled
    """``finish`` for every robot of a batch; ``rows`` becomes each run's rows recorded."""
    for i in range(st.shape[0]):
        rows[i] = finish(st[i], n_steps, ks[i], rec[i], rows[i], obs[i])


@njit(**_LOOP_OPTIONS)
def run_one(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    run_law: int,
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goal: NDArray[np.float64],
    start: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    record_every: int,
    key: np.uint64,
    rec: NDArray[np.float64],
    events: NDArray[np.float64],
    w: WorldArrays,
    sensors: NDArray[np.float64],
    obs: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    erec: NDArray[np.float64],
) -> int:  # pragma: no cover - compiled
    """Run one robot with the bound law from rest to the end; return rows recorded.

    The final row of ``erec`` (with a filter) is the caller's to write (``finish`` adds it).
    """
    start_run(st, start, obs, cstate, est, ep, key)
    k, row = advance(
        st,
        p,
        run_law,
        cparams,
        cstate,
        goal,
        0,
        n_steps,
        control_every,
        record_every,
        key,
        rec,
        0,
        events,
        w,
        sensors,
        obs,
        est,
        ep,
        erec,
    )
    return finish(st, n_steps, k, rec, row, obs)


@njit(parallel=True, **_LOOP_OPTIONS)
def run_batch(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goals: NDArray[np.float64],
    starts: NDArray[np.float64],
    n_steps: int,
    control_every: int,
    record_every: int,
    keys: NDArray[np.uint64],
    rec: NDArray[np.float64],
    events: NDArray[np.float64],
    rows: NDArray[np.int64],
    w: WorldArrays,
    sensors: NDArray[np.float64],
    obs: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    erec: NDArray[np.float64],
) -> None:  # pragma: no cover - compiled
    """Run N robots (leading axis of every array but the shared world and sensors)."""
    for i in prange(st.shape[0]):
        rows[i] = run_one(
            st[i],
            p[i],
            1,
            cparams[i],
            cstate[i],
            goals[i],
            starts[i],
            n_steps,
            control_every,
            record_every,
            keys[i],
            rec[i],
            events[i],
            w,
            sensors,
            obs[i],
            est[i],
            ep[i],
            erec[i],
        )


@njit(parallel=True, **_LOOP_OPTIONS)
def advance_batch(
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    cparams: NDArray[np.float64],
    cstate: NDArray[np.float64],
    goals: NDArray[np.float64],
    k0: int,
    k1: int,
    control_every: int,
    record_every: int,
    keys: NDArray[np.uint64],
    rec: NDArray[np.float64],
    ks: NDArray[np.int64],
    rows: NDArray[np.int64],
    events: NDArray[np.float64],
    w: WorldArrays,
    sensors: NDArray[np.float64],
    obs: NDArray[np.float64],
    est: NDArray[np.float64],
    ep: NDArray[np.float64],
    erec: NDArray[np.float64],
) -> int:  # pragma: no cover - compiled
    """Advance every robot still running through steps ``k0 .. k1 - 1``; return how many run.

    A batch in slices (``sim/slices.py``) calls this once per slice; ``ks`` and ``rows`` keep
    each robot's next step and record row between slices.
    """
    for i in prange(st.shape[0]):
        if st[i, S_STATUS] == STATUS_RUNNING:
            k, r = advance(
                st[i],
                p[i],
                1,
                cparams[i],
                cstate[i],
                goals[i],
                k0,
                k1,
                control_every,
                record_every,
                keys[i],
                rec[i],
                rows[i],
                events[i],
                w,
                sensors,
                obs[i],
                est[i],
                ep[i],
                erec[i],
            )
            ks[i] = k
            rows[i] = r
    running = 0
    for i in range(st.shape[0]):
        if st[i, S_STATUS] == STATUS_RUNNING:
            running += 1
    return running


class Loop(NamedTuple):
    """The loop functions compiled for one law (and one set of features)."""

    advance: Any
    run_one: Any
    run_batch: Any
    advance_batch: Any
    start_run: Any
    start_batch: Any


_LOOP_NAMES: dict[str, dict[str, Any]] = {
    "take_sample": {"cache": True, "inline": "always", "error_model": "numpy"},
    "start_run": {"cache": True, "error_model": "numpy"},
    "start_batch": {"cache": True, "error_model": "numpy"},
    "advance": _LOOP_OPTIONS,
    "run_one": _LOOP_OPTIONS,
    "run_batch": {"parallel": True, **_LOOP_OPTIONS},
    "advance_batch": {"parallel": True, **_LOOP_OPTIONS},
}
_COPIES: dict[tuple[Any, ...], Loop] = {}


def _source_tag(func: Any) -> str:
    """A short hash of the source file a function is defined in (a user law's edits show)."""
    try:
        text = inspect.getsource(inspect.getmodule(func) or func)
    except (OSError, TypeError):
        text = repr(func)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def specialised(step: Any, sensing: bool, world: bool, estimating: bool = False) -> Loop:
    """The loop functions compiled for ``step``, with or without sensing, world query and filter.

    Each copy is the same Python code with its own globals (``law_step``, ``law_sense``,
    ``law_clearance``, the ``law_estimate*`` trio and the copies of the loop functions it
    calls), compiled with the loop's
    options and cached under a name that holds the law's qualified name and a hash of the
    source file that defines it, so two laws never share a cache entry and an edited law is
    compiled again.
    """
    key = (step, sensing, world, estimating)
    hit = _COPIES.get(key)
    if hit is not None:
        return hit
    py = step.py_func
    tag = (
        f"{py.__module__}.{py.__qualname__}".replace(".", "_").replace("<", "").replace(">", "")
        + f"_{_source_tag(py)}_{'s' if sensing else 'n'}{'w' if world else 'n'}"
        + ("e" if estimating else "n")
    )
    g = dict(globals())
    g["law_step"] = step
    g["law_sense"] = sense_all if sensing else no_sense
    g["law_clearance"] = world_clearance if world else no_clearance
    g["law_estimate"] = estimator_step if estimating else no_estimate
    g["law_estimate_init"] = estimator_init if estimating else no_estimate_init
    g["law_record_estimate"] = record_estimate if estimating else no_record_estimate
    made = {}
    for name, options in _LOOP_NAMES.items():
        original = globals()[name]
        fn = types.FunctionType(original.py_func.__code__, g, name)
        fn.__qualname__ = f"{name}__{tag}"
        fn.__doc__ = original.py_func.__doc__
        dispatcher = njit(**options)(fn)
        g[name] = dispatcher
        made[name] = dispatcher
    del made["take_sample"]  # inlined into the loop functions, not one of them
    out = Loop(**made)
    _COPIES[key] = out
    return out

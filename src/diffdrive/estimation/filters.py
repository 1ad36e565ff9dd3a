"""Compiled pose filters: an extended Kalman filter and a particle filter.

Both fuse the wheel odometry of one control sample (the signed encoder ticks the simulator's
``sample_odometry`` hands the controller) with that sample's beacon readings
(:mod:`diffdrive.estimation.beacons`). Each filter is one flat parameter vector (layout
``E_*``) and one flat state vector (layout ``X_*``), stepped by the single compiled entry
point :func:`estimator_step`, so one kernel serves one robot and a batch
(:func:`estimator_step_batch`, ``prange`` over robots).

Odometry model (both filters). A sample's ticks ``n_l, n_r`` become wheel arcs
``s = n R 2 pi / N (1 - slip)`` (``slip`` the expected mean slip, the simulator's
``Faults.slip``), advance ``ds = (s_l + s_r) / 2`` and turn ``dtheta = (s_r - s_l) / L``
(eq 3.1 over the sample), integrated along the exact arc (eqs 3.19-3.21) as the firmware's
odometry does. Each wheel's arc has independent noise of variance
``(tick_std m)^2 + (wheel_std s)^2``: the encoder's resolution (``m`` metres per tick; a count
is the difference of two positions each rounded down to a tick, ``tick_std = 1/sqrt(6)``
ticks when those roundings are independent) and the spread of slip (``wheel_std`` relative
to the arc). The EKF propagates it with the Jacobians of the mid-point form
``x += ds cos(theta + dtheta/2)``, ``y += ds sin(theta + dtheta/2)``.

Measurement model: range ``r = |b - p|`` and bearing ``phi = atan2(b_y - y, b_x - x) - theta``
to beacon ``b``, Gaussian noise with the sensor's standard deviations. Unknown association:
each reading goes to the beacon of smallest Mahalanobis distance (EKF) or of largest
likelihood per particle (PF). ``gate`` rejects readings whose squared Mahalanobis distance
exceeds it (EKF).

Particle filter: sampled odometry noise, Gaussian likelihoods in log weights, systematic
resampling when the effective sample size falls below half the particles, and (``augmented``)
the random-particle injection of augmented Monte Carlo localisation (Thrun, Burgard and Fox,
*Probabilistic Robotics*, table 8.3): the long- and short-term averages of the measurement
likelihood decide how many particles are redrawn uniformly inside ``bounds``, which is what
recovers a kidnapped robot; a newcomer starts with a small weight (``INJECTED_LOG_WEIGHT``)
so that it does not move the reported estimate before a reading supports it. The reported
mean and covariance are the particles' weighted moments (heading by circular mean), taken
after the update and before resampling.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from .._jit import WITH_REFCOUNT
from ..angles import wrap_angle
from ..kinematics import arc_increment
from ..sim.noise import uniform
from .beacons import MAX_BEACONS, SENSOR_PACK, Z_FIELDS, measure_beacons

__all__ = [
    "COV_INDEX",
    "EST_COLUMNS",
    "EST_EKF",
    "EST_PF",
    "PARAM_SIZE",
    "PF_COUNTER",
    "X_COV",
    "X_MEAN",
    "X_NIS",
    "X_NIS_DOF",
    "X_NUSED",
    "X_Z",
    "estimator_init",
    "estimator_step",
    "estimator_step_batch",
    "record_estimate",
    "state_size",
]

EST_EKF, EST_PF = 0, 1

# --- parameter layout ---------------------------------------------------------------------
E_KIND, E_MPT, E_SEP, E_TICK_VAR, E_SLIP, E_WHEEL_STD, E_GATE = 0, 1, 2, 3, 4, 5, 6
E_NPART, E_AUGMENTED, E_ASLOW, E_AFAST = 7, 8, 9, 10
E_BOUNDS = 11  # 11..14: x_min, x_max, y_min, y_max of the particles' world [m]
E_GLOBAL = 15  # 1: the particle filter starts spread uniformly over the bounds
E_INIT = 16  # 16..18: initial pose, 19..21: its standard deviations
E_SENSOR = 22  # 22..28: the packed beacon sensor
E_NB = 29  # number of beacons
E_BEACONS = 32  # 32..: beacon positions x0, y0, x1, y1, ...
PARAM_SIZE = E_BEACONS + 2 * MAX_BEACONS

# --- state layout -------------------------------------------------------------------------
X_MEAN = 0  # 0..2: x, y, theta estimate
X_COV = 3  # 3..11: covariance, row-major 3 x 3
X_NIS, X_NIS_DOF, X_NUSED = 12, 13, 14  # this sample's NIS, its degrees of freedom, readings
X_WSLOW, X_WFAST = 15, 16  # augmented MCL likelihood averages
X_WORK = 24  # 24..63: scratch of the EKF update (gain, Jacobian, products)
X_Z = 64  # 64..: this sample's readings (Z_FIELDS per beacon), for records and animation
X_PART = X_Z + Z_FIELDS * MAX_BEACONS  # particles x, y, theta (3 M), log weights (M), buffer (3 M)

#: Recorded columns of a run with a filter (one row per recorded sample).
EST_COLUMNS = (
    "x_est",
    "y_est",
    "theta_est",
    "cov_xx",
    "cov_xy",
    "cov_xtheta",
    "cov_yy",
    "cov_ytheta",
    "cov_thetatheta",
    "nis",
    "nis_dof",
)

#: ``(row, column)`` of the covariance in the columns ``cov_xx .. cov_thetatheta`` above.
COV_INDEX = ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))

#: Log weight of an injected particle relative to a survivor of resampling: it counts for
#: next to nothing in the reported moments until a reading supports it (then its likelihood,
#: against a lost cloud's, wins by far more than this).
INJECTED_LOG_WEIGHT = -10.0
#: Counter space of the particle filter's random numbers: 8 per particle and step.
PF_COUNTER = 1 << 50


def state_size(kind: int, particles: int = 0) -> int:
    """Floats of filter state for a filter ``kind`` with ``particles`` particles."""
    return X_PART + (7 * particles if kind == EST_PF else 0)


@njit(cache=True, inline="always", error_model="numpy")
def _wheel_var(p: NDArray[np.float64], s: float) -> float:  # pragma: no cover - compiled
    mpt = p[E_MPT]
    return p[E_TICK_VAR] * mpt * mpt + (p[E_WHEEL_STD] * s) ** 2


@njit(cache=True, inline="always", error_model="numpy")
def _gauss_pair(key: np.uint64, c: int) -> tuple[float, float]:  # pragma: no cover - compiled
    u1 = 1.0 - uniform(key, c)
    u2 = uniform(key, c + 1)
    rad = math.sqrt(-2.0 * math.log(u1))
    return rad * math.cos(2.0 * math.pi * u2), rad * math.sin(2.0 * math.pi * u2)


# --- EKF ----------------------------------------------------------------------------------
@njit(cache=True, error_model="numpy")
def ekf_predict(
    x: NDArray[np.float64], p: NDArray[np.float64], nl: float, nr: float
) -> None:  # pragma: no cover - compiled
    """Propagate mean and covariance by one sample's signed ticks ``nl, nr``."""
    if nl == 0.0 and nr == 0.0:
        return
    scale = p[E_MPT] * (1.0 - p[E_SLIP])
    sl, sr = nl * scale, nr * scale
    inv_l = 1.0 / p[E_SEP]
    ds = 0.5 * (sl + sr)
    dth = (sr - sl) * inv_l
    th = x[X_MEAN + 2]
    m = th + 0.5 * dth
    cm, sm = math.cos(m), math.sin(m)
    dx, dy = arc_increment(th, ds, dth)
    x[X_MEAN] += dx
    x[X_MEAN + 1] += dy
    x[X_MEAN + 2] = th + dth
    # F = I + u e3^T with u = (-ds sin m, ds cos m, 0): F P F^T = P + u c^T + c u^T + P33 u u^T
    c = X_COV
    u0, u1 = -ds * sm, ds * cm
    c0, c1, c2 = x[c + 2], x[c + 5], x[c + 8]  # P e3
    p33 = c2
    x[c + 0] += 2.0 * u0 * c0 + p33 * u0 * u0
    x[c + 4] += 2.0 * u1 * c1 + p33 * u1 * u1
    x01 = x[c + 1] + u0 * c1 + c0 * u1 + p33 * u0 * u1
    x02 = x[c + 2] + u0 * c2
    x12 = x[c + 5] + u1 * c2
    # G Q G^T, G the derivative of the step with respect to (s_l, s_r)
    ql, qr = _wheel_var(p, sl), _wheel_var(p, sr)
    k = 0.5 * ds * inv_l
    gl0, gl1, gl2 = 0.5 * cm + k * sm, 0.5 * sm - k * cm, -inv_l
    gr0, gr1, gr2 = 0.5 * cm - k * sm, 0.5 * sm + k * cm, inv_l
    x[c + 0] += ql * gl0 * gl0 + qr * gr0 * gr0
    x[c + 4] += ql * gl1 * gl1 + qr * gr1 * gr1
    x[c + 8] += ql * gl2 * gl2 + qr * gr2 * gr2
    x01 += ql * gl0 * gl1 + qr * gr0 * gr1
    x02 += ql * gl0 * gl2 + qr * gr0 * gr2
    x12 += ql * gl1 * gl2 + qr * gr1 * gr2
    x[c + 1] = x01
    x[c + 3] = x01
    x[c + 2] = x02
    x[c + 6] = x02
    x[c + 5] = x12
    x[c + 7] = x12


@njit(cache=True, inline="always", error_model="numpy")
def _innovation(
    x: NDArray[np.float64],
    p: NDArray[np.float64],
    j: int,
    zr: float,
    zb: float,
    kind: int,
    h: NDArray[np.float64],
) -> tuple[float, float, float, float, float, float]:  # pragma: no cover - compiled
    """Innovation and its covariance for beacon ``j``; ``h`` gets the 2 x 3 Jacobian.

    Returns ``(y0, y1, s00, s01, s11, d2)`` (one row for range-only or bearing-only: row 0).
    """
    bx, by = p[E_BEACONS + 2 * j], p[E_BEACONS + 2 * j + 1]
    dx, dy = bx - x[X_MEAN], by - x[X_MEAN + 1]
    q = dx * dx + dy * dy
    r = math.sqrt(q)
    rs, bs = p[E_SENSOR + 3], p[E_SENSOR + 4]
    # rows: range [-dx/r, -dy/r, 0], bearing [dy/q, -dx/q, -1]
    y0 = y1 = 0.0
    v0 = v1 = 0.0
    if kind == 2:  # bearing only
        h[0], h[1], h[2] = dy / q, -dx / q, -1.0
        y0 = wrap_angle(zb - (math.atan2(dy, dx) - x[X_MEAN + 2]))
        v0 = bs * bs
    else:
        h[0], h[1], h[2] = -dx / r, -dy / r, 0.0
        y0 = zr - r
        v0 = rs * rs
        if kind == 0:
            h[3], h[4], h[5] = dy / q, -dx / q, -1.0
            y1 = wrap_angle(zb - (math.atan2(dy, dx) - x[X_MEAN + 2]))
            v1 = bs * bs
    c = X_COV
    # P h^T, rows of h
    a0 = x[c] * h[0] + x[c + 1] * h[1] + x[c + 2] * h[2]
    a1 = x[c + 3] * h[0] + x[c + 4] * h[1] + x[c + 5] * h[2]
    a2 = x[c + 6] * h[0] + x[c + 7] * h[1] + x[c + 8] * h[2]
    s00 = h[0] * a0 + h[1] * a1 + h[2] * a2 + v0
    if kind != 0:
        return y0, 0.0, s00, 0.0, 1.0, y0 * y0 / s00
    b0 = x[c] * h[3] + x[c + 1] * h[4] + x[c + 2] * h[5]
    b1 = x[c + 3] * h[3] + x[c + 4] * h[4] + x[c + 5] * h[5]
    b2 = x[c + 6] * h[3] + x[c + 7] * h[4] + x[c + 8] * h[5]
    s01 = h[0] * b0 + h[1] * b1 + h[2] * b2
    s11 = h[3] * b0 + h[4] * b1 + h[5] * b2 + v1
    det = s00 * s11 - s01 * s01
    d2 = (s11 * y0 * y0 - 2.0 * s01 * y0 * y1 + s00 * y1 * y1) / det
    return y0, y1, s00, s01, s11, d2


@njit(cache=True, error_model="numpy")
def ekf_update(
    x: NDArray[np.float64], p: NDArray[np.float64], z: NDArray[np.float64]
) -> None:  # pragma: no cover - compiled
    """Fuse this sample's valid readings ``z`` one beacon at a time (Joseph form)."""
    kind = int(p[E_SENSOR])
    nb = int(p[E_NB])
    # scratch in the state (no allocation in the loop): Jacobian, gain, I - K H, products
    h = x[X_WORK : X_WORK + 6]
    kg = x[X_WORK + 6 : X_WORK + 12]
    ikh = x[X_WORK + 12 : X_WORK + 21]
    pn = x[X_WORK + 21 : X_WORK + 30]
    dof = 1 if kind != 0 else 2
    rs, bs = p[E_SENSOR + 3], p[E_SENSOR + 4]
    r0 = bs * bs if kind == 2 else rs * rs
    r1 = bs * bs
    for i in range(nb):
        zi = Z_FIELDS * i
        if z[zi + 3] == 0.0:
            continue
        zr, zb = z[zi + 1], z[zi + 2]
        j = int(z[zi])
        if j < 0:  # unknown association: the nearest beacon in Mahalanobis distance
            best, best_d2 = -1, math.inf
            for jj in range(nb):
                d2 = _innovation(x, p, jj, zr, zb, kind, h)[5]
                if d2 < best_d2:
                    best, best_d2 = jj, d2
            j = best
        y0, y1, s00, s01, s11, d2 = _innovation(x, p, j, zr, zb, kind, h)
        if not d2 <= p[E_GATE]:
            continue
        x[X_NIS] += d2
        x[X_NIS_DOF] += dof
        x[X_NUSED] += 1.0
        c = X_COV
        # gain K = P h^T S^-1 (3 x dof)
        if dof == 1:
            for r in range(3):
                a = x[c + 3 * r] * h[0] + x[c + 3 * r + 1] * h[1] + x[c + 3 * r + 2] * h[2]
                kg[2 * r] = a / s00
                kg[2 * r + 1] = 0.0
            h[3] = h[4] = h[5] = 0.0
        else:
            det = s00 * s11 - s01 * s01
            i00, i01, i11 = s11 / det, -s01 / det, s00 / det
            for r in range(3):
                a = x[c + 3 * r] * h[0] + x[c + 3 * r + 1] * h[1] + x[c + 3 * r + 2] * h[2]
                b = x[c + 3 * r] * h[3] + x[c + 3 * r + 1] * h[4] + x[c + 3 * r + 2] * h[5]
                kg[2 * r] = a * i00 + b * i01
                kg[2 * r + 1] = a * i01 + b * i11
        for r in range(3):
            x[X_MEAN + r] += kg[2 * r] * y0 + kg[2 * r + 1] * y1
        # Joseph form: P = (I - K H) P (I - K H)^T + K R K^T
        for r in range(3):
            for q in range(3):
                ikh[3 * r + q] = (1.0 if r == q else 0.0) - (
                    kg[2 * r] * h[q] + kg[2 * r + 1] * h[3 + q]
                )
        for r in range(3):
            for q in range(3):
                acc = 0.0
                for m in range(3):
                    acc += ikh[3 * r + m] * x[c + 3 * m + q]
                pn[3 * r + q] = acc
        for r in range(3):
            for q in range(r, 3):
                acc = 0.0
                for m in range(3):
                    acc += pn[3 * r + m] * ikh[3 * q + m]
                acc += kg[2 * r] * kg[2 * q] * r0 + kg[2 * r + 1] * kg[2 * q + 1] * r1
                x[c + 3 * r + q] = acc
                x[c + 3 * q + r] = acc


# --- particle filter ----------------------------------------------------------------------
@njit(cache=True, error_model="numpy")
def _pf_moments(x: NDArray[np.float64], p: NDArray[np.float64]) -> None:  # pragma: no cover
    m = int(p[E_NPART])
    part = X_PART
    lw = X_PART + 3 * m
    top = -math.inf
    for i in range(m):
        top = max(top, x[lw + i])
    tot = 0.0
    sx = sy = sc = ss = 0.0
    for i in range(m):
        w = math.exp(x[lw + i] - top)
        tot += w
        sx += w * x[part + 3 * i]
        sy += w * x[part + 3 * i + 1]
        sc += w * math.cos(x[part + 3 * i + 2])
        ss += w * math.sin(x[part + 3 * i + 2])
    mx, my, mt = sx / tot, sy / tot, math.atan2(ss, sc)
    cxx = cxy = cxt = cyy = cyt = ctt = 0.0
    for i in range(m):
        w = math.exp(x[lw + i] - top) / tot
        ex = x[part + 3 * i] - mx
        ey = x[part + 3 * i + 1] - my
        et = wrap_angle(x[part + 3 * i + 2] - mt)
        cxx += w * ex * ex
        cxy += w * ex * ey
        cxt += w * ex * et
        cyy += w * ey * ey
        cyt += w * ey * et
        ctt += w * et * et
    x[X_MEAN], x[X_MEAN + 1], x[X_MEAN + 2] = mx, my, mt
    c = X_COV
    x[c], x[c + 1], x[c + 2] = cxx, cxy, cxt
    x[c + 3], x[c + 4], x[c + 5] = cxy, cyy, cyt
    x[c + 6], x[c + 7], x[c + 8] = cxt, cyt, ctt


@njit(cache=True, inline="always", error_model="numpy")
def _uniform_pose(
    x: NDArray[np.float64], p: NDArray[np.float64], i: int, key: np.uint64, c: int
) -> None:  # pragma: no cover - compiled
    b = E_BOUNDS
    x[X_PART + 3 * i] = p[b] + (p[b + 1] - p[b]) * uniform(key, c)
    x[X_PART + 3 * i + 1] = p[b + 2] + (p[b + 3] - p[b + 2]) * uniform(key, c + 1)
    x[X_PART + 3 * i + 2] = math.pi * (2.0 * uniform(key, c + 2) - 1.0)


@njit(cache=True, error_model="numpy")
def pf_predict(
    x: NDArray[np.float64], p: NDArray[np.float64], nl: float, nr: float, key: np.uint64, k: int
) -> None:  # pragma: no cover - compiled
    """Move every particle by the sample's ticks with its own draw of the wheel noise."""
    if nl == 0.0 and nr == 0.0:
        return
    m = int(p[E_NPART])
    scale = p[E_MPT] * (1.0 - p[E_SLIP])
    sl, sr = nl * scale, nr * scale
    stdl, stdr = math.sqrt(_wheel_var(p, sl)), math.sqrt(_wheel_var(p, sr))
    inv_l = 1.0 / p[E_SEP]
    base = PF_COUNTER + k * 8 * m
    for i in range(m):
        gl, gr = _gauss_pair(key, base + 8 * i)
        a = sl + stdl * gl
        b = sr + stdr * gr
        ds = 0.5 * (a + b)
        dth = (b - a) * inv_l
        j = X_PART + 3 * i
        dx, dy = arc_increment(x[j + 2], ds, dth)
        x[j] += dx
        x[j + 1] += dy
        x[j + 2] = wrap_angle(x[j + 2] + dth)


@njit(cache=True, inline="always", error_model="numpy")
def _loglik(
    p: NDArray[np.float64], px: float, py: float, pt: float, j: int, zr: float, zb: float
) -> float:  # pragma: no cover - compiled
    kind = int(p[E_SENSOR])
    dx = p[E_BEACONS + 2 * j] - px
    dy = p[E_BEACONS + 2 * j + 1] - py
    ll = 0.0
    if kind != 2:
        e = (zr - math.sqrt(dx * dx + dy * dy)) / p[E_SENSOR + 3]
        ll -= 0.5 * e * e
    if kind != 1:
        e = wrap_angle(zb - (math.atan2(dy, dx) - pt)) / p[E_SENSOR + 4]
        ll -= 0.5 * e * e
    return ll


@njit(cache=True, error_model="numpy")
def pf_update(
    x: NDArray[np.float64], p: NDArray[np.float64], z: NDArray[np.float64], key: np.uint64, k: int
) -> None:  # pragma: no cover - compiled
    """Weight the particles by the readings; resample (and inject) when they degenerate."""
    m = int(p[E_NPART])
    nb = int(p[E_NB])
    lw = X_PART + 3 * m
    buf = X_PART + 4 * m
    n_used = 0
    for i in range(nb):
        if z[Z_FIELDS * i + 3] != 0.0:
            n_used += 1
    if n_used == 0:
        return
    x[X_NUSED] = n_used
    avg = 0.0
    for i in range(m):
        j = X_PART + 3 * i
        px, py, pt = x[j], x[j + 1], x[j + 2]
        ll = 0.0
        for b in range(nb):
            zi = Z_FIELDS * b
            if z[zi + 3] == 0.0:
                continue
            idx = int(z[zi])
            if idx >= 0:
                ll += _loglik(p, px, py, pt, idx, z[zi + 1], z[zi + 2])
            else:  # unknown association: the beacon that explains the reading best
                best = -math.inf
                for jj in range(nb):
                    best = max(best, _loglik(p, px, py, pt, jj, z[zi + 1], z[zi + 2]))
                ll += best
        x[lw + i] += ll
        avg += math.exp(ll / n_used)  # per-reading likelihood, comparable across samples
    avg /= m
    _pf_moments(x, p)  # report the weighted posterior; resampling prepares the next sample
    if p[E_AUGMENTED] != 0.0:
        if x[X_WSLOW] == 0.0:
            x[X_WSLOW] = avg
            x[X_WFAST] = avg
        x[X_WSLOW] += p[E_ASLOW] * (avg - x[X_WSLOW])
        x[X_WFAST] += p[E_AFAST] * (avg - x[X_WFAST])
    top = -math.inf
    for i in range(m):
        top = max(top, x[lw + i])
    tot = 0.0
    tot2 = 0.0
    for i in range(m):
        w = math.exp(x[lw + i] - top)
        tot += w
        tot2 += w * w
    inject = 0.0
    if p[E_AUGMENTED] != 0.0 and x[X_WSLOW] > 0.0:
        inject = max(0.0, 1.0 - x[X_WFAST] / x[X_WSLOW])
    if tot * tot / tot2 >= 0.5 * m and inject == 0.0:
        return
    # systematic resampling into the buffer, then back
    base = PF_COUNTER + k * 8 * m
    step = tot / m
    pos = step * uniform(key, base + 2)
    acc = math.exp(x[lw] - top)
    src = 0
    for i in range(m):
        while acc < pos and src < m - 1:
            src += 1
            acc += math.exp(x[lw + src] - top)
        x[buf + 3 * i] = x[X_PART + 3 * src]
        x[buf + 3 * i + 1] = x[X_PART + 3 * src + 1]
        x[buf + 3 * i + 2] = x[X_PART + 3 * src + 2]
        pos += step
    for i in range(3 * m):
        x[X_PART + i] = x[buf + i]
    for i in range(m):
        x[lw + i] = 0.0
        if inject > 0.0 and uniform(key, base + 8 * i + 3) < inject:
            _uniform_pose(x, p, i, key, base + 8 * i + 4)
            x[lw + i] = INJECTED_LOG_WEIGHT


# --- one entry point ----------------------------------------------------------------------
@njit(cache=True, error_model="numpy", **WITH_REFCOUNT)
def estimator_init(
    x: NDArray[np.float64], p: NDArray[np.float64], key: np.uint64
) -> None:  # pragma: no cover - compiled
    """Set the filter state to its prior (the packed initial pose and spread)."""
    x[:] = 0.0
    for r in range(3):
        x[X_MEAN + r] = p[E_INIT + r]
        x[X_COV + 4 * r] = p[E_INIT + 3 + r] ** 2
    for i in range(int(p[E_NB])):
        x[X_Z + Z_FIELDS * i] = -1.0
    if p[E_KIND] == EST_PF:
        m = int(p[E_NPART])
        base = PF_COUNTER - 8 * m  # the step before step 0
        for i in range(m):
            if p[E_GLOBAL] != 0.0:
                _uniform_pose(x, p, i, key, base + 8 * i)
            else:
                g0, g1 = _gauss_pair(key, base + 8 * i)
                g2, _ = _gauss_pair(key, base + 8 * i + 2)
                x[X_PART + 3 * i] = p[E_INIT] + p[E_INIT + 3] * g0
                x[X_PART + 3 * i + 1] = p[E_INIT + 1] + p[E_INIT + 4] * g1
                x[X_PART + 3 * i + 2] = wrap_angle(p[E_INIT + 2] + p[E_INIT + 5] * g2)
        _pf_moments(x, p)


@njit(cache=True, error_model="numpy", **WITH_REFCOUNT)
def estimator_step(
    x: NDArray[np.float64],
    p: NDArray[np.float64],
    nl: float,
    nr: float,
    true_x: float,
    true_y: float,
    true_theta: float,
    key: np.uint64,
    k: int,
) -> None:  # pragma: no cover - compiled
    """One control sample of the filter: predict by the ticks, measure, update.

    ``nl, nr`` are the sample's signed ticks (the simulator's ``S_SAMPLE_TL/TR``); the
    beacons are measured from the true pose (the world is real) at plant step ``k``. The
    estimate is then ``x[X_MEAN:X_MEAN + 3]``, its covariance ``x[X_COV:X_COV + 9]``.
    """
    x[X_NIS] = 0.0
    x[X_NIS_DOF] = 0.0
    x[X_NUSED] = 0.0
    nb = int(p[E_NB])
    z = x[X_Z : X_Z + Z_FIELDS * nb]
    measure_beacons(
        p[E_BEACONS : E_BEACONS + 2 * nb],
        nb,
        p[E_SENSOR : E_SENSOR + SENSOR_PACK],
        true_x,
        true_y,
        true_theta,
        key,
        k,
        z,
    )
    if p[E_KIND] == EST_EKF:
        ekf_predict(x, p, nl, nr)
        ekf_update(x, p, z)
    else:
        pf_predict(x, p, nl, nr, key, k)
        _pf_moments(x, p)  # the prediction's moments (the update replaces them if it fuses)
        pf_update(x, p, z, key, k)


@njit(parallel=True, cache=True, error_model="numpy", **WITH_REFCOUNT)
def estimator_step_batch(
    x: NDArray[np.float64],
    p: NDArray[np.float64],
    ticks: NDArray[np.float64],
    truth: NDArray[np.float64],
    keys: NDArray[np.uint64],
    k: int,
) -> None:  # pragma: no cover - compiled
    """:func:`estimator_step` for N robots (leading axis of every argument but ``k``)."""
    for i in prange(x.shape[0]):
        estimator_step(
            x[i], p[i], ticks[i, 0], ticks[i, 1], truth[i, 0], truth[i, 1], truth[i, 2], keys[i], k
        )


@njit(cache=True, error_model="numpy")
def record_estimate(
    x: NDArray[np.float64], erec: NDArray[np.float64], row: int
) -> None:  # pragma: no cover - compiled
    """Write the estimate, its covariance (upper triangle) and NIS into ``erec[row]``."""
    c = X_COV
    erec[row, 0] = x[X_MEAN]
    erec[row, 1] = x[X_MEAN + 1]
    erec[row, 2] = x[X_MEAN + 2]
    erec[row, 3] = x[c]
    erec[row, 4] = x[c + 1]
    erec[row, 5] = x[c + 2]
    erec[row, 6] = x[c + 4]
    erec[row, 7] = x[c + 5]
    erec[row, 8] = x[c + 8]
    erec[row, 9] = x[X_NIS]
    erec[row, 10] = x[X_NIS_DOF]

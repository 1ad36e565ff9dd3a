"""Laws that use the other robots: leader-follower formation and reciprocal avoidance.

Both read the team block (:mod:`diffdrive.multi.block`) and both steer a point ``P`` a
distance ``d`` ahead of the wheel axle, whose velocity a differential drive sets exactly:

    P = (x + d cos theta, y + d sin theta)
    dP/dt = v e(theta) + d omega e_perp(theta),   e = (cos, sin), e_perp = (-sin, cos)

so a wanted point velocity ``u`` is the command ``v = u . e(theta)``,
``omega = u . e_perp(theta) / d`` (for ``d > 0``).

**Formation, l-psi** (Desai, Ostrowski and Kumar, 1998/2001). The follower holds its point
at distance ``l`` and bearing ``psi`` (in the leader's frame) from the leader's centre:
``P = L + l e(theta_L + psi)``. With ``phi = theta_L + psi`` and
``gamma = theta - phi``, differentiating gives (our derivation)

    dl/dt   = v cos(gamma) - d omega sin(gamma) - v_L cos(psi)
    dpsi/dt = (v sin(gamma) + d omega cos(gamma) + v_L sin(psi)) / l - omega_L

and the input matrix ``[[cos g, -d sin g], [sin g, d cos g]]`` has determinant ``d``: for
every ``d > 0`` the law

    [v, d omega] = R(-gamma) [k_l (l_d - l) + v_L cos(psi),
                              l (k_psi wrap(psi_d - psi) + omega_L) - v_L sin(psi)]

makes ``dl/dt = k_l (l_d - l)`` and ``dpsi/dt = k_psi (psi_d - psi)``: both errors decay
as ``exp(-k t)`` from any start with ``l > 0`` (sampled at ``T`` under a zero-order hold,
by about ``1 - k T`` a sample, which needs ``k T < 1``: checked when a team is built). The
follower's heading is the internal dynamics; with ``d > 0`` it is stable while the leader
drives forwards (Desai et al.'s condition). A robot without a leader (or outside a team)
stops (mode ``no_leader``).

**Reciprocal avoidance, ORCA** (van den Berg, Guy, Lin and Manocha, 2011), on the points
``P``: robot ``i`` with neighbour ``j`` at relative position ``p = P_j - P_i``, relative
velocity ``w = u_i - u_j`` and combined radius ``R = r_i + r_j + 2 d + 2 margin`` (each
disc of radius ``r`` about the axle lies inside the disc of ``r + d`` about ``P``) gets the
half-plane of velocities

    ORCA_ij = { u : (u - (u_i + f c)) . n >= 0 }

where ``c`` is the smallest change of ``w`` that takes it out of the velocity obstacle of
horizon ``tau`` (the cone of ``p`` truncated by the disc of radius ``R / tau`` about
``p / tau``) and ``n`` its direction; ``f = 1/2`` when ``j`` avoids too (reciprocal), 1
when it does not (a robot that has stopped). The new velocity is the one closest to the
preferred ``u_pref = k_goal (goal - P)`` (at most ``u_max``) inside every half-plane and
the disc ``|u| <= u_max``: an incremental 2-D linear program; when the half-planes leave
nothing, the velocity that violates the worst of them least (bisection on that violation).
If both robots choose inside their half-planes, the two discs do not meet within
``tau`` (the published guarantee, checked in the tests against the closed form).

Two additions of ours: while others are listed, the preferred velocity is turned by
``keep_right`` clockwise, which breaks the symmetric deadlocks plain ORCA keeps (four robots
swapping corners otherwise stop facing each other in the middle); and every range reading
that is not one of the listed robots adds the half-plane ``u . e <= (gap / tau_obstacle)``
towards its point (``e`` the unit vector to it, ``gap`` its distance less the radius), so the
walls the sensors see are kept off too (u = 0 always satisfies these).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .._jit import NO_ALLOC, WITH_REFCOUNT
from ..angles import wrap_angle
from ..law import Law, declare, index_of, param
from ..observation import (
    N_READINGS_AT,
    O_GOAL_X,
    O_GOAL_Y,
    O_THETA,
    O_X,
    O_Y,
    OBS_HEADER,
    reading_point,
)
from .block import (
    MAX_NEIGHBOURS,
    NEIGHBOUR_FIELDS,
    T_HAS_LEADER,
    T_LEADER,
    T_N,
    T_NEIGHBOURS,
    T_OMEGA,
    T_RADIUS,
    T_V,
    team_at,
)

__all__ = [
    "FORMATION",
    "FORMATION_MODES",
    "ORCA",
    "ORCA_MODES",
    "FormationConfig",
    "OrcaConfig",
    "formation_step",
    "orca_halfplane",
    "orca_solve",
    "orca_step",
    "register_team_laws",
]

_STEP = {"cache": True, "error_model": "numpy", **WITH_REFCOUNT}


@declare
class FormationConfig:
    """Gains and geometry of the l-psi leader-follower law."""

    l_d: float = param(0.4, unit="m", gt=0, doc="Distance to hold from the leader's centre")
    psi_d: float = param(
        2.6,
        unit="rad",
        gt=-math.pi,
        le=math.pi,
        doc="Bearing to hold, in the leader's frame (pi: straight behind)",
    )
    d: float = param(
        0.05, unit="m", gt=0, doc="Offset of the steered point ahead of the axle (> 0)"
    )
    k_l: float = param(1.0, unit="1/s", gt=0, doc="Distance gain: dl/dt = k_l (l_d - l)")
    k_psi: float = param(1.0, unit="1/s", gt=0, doc="Bearing gain: dpsi/dt = k_psi (psi_d - psi)")
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")

    def check(self) -> None:
        """The slot must lie beyond the steered point's offset (``l_d > d``)."""
        from ..params import ParameterError

        if self.l_d <= self.d:
            raise ParameterError(
                f"l_d = {self.l_d} m must exceed d = {self.d} m: the follower's point would "
                "sit on the leader's axle",
                field="l_d",
            )


@declare
class OrcaConfig:
    """Gains and limits of reciprocal avoidance (ORCA on the point ahead of the axle)."""

    d: float = param(0.05, unit="m", gt=0, doc="Offset of the steered point ahead of the axle")
    u_max: float = param(0.1, unit="m/s", gt=0, doc="Largest speed of the steered point")
    k_goal: float = param(0.5, unit="1/s", gt=0, doc="Preferred velocity k_goal (goal - P)")
    tau: float = param(3.0, unit="s", gt=0, doc="Horizon over which no collision is allowed")
    margin: float = param(0.005, unit="m", ge=0, doc="Added to each robot's radius")
    keep_right: float = param(
        0.2,
        unit="rad",
        ge=0,
        lt=math.pi / 2,
        doc="Turn of the preferred velocity to the right while others are near: breaks the "
        "symmetric deadlocks ORCA alone keeps (robots swapping places stop facing each other)",
    )
    tau_obstacle: float = param(
        1.0,
        unit="s",
        gt=0,
        doc="Horizon for the obstacle points the range readings give (walls, other things)",
    )
    stop_radius: float = param(0.005, unit="m", ge=0, doc="Distance to the goal to stop at")
    v_max: float = param(math.inf, unit="m/s", gt=0, inf=True, doc="Speed limit")
    omega_max: float = param(math.inf, unit="rad/s", gt=0, inf=True, doc="Turn-rate limit")


F = index_of(FormationConfig)
R = index_of(OrcaConfig)
FORMATION_MODES = ("hold", "no_leader")
ORCA_MODES = ("free", "avoiding", "least_violation", "arrived")


@njit(cache=True, inline="always", **NO_ALLOC)
def _clamp(value: float, limit: float) -> float:  # pragma: no cover - compiled
    if value > limit:
        return limit
    if value < -limit:
        return -limit
    return value


@njit(**_STEP)
def formation_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """The l-psi law on the leader's pose and command from the team block."""
    at = team_at(obs)
    if at < 0 or obs[at + T_HAS_LEADER] == 0.0:
        return 0.0, 0.0, 1
    lx, ly, lth = obs[at + T_LEADER], obs[at + T_LEADER + 1], obs[at + T_LEADER + 2]
    vl, oml = obs[at + T_LEADER + 3], obs[at + T_LEADER + 4]
    x, y, th = obs[O_X], obs[O_Y], obs[O_THETA]
    d = params[F.d]
    px, py = x + d * math.cos(th), y + d * math.sin(th)
    rx, ry = px - lx, py - ly
    dist = math.sqrt(rx * rx + ry * ry)
    if dist <= 0.0:
        return 0.0, 0.0, 0
    phi = math.atan2(ry, rx)
    psi = wrap_angle(phi - lth)
    gamma = th - phi
    b1 = params[F.k_l] * (params[F.l_d] - dist) + vl * math.cos(psi)
    b2 = dist * (params[F.k_psi] * wrap_angle(params[F.psi_d] - psi) + oml) - vl * math.sin(psi)
    cg, sg = math.cos(gamma), math.sin(gamma)
    v = cg * b1 + sg * b2
    om = (-sg * b1 + cg * b2) / d
    return _clamp(v, params[F.v_max]), _clamp(om, params[F.omega_max]), 0


@njit(cache=True, **NO_ALLOC)
def orca_halfplane(
    px: float,
    py: float,
    wx: float,
    wy: float,
    radius: float,
    tau: float,
    sample: float,
) -> tuple[float, float, float, float]:  # pragma: no cover - compiled
    """The smallest change ``c`` of the relative velocity out of the velocity obstacle.

    ``p = (px, py)`` is the other's position relative to ours [m], ``w = (wx, wy)`` our
    velocity relative to its [m/s], ``radius`` the combined radius [m], ``tau`` the horizon
    [s] and ``sample`` the control period [s] (used when the discs already overlap: then the
    obstacle is the disc of ``radius / sample`` about ``p / sample``). Returns
    ``(cx, cy, nx, ny)``: the change and the half-plane's unit normal (pointing into the
    allowed side).
    """
    dist2 = px * px + py * py
    r2 = radius * radius
    if dist2 > r2:
        # relative velocity from the truncation disc's centre
        ex, ey = wx - px / tau, wy - py / tau
        e2 = ex * ex + ey * ey
        dot = ex * px + ey * py
        if dot < 0.0 and dot * dot > r2 * e2:
            # nearest to the truncating circle
            el = math.sqrt(e2)
            nx, ny = ex / el, ey / el
            s = radius / tau - el
            return s * nx, s * ny, nx, ny
        # nearest to one of the cone's legs
        leg = math.sqrt(dist2 - r2)
        if px * ey - py * ex > 0.0:  # the left leg (p turned by +asin(R / |p|))
            dx = (px * leg - py * radius) / dist2
            dy = (px * radius + py * leg) / dist2
            nx, ny = -dy, dx  # out of the cone: to the leg's left
        else:  # the right leg
            dx = (px * leg + py * radius) / dist2
            dy = (-px * radius + py * leg) / dist2
            nx, ny = dy, -dx  # out of the cone: to the leg's right
        proj = wx * dx + wy * dy
        return proj * dx - wx, proj * dy - wy, nx, ny
    # already overlapping: leave within one sample
    ex, ey = wx - px / sample, wy - py / sample
    el = math.sqrt(ex * ex + ey * ey)
    if el == 0.0:
        ex, ey, el = -px, -py, math.sqrt(dist2)
        if el == 0.0:
            ex, ey, el = 1.0, 0.0, 1.0
    nx, ny = ex / el, ey / el
    s = radius / sample - el
    return s * nx, s * ny, nx, ny


@njit(cache=True, inline="always", **NO_ALLOC)
def _on_line(
    lines: NDArray[np.float64],
    i: int,
    shift: float,
    speed: float,
    gx: float,
    gy: float,
) -> tuple[bool, float, float]:  # pragma: no cover - compiled
    """The point of line ``i``'s boundary nearest ``g`` that satisfies lines ``< i``."""
    qx, qy = lines[i, 0] - shift * lines[i, 2], lines[i, 1] - shift * lines[i, 3]
    nx, ny = lines[i, 2], lines[i, 3]
    dx, dy = -ny, nx  # along the boundary
    b = qx * dx + qy * dy
    disc = b * b - (qx * qx + qy * qy - speed * speed)
    if disc < 0.0:
        return False, 0.0, 0.0
    root = math.sqrt(disc)
    lo, hi = -b - root, -b + root
    for j in range(i):
        qjx, qjy = lines[j, 0] - shift * lines[j, 2], lines[j, 1] - shift * lines[j, 3]
        den = dx * lines[j, 2] + dy * lines[j, 3]
        num = (qjx - qx) * lines[j, 2] + (qjy - qy) * lines[j, 3]
        if abs(den) <= 1e-12:
            if num > 0.0:  # parallel and on the wrong side
                return False, 0.0, 0.0
            continue
        t = num / den
        if den > 0.0:
            lo = max(lo, t)
        else:
            hi = min(hi, t)
        if lo > hi:
            return False, 0.0, 0.0
    t = (gx - qx) * dx + (gy - qy) * dy
    t = min(max(t, lo), hi)
    return True, qx + t * dx, qy + t * dy


@njit(cache=True, **NO_ALLOC)
def _lp(
    lines: NDArray[np.float64], m: int, shift: float, speed: float, gx: float, gy: float
) -> tuple[bool, float, float]:  # pragma: no cover - compiled
    """Closest point to ``g`` within ``|u| <= speed`` and the half-planes, or ``False``.

    Each half-plane is moved back by ``shift`` [m/s] along its normal.
    """
    ux, uy = gx, gy
    s = math.sqrt(ux * ux + uy * uy)
    if s > speed:
        ux, uy = ux * speed / s, uy * speed / s
    for i in range(m):
        qx, qy = lines[i, 0] - shift * lines[i, 2], lines[i, 1] - shift * lines[i, 3]
        if (ux - qx) * lines[i, 2] + (uy - qy) * lines[i, 3] < 0.0:
            ok, ux, uy = _on_line(lines, i, shift, speed, gx, gy)
            if not ok:
                return False, 0.0, 0.0
    return True, ux, uy


@njit(cache=True, **NO_ALLOC)
def orca_solve(
    lines: NDArray[np.float64], m: int, speed: float, gx: float, gy: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """The velocity nearest ``g`` within ``|u| <= speed`` and the ``m`` half-planes.

    ``lines[i] = (qx, qy, nx, ny)``: allowed is ``(u - q) . n >= 0``. Returns
    ``(ux, uy, 0)``, or ``(ux, uy, 1)`` for the velocity that violates the worst
    half-plane least when no velocity satisfies them all.
    """
    ok, ux, uy = _lp(lines, m, 0.0, speed, gx, gy)
    if ok:
        return ux, uy, 0
    # moved back by more than every line's offset q . n, every half-plane holds u = 0
    lo, hi = 0.0, 0.0
    for i in range(m):
        hi = max(hi, lines[i, 0] * lines[i, 2] + lines[i, 1] * lines[i, 3])
    hi += 1e-12
    ok, bx, by = _lp(lines, m, hi, speed, gx, gy)
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        ok, x, y = _lp(lines, m, mid, speed, gx, gy)
        if ok:
            hi, bx, by = mid, x, y
        else:
            lo = mid
    return bx, by, 1


@njit(**_STEP)
def orca_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """ORCA among the neighbours of the team block, towards the goal."""
    x, y, th = obs[O_X], obs[O_Y], obs[O_THETA]
    d = params[R.d]
    c, s = math.cos(th), math.sin(th)
    px, py = x + d * c, y + d * s
    gx, gy = obs[O_GOAL_X] - px, obs[O_GOAL_Y] - py
    dist = math.sqrt(gx * gx + gy * gy)
    if dist <= params[R.stop_radius]:
        return 0.0, 0.0, 3
    umax = params[R.u_max]
    k = params[R.k_goal]
    prefx, prefy = k * gx, k * gy
    sp = math.sqrt(prefx * prefx + prefy * prefy)
    if sp > umax:
        prefx, prefy = prefx * umax / sp, prefy * umax / sp
    ux, uy, mode = prefx, prefy, 0
    at = team_at(obs)
    n_read = int(obs[OBS_HEADER + N_READINGS_AT])
    if (at >= 0 and obs[at + T_N] > 0.0) or n_read > 0:
        v0, om0 = obs[at + T_V], obs[at + T_OMEGA]
        own_ux = v0 * c - d * om0 * s
        own_uy = v0 * s + d * om0 * c
        lines = np.empty((MAX_NEIGHBOURS + n_read, 4))
        n = min(int(obs[at + T_N]), MAX_NEIGHBOURS) if at >= 0 else 0
        r_own = (obs[at + T_RADIUS] if at >= 0 else 0.0) + d + params[R.margin]
        if n > 0:  # keep right: turn the preferred velocity clockwise
            cb, sb = math.cos(params[R.keep_right]), math.sin(params[R.keep_right])
            prefx, prefy = cb * prefx + sb * prefy, -sb * prefx + cb * prefy
        for j in range(n):
            b = at + T_NEIGHBOURS + NEIGHBOUR_FIELDS * j
            ncs, nsn = obs[b + 7], obs[b + 8]  # cos, sin of its heading
            qx, qy = obs[b] + d * ncs, obs[b + 1] + d * nsn
            nux = obs[b + 3] * ncs - d * obs[b + 4] * nsn
            nuy = obs[b + 3] * nsn + d * obs[b + 4] * ncs
            radius = r_own + obs[b + 5] + d + params[R.margin]
            cx, cy, nx, ny = orca_halfplane(
                qx - px, qy - py, own_ux - nux, own_uy - nuy, radius, params[R.tau], dt
            )
            f = 0.5 if obs[b + 6] != 0.0 else 1.0
            lines[j, 0] = own_ux + f * cx
            lines[j, 1] = own_uy + f * cy
            lines[j, 2] = nx
            lines[j, 3] = ny
        m = n
        block = obs[OBS_HEADER:]
        for i in range(n_read):  # obstacle points seen, other than the listed robots
            ox, oy = reading_point(block, i, x, y, th)
            if not ox < math.inf:
                continue
            mine = False
            for j in range(n):
                b = at + T_NEIGHBOURS + NEIGHBOUR_FIELDS * j
                ex, ey = ox - obs[b], oy - obs[b + 1]
                if ex * ex + ey * ey <= (obs[b + 5] + 0.02) ** 2:
                    mine = True
            if mine:
                continue
            ex, ey = ox - px, oy - py
            dist = math.sqrt(ex * ex + ey * ey)
            if dist <= 0.0:
                continue
            ex, ey = ex / dist, ey / dist
            # the speed towards the point may close at most its gap within tau_obstacle
            reach = max(0.0, dist - r_own) / params[R.tau_obstacle]
            lines[m, 0] = ex * reach
            lines[m, 1] = ey * reach
            lines[m, 2] = -ex
            lines[m, 3] = -ey
            m += 1
        ux, uy, bad = orca_solve(lines, m, umax, prefx, prefy)
        mode = 2 if bad else (1 if (ux - prefx) ** 2 + (uy - prefy) ** 2 > 1e-18 else 0)
    v = ux * c + uy * s
    om = (-ux * s + uy * c) / d
    return _clamp(v, params[R.v_max]), _clamp(om, params[R.omega_max]), mode


FORMATION = Law(
    "formation",
    FormationConfig,
    "leader-follower l-psi formation (Desai, Ostrowski, Kumar): hold a distance and bearing",
    formation_step,
    modes=FORMATION_MODES,
)
ORCA = Law(
    "orca",
    OrcaConfig,
    "reciprocal collision avoidance (ORCA) among the team, towards the goal",
    orca_step,
    modes=ORCA_MODES,
)


def register_team_laws() -> None:
    """Register the team laws (``formation``, ``orca``)."""
    from ..registry import register

    register(FORMATION)
    register(ORCA)

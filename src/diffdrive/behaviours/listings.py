"""The obstacle-avoidance laws of listings A.6-A.8 as their code computes them.

The behaviours of :mod:`diffdrive.behaviours` follow the thesis's equations, with wrapped
heading errors, speeds projected on the heading and a choice of side kept per boundary. The
thesis's own runs (Figs 5.4, 5.7, 5.9) come from its MATLAB listings, which compute something
slightly different. These laws are those listings, written in SI units, so that a packaged
``listing/A.6`` .. ``listing/A.8`` scenario reproduces the listing's path. Run them with
``simulation.integrator: semi_implicit`` and a 0.1 s step, as the listings update.

What every listing does, and these laws with it:

- heading errors are never wrapped: ``e = atan2(...) - theta`` with ``theta`` unwrapped;
- the nearest obstacle point is found by scanning each wall at 0.01 cm spacing, keeping the
  first point strictly nearer than the best so far, starting from 100 cm: the laws snap the
  sensed nearest point to that grid (``grid``; for a straight wall the nearest grid point is
  the grid point nearest to the foot of the perpendicular) and, when nothing lies nearer than
  ``search_radius``, take ``search_radius`` as the distance and keep the previous point;
- go to goal is ``v = k_s d``, ``omega = k_theta e`` (no ``cos e`` on the speed); avoid is
  ``v = k_o d_o``, ``omega = -k_theta_o (atan2(y_o - y, x_o - x) - theta)``.

Listing A.6 (``listing.switched``)
    Go to goal while ``d_o > d_switch``, else avoid; the speed is then clamped to
    ``[0, v_max]``. The listing names a second threshold (12 cm) in an ``elseif`` that is
    always true, so only ``d_switch`` acts.
Listing A.7 (``listing.blending``)
    ``sigma = 1 - exp(-gamma d_o)``, ``v = min(v_max, k_s sigma d - k_o2 (1 - sigma) d_o^2)``
    (the listing squares ``d_o``: 0.1 /(cm s) is ``k_o2 = 10`` /(m s)), ``omega = sigma
    k_theta e - (1 - sigma) k_theta_o e_o``.
Listing A.8 (``listing.boundary``)
    Avoid below ``d_avoid``; between ``d_avoid`` and ``d_follow`` follow the wall at
    ``v = k_o d_o``, ``omega = k_theta (atan2(y_o - y, x_o - x) +- pi/2 - theta)``, with ``+``
    when the goal's bearing is >= 0 (re-decided every sample), and set ``d_tau`` to the goal
    distance; beyond ``d_follow`` go to goal only while the goal is nearer than ``d_tau``
    (first 2 m), otherwise keep the previous command (mode ``hold``). The ``+ pi/2`` turns the
    heading towards the obstacle side of the tangent, which is why the listing's robot enters
    the pocket of walls and comes out again.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .._jit import WITH_REFCOUNT
from ..law import Law, declare, index_of, param
from ..observation import O_GOAL_X, O_GOAL_Y, O_THETA, O_X, O_Y, OBS_HEADER
from .common import nearest_obstacle

__all__ = [
    "LISTING_LAWS",
    "ListingBlendingConfig",
    "ListingBoundaryConfig",
    "ListingSwitchedConfig",
    "register_listings",
]

_STEP = {"cache": True, "error_model": "numpy", **WITH_REFCOUNT}

_GRID_DOC = (
    "Spacing of the listing's scan of each wall (0.01 cm); the sensed nearest point is "
    "snapped to it. 0 keeps the exact point"
)
_SEARCH_DOC = (
    "The listing's starting best distance (100 cm): nothing nearer and the last point is kept"
)


@declare
class ListingSwitchedConfig:
    """Listing A.6: switch between go to goal and avoid at one distance."""

    k_s: float = param(0.1, unit="1/s", gt=0, doc="Go-to-goal speed gain: v = k_s d")
    k_theta: float = param(0.7, unit="1/s", gt=0, doc="Heading gain of both behaviours")
    k_o: float = param(0.1, unit="1/s", ge=0, doc="Avoid speed gain: v = k_o d_o")
    d_switch: float = param(0.10, unit="m", gt=0, doc="Avoid at or below this distance")
    v_max: float = param(0.1, unit="m/s", gt=0, inf=True, doc="Speed cap (also no reversing)")
    grid: float = param(1e-4, unit="m", ge=0, doc=_GRID_DOC)
    search_radius: float = param(1.0, unit="m", gt=0, doc=_SEARCH_DOC)


@declare
class ListingBlendingConfig:
    """Listing A.7: go to goal and avoid weighed by sigma = 1 - exp(-gamma d_o)."""

    k_s: float = param(0.1, unit="1/s", gt=0, doc="Go-to-goal speed gain")
    k_theta: float = param(1.0, unit="1/s", gt=0, doc="Go-to-goal heading gain")
    k_o2: float = param(
        10.0, unit="1/(m s)", ge=0, doc="Gain on d_o squared in the speed (0.1 /(cm s))"
    )
    k_theta_o: float = param(1.0, unit="1/s", ge=0, doc="Avoid heading gain")
    gamma: float = param(20.0, unit="1/m", gt=0, doc="Blending rate (0.2 /cm)")
    v_max: float = param(0.2, unit="m/s", gt=0, inf=True, doc="Speed cap (reversing allowed)")
    grid: float = param(1e-4, unit="m", ge=0, doc=_GRID_DOC)
    search_radius: float = param(1.0, unit="m", gt=0, doc=_SEARCH_DOC)


@declare
class ListingBoundaryConfig:
    """Listing A.8: avoid, follow the wall, or go to goal with the d_tau rule."""

    k_s: float = param(0.1, unit="1/s", gt=0, doc="Go-to-goal speed gain")
    k_theta: float = param(7.0, unit="1/s", gt=0, doc="Heading gain of every mode")
    k_o: float = param(0.5, unit="1/s", ge=0, doc="Speed gain near the wall: v = k_o d_o")
    d_avoid: float = param(0.04, unit="m", gt=0, doc="Avoid below this distance")
    d_follow: float = param(0.07, unit="m", gt=0, doc="Follow up to this distance")
    d_tau: float = param(2.0, unit="m", gt=0, doc="Goal distance to beat before any follow")
    grid: float = param(1e-4, unit="m", ge=0, doc=_GRID_DOC)
    search_radius: float = param(1.0, unit="m", gt=0, doc=_SEARCH_DOC)


_S = index_of(ListingSwitchedConfig)
_B = index_of(ListingBlendingConfig)
_F = index_of(ListingBoundaryConfig)
# state slots shared by the three laws: the last obstacle point, then A.8's memory
_PX, _PY, _V, _W, _DTAU, _STARTED = 0, 1, 2, 3, 4, 5


@njit(cache=True)
def _snap(value: float, grid: float) -> float:  # pragma: no cover - compiled
    if grid <= 0.0:
        return value
    return round(value / grid) * grid


@njit(cache=True)
def listing_nearest(
    obs: NDArray[np.float64],
    state: NDArray[np.float64],
    grid: float,
    search_radius: float,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """``(d_o, x_o, y_o)`` as the listings' scan finds them (module notes)."""
    x, y, theta = obs[O_X], obs[O_Y], obs[O_THETA]
    d, px, py = nearest_obstacle(obs[OBS_HEADER:], x, y, theta)
    if d < math.inf:
        px, py = _snap(px, grid), _snap(py, grid)
        d = math.sqrt((px - x) * (px - x) + (py - y) * (py - y))
    if not d < search_radius:
        return search_radius, state[_PX], state[_PY]
    state[_PX], state[_PY] = px, py
    return d, px, py


@njit(**_STEP)
def listing_switched_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Listing A.6: go to goal beyond ``d_switch``, avoid within it; ``v`` in ``[0, v_max]``."""
    x, y, theta = obs[O_X], obs[O_Y], obs[O_THETA]
    d_o, xo, yo = listing_nearest(obs, state, params[_S.grid], params[_S.search_radius])
    ex, ey = obs[O_GOAL_X] - x, obs[O_GOAL_Y] - y
    if d_o > params[_S.d_switch]:
        v = params[_S.k_s] * math.sqrt(ex * ex + ey * ey)
        w = params[_S.k_theta] * (math.atan2(ey, ex) - theta)
        mode = 0
    else:
        eox, eoy = xo - x, yo - y
        v = params[_S.k_o] * math.sqrt(eox * eox + eoy * eoy)
        w = -params[_S.k_theta] * (math.atan2(eoy, eox) - theta)
        mode = 1
    v = min(params[_S.v_max], v) if v > 0.0 else 0.0
    return v, w, mode


@njit(**_STEP)
def listing_blending_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Listing A.7: the blend with ``d_o`` squared in the speed."""
    x, y, theta = obs[O_X], obs[O_Y], obs[O_THETA]
    d_o, xo, yo = listing_nearest(obs, state, params[_B.grid], params[_B.search_radius])
    ex, ey = obs[O_GOAL_X] - x, obs[O_GOAL_Y] - y
    eox, eoy = xo - x, yo - y
    sigma = 1.0 - math.exp(-params[_B.gamma] * d_o)
    v = params[_B.k_s] * sigma * math.sqrt(ex * ex + ey * ey) - params[_B.k_o2] * (1.0 - sigma) * (
        eox * eox + eoy * eoy
    )
    v = min(params[_B.v_max], v)
    w = sigma * params[_B.k_theta] * (math.atan2(ey, ex) - theta) - params[_B.k_theta_o] * (
        1.0 - sigma
    ) * (math.atan2(eoy, eox) - theta)
    return v, w, 0


@njit(**_STEP)
def listing_boundary_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Listing A.8: avoid, follow, go to goal while nearer than ``d_tau``, or hold."""
    if state[_STARTED] == 0.0:
        state[_STARTED] = 1.0
        state[_DTAU] = params[_F.d_tau]
    x, y, theta = obs[O_X], obs[O_Y], obs[O_THETA]
    d_o, xo, yo = listing_nearest(obs, state, params[_F.grid], params[_F.search_radius])
    ex, ey = obs[O_GOAL_X] - x, obs[O_GOAL_Y] - y
    eox, eoy = xo - x, yo - y
    k_theta = params[_F.k_theta]
    d_goal = math.sqrt(ex * ex + ey * ey)
    v, w, mode = state[_V], state[_W], 3
    if d_goal < state[_DTAU] and d_o > params[_F.d_follow]:
        v = params[_F.k_s] * d_goal
        w = k_theta * (math.atan2(ey, ex) - theta)
        mode = 0
    if params[_F.d_avoid] <= d_o <= params[_F.d_follow]:
        v = params[_F.k_o] * math.sqrt(eox * eox + eoy * eoy)
        side = 0.5 * math.pi if math.atan2(ey, ex) >= 0.0 else -0.5 * math.pi
        w = k_theta * (math.atan2(eoy, eox) + side - theta)
        state[_DTAU] = d_goal
        mode = 1
    if d_o < params[_F.d_avoid]:
        v = params[_F.k_o] * math.sqrt(eox * eox + eoy * eoy)
        w = -k_theta * (math.atan2(eoy, eox) - theta)
        mode = 2
    state[_V], state[_W] = v, w
    return v, w, mode


_STATE = ("x_o", "y_o", "v", "omega", "d_tau", "started")

#: The three listing laws, registered with the built-ins.
LISTING_LAWS = (
    Law(
        "listing.switched",
        ListingSwitchedConfig,
        "listing A.6 as its code computes (switching, unwrapped)",
        listing_switched_step,
        state=_STATE,
        modes=("go-to-goal", "avoid"),
    ),
    Law(
        "listing.blending",
        ListingBlendingConfig,
        "listing A.7 as its code computes (blending, d_o squared)",
        listing_blending_step,
        state=_STATE,
        modes=("blending",),
    ),
    Law(
        "listing.boundary",
        ListingBoundaryConfig,
        "listing A.8 as its code computes (boundary following, side per sample)",
        listing_boundary_step,
        state=_STATE,
        modes=("go-to-goal", "follow", "avoid", "hold"),
    ),
)


def register_listings() -> None:
    """Register the listing laws (the registry does this with the other built-ins)."""
    from ..registry import register

    for law in LISTING_LAWS:
        register(law)

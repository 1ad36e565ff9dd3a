"""The one compiled entry point the simulator calls for every built-in controller.

Adding a controller: write its compiled command function, give it a new kernel id, add one
branch to :func:`control_step` and one :func:`~diffdrive.registry.register` line.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from .._jit import WITH_REFCOUNT
from ..behaviours.dispatch import BEHAVIOUR_KIND_BASE, behaviour_step, register_behaviours
from .astolfi import ASTOLFI_KIND, ASTOLFI_MODES, AstolfiConfig, astolfi_command
from .cartesian import CARTESIAN_KIND, CartesianConfig, cartesian_command
from .constant import CONSTANT_KIND, ConstantConfig
from .cruise import CRUISE_KIND, CruiseConfig, cruise_command
from .path import (
    PATH_KIND,
    PURE_PURSUIT_KIND,
    PathConfig,
    PurePursuitConfig,
    path_command,
    pure_pursuit_command,
)
from .posture import POSTURE_KIND, POSTURE_MODES, PostureConfig, posture_command

__all__ = ["control_step", "goal_vector", "register_builtins"]


def goal_vector(goal: ArrayLike) -> NDArray[np.float64]:
    """Pack a goal ``[x, y]`` or ``[x, y, theta]`` as ``[x, y, theta, has_theta]``."""
    g = np.asarray(goal, dtype=float).ravel()
    if g.shape not in {(2,), (3,)}:
        raise ValueError(f"goal must be [x, y] or [x, y, theta], got shape {g.shape}")
    if g.size == 3:
        return np.array([g[0], g[1], g[2], 1.0])
    return np.array([g[0], g[1], 0.0, 0.0])


@njit(cache=True, **WITH_REFCOUNT)
def control_step(
    kind: int,
    params: NDArray[np.float64],
    state: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    goal: NDArray[np.float64],
    t: float,
    dt: float,
    obs: NDArray[np.float64],
) -> tuple[float, float]:  # pragma: no cover - compiled
    """Return ``(v, omega)`` of built-in controller ``kind``; may update ``state`` in place.

    ``obs`` holds the control sample's range readings (layout in :mod:`diffdrive.observation`);
    the go-to-goal controllers ignore it.
    """
    if kind >= BEHAVIOUR_KIND_BASE:
        return behaviour_step(kind, params, state, x, y, theta, goal, t, dt, obs)
    if kind == CONSTANT_KIND:
        return params[0], params[1]
    if kind == CARTESIAN_KIND:
        return cartesian_command(params, x, y, theta, goal[0], goal[1])
    if kind == POSTURE_KIND:
        return posture_command(params, state, x, y, theta, goal)
    if kind == ASTOLFI_KIND:
        return astolfi_command(params, state, x, y, theta, goal)
    if kind == PATH_KIND:
        return path_command(params, state, x, y, theta)
    if kind == PURE_PURSUIT_KIND:
        return pure_pursuit_command(params, state, x, y, theta)
    if kind == CRUISE_KIND:
        return cruise_command(params, x, y, theta, goal[0], goal[1])
    return math.nan, math.nan


def register_builtins() -> None:
    """Register the compiled controllers and behaviours; called by the registry."""
    from ..registry import register

    register_behaviours()
    register("constant", ConstantConfig, CONSTANT_KIND, "open-loop constant v and omega")
    register("cartesian", CartesianConfig, CARTESIAN_KIND, "go to a point (eqs 4.20-4.29)")
    register(
        "posture",
        PostureConfig,
        POSTURE_KIND,
        "go to a pose by a running reference (4.34-4.46)",
        modes=POSTURE_MODES,
    )
    register(
        "astolfi",
        AstolfiConfig,
        ASTOLFI_KIND,
        "go to a pose in polar coordinates (Astolfi)",
        modes=ASTOLFI_MODES,
    )
    register("path", PathConfig, PATH_KIND, "waypoints as cartesian goals with a look-ahead (4.5)")
    register("pure_pursuit", PurePursuitConfig, PURE_PURSUIT_KIND, "pure pursuit along waypoints")
    register("cruise", CruiseConfig, CRUISE_KIND, "commanded speed and heading (eq 4.10)")

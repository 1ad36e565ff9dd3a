"""The built-in controllers as laws: one compiled step each, registered explicitly.

Each step has the one signature of :mod:`diffdrive.law`,
``step(params, state, obs, dt) -> (v, omega, mode)``; the simulator compiles its loop once
per law with the step inlined.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .._jit import WITH_REFCOUNT
from ..law import Law, goal_vector, index_of
from ..observation import O_GOAL_X, O_GOAL_Y, O_THETA, O_X, O_Y
from .astolfi import ASTOLFI_MODES, AstolfiConfig, astolfi_command
from .cartesian import CartesianConfig, cartesian_command
from .constant import ConstantConfig
from .cruise import CruiseConfig, cruise_command
from .path import PathConfig, PurePursuitConfig, path_command, pure_pursuit_command
from .posture import POSTURE_MODES, PostureConfig, posture_command
from .tracking import TRACKING

__all__ = ["BUILTIN_CONTROLLERS", "goal_vector", "register_builtins"]

_CONSTANT = index_of(ConstantConfig)
_CARTESIAN = index_of(CartesianConfig)
_STEP = {"cache": True, "error_model": "numpy", **WITH_REFCOUNT}


@njit(**_STEP)
def constant_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Open loop: ``(v, omega)`` as configured."""
    return params[_CONSTANT.v], params[_CONSTANT.omega], 0


@njit(**_STEP)
def cartesian_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """The cartesian law (eqs 4.20-4.29) on the observed pose and goal."""
    v, w = cartesian_command(
        params,
        obs[O_X],
        obs[O_Y],
        obs[O_THETA],
        obs[O_GOAL_X],
        obs[O_GOAL_Y],
        params[_CARTESIAN.wrap_heading_error] != 0.0,
    )
    return v, w, 0


@njit(**_STEP)
def posture_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """The posture law (eqs 4.34-4.46); the mode is the last state float."""
    goal = obs[O_GOAL_X : O_GOAL_X + 4]
    v, w = posture_command(params, state, obs[O_X], obs[O_Y], obs[O_THETA], goal)
    return v, w, int(state[state.shape[0] - 1])


@njit(**_STEP)
def astolfi_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Astolfi's polar law; the mode is the last state float."""
    goal = obs[O_GOAL_X : O_GOAL_X + 4]
    v, w = astolfi_command(params, state, obs[O_X], obs[O_Y], obs[O_THETA], goal)
    return v, w, int(state[state.shape[0] - 1])


@njit(**_STEP)
def path_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Waypoints as cartesian goals; the mode is the index of the waypoint aimed at."""
    v, w = path_command(params, state, obs[O_X], obs[O_Y], obs[O_THETA])
    return v, w, int(state[state.shape[0] - 1])


@njit(**_STEP)
def pure_pursuit_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Pure pursuit along the waypoints; the mode is the index of the waypoint aimed at."""
    v, w = pure_pursuit_command(params, state, obs[O_X], obs[O_Y], obs[O_THETA])
    return v, w, int(state[state.shape[0] - 1])


@njit(**_STEP)
def cruise_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Commanded speed and heading (eq 4.10)."""
    v, w = cruise_command(params, obs[O_X], obs[O_Y], obs[O_THETA], obs[O_GOAL_X], obs[O_GOAL_Y])
    return v, w, 0


#: The built-in controllers (the behaviours are in :mod:`diffdrive.behaviours.dispatch`).
BUILTIN_CONTROLLERS = (
    Law("constant", ConstantConfig, "open-loop constant v and omega", constant_step),
    Law("cartesian", CartesianConfig, "go to a point (eqs 4.20-4.29)", cartesian_step),
    Law(
        "posture",
        PostureConfig,
        "go to a pose by a running reference (4.34-4.46)",
        posture_step,
        state=("direction", "mode"),
        modes=POSTURE_MODES,
    ),
    Law(
        "astolfi",
        AstolfiConfig,
        "go to a pose in polar coordinates (Astolfi)",
        astolfi_step,
        state=("direction", "mode"),
        modes=ASTOLFI_MODES,
    ),
    Law(
        "path",
        PathConfig,
        "waypoints as cartesian goals with a look-ahead (4.5)",
        path_step,
        state=("waypoint", "mode"),
    ),
    Law(
        "pure_pursuit",
        PurePursuitConfig,
        "pure pursuit along waypoints",
        pure_pursuit_step,
        state=("waypoint", "mode"),
    ),
    Law("cruise", CruiseConfig, "commanded speed and heading (eq 4.10)", cruise_step),
    TRACKING,
)


def register_builtins() -> None:
    """Register the compiled controllers and behaviours; called by the registry."""
    from ..behaviours.dispatch import BUILTIN_BEHAVIOURS
    from ..registry import register

    for law in (*BUILTIN_CONTROLLERS, *BUILTIN_BEHAVIOURS):
        register(law)

"""The obstacle-avoidance behaviours as laws: one compiled step each.

Each step has the one signature of :mod:`diffdrive.law`; the readings block of the
observation (``obs[OBS_HEADER:]``) goes to the behaviour's command function.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .._jit import WITH_REFCOUNT
from ..law import Law
from ..observation import O_GOAL_X, O_THETA, O_X, O_Y, OBS_HEADER
from .boundary import (
    BOUNDARY_MODES,
    BOUNDARY_STATE,
    BoundaryFollowingConfig,
    Bug2Config,
    boundary_command,
)
from .boundary import S as BOUNDARY_S
from .common import guard_period
from .laws import (
    AvoidConfig,
    BlendingConfig,
    GoToGoalConfig,
    avoid_command,
    blending_command,
    go_to_goal_command,
)
from .switching import SWITCHING_MODES, SWITCHING_STATE, SwitchingConfig, switching_command
from .switching import S as SWITCHING_S
from .vfh import VFH_MODES, VFH_STATE, VFHConfig, vfh_command
from .vfh import S as VFH_S

__all__ = [
    "BEHAVIOURS",
    "BEHAVIOUR_MODES",
    "BUILTIN_BEHAVIOURS",
    "SAFE_BEHAVIOURS",
]

_STEP = {"cache": True, "error_model": "numpy", **WITH_REFCOUNT}


@njit(**_STEP)
def go_to_goal_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Go to goal, blind to obstacles."""
    g, r = obs[O_GOAL_X : O_GOAL_X + 4], obs[OBS_HEADER:]
    v, w = go_to_goal_command(params, obs[O_X], obs[O_Y], obs[O_THETA], g, r)
    return v, w, 0


@njit(**_STEP)
def avoid_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Drive away from the nearest obstacle point seen."""
    g, r = obs[O_GOAL_X : O_GOAL_X + 4], obs[OBS_HEADER:]
    v, w = avoid_command(params, obs[O_X], obs[O_Y], obs[O_THETA], g, r)
    v, w = guard_period(params, r, obs[O_X], obs[O_Y], obs[O_THETA], v, w, dt)
    return v, w, 0


@njit(**_STEP)
def blending_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Go to goal and avoid, blended by the distance to the nearest obstacle point."""
    g, r = obs[O_GOAL_X : O_GOAL_X + 4], obs[OBS_HEADER:]
    v, w = blending_command(params, obs[O_X], obs[O_Y], obs[O_THETA], g, r)
    v, w = guard_period(params, r, obs[O_X], obs[O_Y], obs[O_THETA], v, w, dt)
    return v, w, 0


@njit(**_STEP)
def switching_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Go to goal or avoid, with hysteresis; the mode is kept in the state."""
    g, r = obs[O_GOAL_X : O_GOAL_X + 4], obs[OBS_HEADER:]
    v, w = switching_command(params, state, obs[O_X], obs[O_Y], obs[O_THETA], g, r)
    v, w = guard_period(params, r, obs[O_X], obs[O_Y], obs[O_THETA], v, w, dt)
    return v, w, int(state[SWITCHING_S.mode])


@njit(**_STEP)
def boundary_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Boundary following (and Bug2, by its leave rule); the mode is kept in the state."""
    g, r = obs[O_GOAL_X : O_GOAL_X + 4], obs[OBS_HEADER:]
    v, w = boundary_command(params, state, obs[O_X], obs[O_Y], obs[O_THETA], g, r)
    v, w = guard_period(params, r, obs[O_X], obs[O_Y], obs[O_THETA], v, w, dt)
    return v, w, int(state[BOUNDARY_S.mode])


@njit(**_STEP)
def vfh_step(
    params: NDArray[np.float64], state: NDArray[np.float64], obs: NDArray[np.float64], dt: float
) -> tuple[float, float, int]:  # pragma: no cover - compiled
    """Vector Field Histogram; the mode is kept in the state."""
    g, r = obs[O_GOAL_X : O_GOAL_X + 4], obs[OBS_HEADER:]
    v, w = vfh_command(params, state, obs[O_X], obs[O_Y], obs[O_THETA], g, r)
    v, w = guard_period(params, r, obs[O_X], obs[O_Y], obs[O_THETA], v, w, dt)
    return v, w, int(state[VFH_S.mode])


#: Behaviours that claim safety: with their guard on (the default: the approach guard and the
#: period guard, diffdrive.behaviours.common) and a sensor that sees the nearest obstacle, they
#: keep the footprint off obstacles.
SAFE_BEHAVIOURS = ("avoid", "switching", "blending", "boundary_following", "vfh", "bug2")

#: The built-in behaviours as laws, in the order the comparison lists them.
BUILTIN_BEHAVIOURS = (
    Law(
        "go_to_goal",
        GoToGoalConfig,
        "go to goal, blind to obstacles (5.1-5.2)",
        go_to_goal_step,
        modes=("go_to_goal",),
    ),
    Law(
        "avoid",
        AvoidConfig,
        "drive away from the nearest obstacle (5.3-5.7)",
        avoid_step,
        modes=("avoid",),
    ),
    Law(
        "switching",
        SwitchingConfig,
        "go to goal or avoid, with hysteresis (5.1)",
        switching_step,
        state=SWITCHING_STATE,
        modes=SWITCHING_MODES,
    ),
    Law(
        "blending",
        BlendingConfig,
        "go to goal and avoid, blended (5.8-5.10)",
        blending_step,
        modes=("blending",),
    ),
    Law(
        "boundary_following",
        BoundaryFollowingConfig,
        "follow obstacle boundaries with the d_tau leave rule (5.3)",
        boundary_step,
        state=BOUNDARY_STATE,
        modes=BOUNDARY_MODES,
    ),
    Law(
        "vfh",
        VFHConfig,
        "Vector Field Histogram (VFH+ style) from range readings",
        vfh_step,
        state=VFH_STATE,
        modes=VFH_MODES,
    ),
    Law(
        "bug2",
        Bug2Config,
        "Bug2: follow boundaries, leave on the start-goal line",
        boundary_step,
        state=BOUNDARY_STATE,
        modes=BOUNDARY_MODES,
    ),
)

#: Registered behaviour names, in the order the comparison lists them.
BEHAVIOURS = tuple(law.name for law in BUILTIN_BEHAVIOURS)

#: Mode names of each behaviour (the mode code is the index).
BEHAVIOUR_MODES: dict[str, tuple[str, ...]] = {law.name: law.modes for law in BUILTIN_BEHAVIOURS}

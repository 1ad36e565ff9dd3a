"""The compiled entry point of the obstacle-avoidance behaviours (kernel ids 20 and up).

:func:`diffdrive.controllers.dispatch.control_step` hands every kind ``>= BEHAVIOUR_KIND_BASE``
to :func:`behaviour_step`. Adding a behaviour: its compiled step, a kernel id, one branch
here and one ``register`` line below.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..registry import register
from .boundary import (
    BOUNDARY_KIND,
    BOUNDARY_MODES,
    BUG2_KIND,
    BoundaryFollowingConfig,
    Bug2Config,
    boundary_command,
)
from .laws import (
    AVOID_KIND,
    BLENDING_KIND,
    GO_TO_GOAL_KIND,
    AvoidConfig,
    BlendingConfig,
    GoToGoalConfig,
    avoid_command,
    blending_command,
    go_to_goal_command,
)
from .switching import SWITCHING_KIND, SWITCHING_MODES, SwitchingConfig, switching_command
from .vfh import VFH_KIND, VFH_MODES, VFHConfig, vfh_command

__all__ = [
    "BEHAVIOURS",
    "BEHAVIOUR_KIND_BASE",
    "BEHAVIOUR_MODES",
    "SAFE_BEHAVIOURS",
    "behaviour_step",
]

BEHAVIOUR_KIND_BASE = 20

#: Registered behaviour names, in the order the comparison lists them.
BEHAVIOURS = (
    "go_to_goal",
    "avoid",
    "switching",
    "blending",
    "boundary_following",
    "vfh",
    "bug2",
)

#: Mode names of each behaviour (the mode code is the index).
BEHAVIOUR_MODES: dict[str, tuple[str, ...]] = {
    "go_to_goal": ("go_to_goal",),
    "avoid": ("avoid",),
    "switching": SWITCHING_MODES,
    "blending": ("blending",),
    "boundary_following": BOUNDARY_MODES,
    "vfh": VFH_MODES,
    "bug2": BOUNDARY_MODES,
}


@njit(cache=True)
def behaviour_step(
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
    """Return ``(v, omega)`` of behaviour ``kind`` from the pose estimate and ``obs``."""
    if kind == GO_TO_GOAL_KIND:
        return go_to_goal_command(params, x, y, theta, goal, obs)
    if kind == AVOID_KIND:
        return avoid_command(params, x, y, theta, goal, obs)
    if kind == SWITCHING_KIND:
        return switching_command(params, state, x, y, theta, goal, obs)
    if kind == BLENDING_KIND:
        return blending_command(params, x, y, theta, goal, obs)
    if kind == BOUNDARY_KIND or kind == BUG2_KIND:
        return boundary_command(params, state, x, y, theta, goal, obs)
    if kind == VFH_KIND:
        return vfh_command(params, state, x, y, theta, goal, obs)
    return math.nan, math.nan


#: Behaviours that claim safety: with their approach guard on (the default) and a sensor that
#: sees the nearest obstacle, they keep the footprint off obstacles (diffdrive.behaviours.common).
SAFE_BEHAVIOURS = ("avoid", "switching", "boundary_following", "vfh", "bug2")

_SUMMARIES = {
    "go_to_goal": "go to goal, blind to obstacles (5.1-5.2)",
    "avoid": "drive away from the nearest obstacle (5.3-5.7)",
    "switching": "go to goal or avoid, with hysteresis (5.1)",
    "blending": "go to goal and avoid, blended (5.8-5.10)",
    "boundary_following": "follow obstacle boundaries with the d_tau leave rule (5.3)",
    "vfh": "Vector Field Histogram (VFH+ style) from range readings",
    "bug2": "Bug2: follow boundaries, leave on the start-goal line",
}
_SPECS = {
    "go_to_goal": (GoToGoalConfig, GO_TO_GOAL_KIND),
    "avoid": (AvoidConfig, AVOID_KIND),
    "switching": (SwitchingConfig, SWITCHING_KIND),
    "blending": (BlendingConfig, BLENDING_KIND),
    "boundary_following": (BoundaryFollowingConfig, BOUNDARY_KIND),
    "vfh": (VFHConfig, VFH_KIND),
    "bug2": (Bug2Config, BUG2_KIND),
}


def register_behaviours() -> None:
    """Register the compiled behaviours; called by the registry."""
    for name in BEHAVIOURS:
        cls, kind = _SPECS[name]
        register(name, cls, kind, _SUMMARIES[name], modes=BEHAVIOUR_MODES[name])

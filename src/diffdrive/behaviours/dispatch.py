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

__all__ = ["BEHAVIOUR_KIND_BASE", "behaviour_step"]

BEHAVIOUR_KIND_BASE = 20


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
    return math.nan, math.nan

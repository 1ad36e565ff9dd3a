"""A compiled kinematic closed loop for the controller tests (the simulator is tested elsewhere)."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from diffdrive.controllers.base import CONTROLLER_STATE_SIZE
from diffdrive.controllers.dispatch import control_step, goal_vector
from diffdrive.kinematics import step_pose
from diffdrive.observation import obs_size

NO_READINGS = obs_size(0)  # a compile-time constant for the loop


# Not cached: numba's cache does not notice changes in the functions a kernel calls from other
# modules (numba issue #1833), and this loop calls every built-in controller.
@njit
def _loop(kind, params, state, x, y, theta, goal, dt, n_steps):
    out = np.empty((n_steps + 1, 5))
    obs = np.zeros(NO_READINGS)
    out[0, 0], out[0, 1], out[0, 2] = x, y, theta
    for k in range(n_steps):
        v, omega = control_step(kind, params, state, x, y, theta, goal, k * dt, dt, obs)
        out[k, 3], out[k, 4] = v, omega
        x, y, theta = step_pose(x, y, theta, v, omega, dt, 1)  # exact arc
        out[k + 1, 0], out[k + 1, 1], out[k + 1, 2] = x, y, theta
    out[n_steps, 3], out[n_steps, 4] = np.nan, np.nan
    return out


def run_closed_loop(controller, start, goal, dt, n_steps):
    """Rows ``(x, y, theta, v, omega)``: the pose at step k and the command issued there."""
    controller.reset()
    state = np.zeros(CONTROLLER_STATE_SIZE)
    out = _loop(
        controller.spec.kind,
        controller.params,
        state,
        float(start[0]),
        float(start[1]),
        float(start[2]),
        goal_vector(goal),
        dt,
        n_steps,
    )
    controller.state[:] = state
    return out


@pytest.fixture(scope="session")
def closed_loop():
    return run_closed_loop

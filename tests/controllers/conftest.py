"""A compiled kinematic closed loop for the controller tests (the simulator is tested elsewhere)."""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from diffdrive.kinematics import step_pose
from diffdrive.law import goal_vector, state_size
from diffdrive.observation import obs_size

OBS_LEN = obs_size(0)


# Not cached: the law's step is an argument here (a first-class function), which numba
# cannot cache; this loop only exists for the tests.
@njit
def _loop(step, params, state, x, y, theta, goal, dt, n_steps):
    out = np.empty((n_steps + 1, 5))
    obs = np.zeros(OBS_LEN)
    obs[4:8] = goal
    out[0, 0], out[0, 1], out[0, 2] = x, y, theta
    for k in range(n_steps):
        obs[0], obs[1], obs[2], obs[3] = k * dt, x, y, theta
        v, omega, _ = step(params, state, obs, dt)
        out[k, 3], out[k, 4] = v, omega
        x, y, theta = step_pose(x, y, theta, v, omega, dt, 1)  # exact arc
        out[k + 1, 0], out[k + 1, 1], out[k + 1, 2] = x, y, theta
    out[n_steps, 3], out[n_steps, 4] = np.nan, np.nan
    return out


def run_closed_loop(controller, start, goal, dt, n_steps):
    """Rows ``(x, y, theta, v, omega)``: the pose at step k and the command issued there."""
    controller.reset()
    state = np.zeros(state_size(controller.law))
    out = _loop(
        controller.law.step,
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

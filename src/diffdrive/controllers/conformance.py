"""A conformance check for registered controllers, in the spirit of Gymnasium's ``check_env``.

:func:`check_controller` builds a registered controller and checks what the simulator relies
on: ``reset()`` is idempotent and restores the behaviour of a fresh controller; the commands are
finite and within ``v_max`` and ``omega_max`` over a grid of poses and goals (including a robot
sitting exactly on its goal); the state stays finite and the right size; and two controllers
built from the same parameters, run through the same closed-loop steps, agree bit for bit.
:func:`check_registered` runs it over every registered entry.

A controller whose configuration has required parameters gives example values through a
``example_params()`` class method on its config class.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..kinematics import step_pose
from ..law import Observation, state_size
from ..registry import make_controller, registered
from .base import CompiledController

__all__ = ["ConformanceError", "check_controller", "check_registered"]

#: Sample time [s] of the closed-loop runs.
CHECK_DT = 0.05
#: Steps of each closed-loop run.
CHECK_STEPS = 200

_GRID_XY = (-2.0, -0.7, 0.0, 0.4, 2.0)
_GRID_THETA = tuple(k * math.pi / 4.0 for k in range(-3, 5))
_GOALS = (
    np.array([0.0, 0.0]),
    np.array([0.3, -0.2, 2.0]),
    np.array([-1.0, 1.0, -math.pi]),
)
_ROLLOUT_STARTS = ((-1.5, 0.5, 0.0), (1.0, -1.0, 2.5), (0.0, 0.0, -1.0), (2.0, 0.0, 0.0))


class ConformanceError(AssertionError):
    """A controller breaks a rule the simulator relies on."""


def _fail(name: str, message: str) -> ConformanceError:
    return ConformanceError(f"controller {name!r}: {message}")


def _limit(controller: CompiledController, field: str) -> float:
    value = getattr(controller.config, field, math.inf)
    return float(value)


def _check_command(
    name: str, controller: CompiledController, command: tuple[float, float], where: str
) -> None:
    v, omega = command
    if not (math.isfinite(v) and math.isfinite(omega)):
        raise _fail(name, f"non-finite command (v={v}, omega={omega}) {where}")
    v_max, omega_max = _limit(controller, "v_max"), _limit(controller, "omega_max")
    if abs(v) > v_max * (1.0 + 1e-12):
        raise _fail(name, f"|v| = {abs(v)} exceeds v_max = {v_max} {where}")
    if abs(omega) > omega_max * (1.0 + 1e-12):
        raise _fail(name, f"|omega| = {abs(omega)} exceeds omega_max = {omega_max} {where}")
    state = getattr(controller, "state", None)
    law = getattr(controller, "law", None)
    if state is None or law is None:
        return
    if state.shape != (state_size(law),):
        raise _fail(name, f"state has shape {state.shape} {where}")
    if not np.all(np.isfinite(controller.state)):
        raise _fail(name, f"state became non-finite {where}: {controller.state}")


def _rollout(
    name: str, controller: CompiledController, start: tuple[float, float, float], goal: NDArray[Any]
) -> NDArray[np.float64]:
    """Run the kinematic closed loop; return the commands, checking each one."""
    x, y, theta = start
    out = np.empty((CHECK_STEPS, 2))
    for k in range(CHECK_STEPS):
        obs = Observation(k * CHECK_DT, CHECK_DT, np.array([x, y, theta]), goal, None)
        command = controller(obs)[:2]
        _check_command(name, controller, command, f"at step {k} of a run from {start}")
        out[k] = command
        x, y, theta = step_pose(x, y, theta, command[0], command[1], CHECK_DT, 1)
    return out


def check_controller(name: str, /, **params: Any) -> None:
    """Check the registered controller ``name`` built with ``params``; raise if it fails.

    Parameters
    ----------
    name : str
        A registered controller name.
    **params
        Its parameters, as for :func:`~diffdrive.registry.make_controller`.

    Raises
    ------
    ConformanceError
        Naming the controller and the rule it breaks.

    Examples
    --------
    >>> check_controller("cartesian", k_s=0.4, k_theta=0.5, v_max=0.1)
    """
    first = make_controller(name, **params)
    second = make_controller(name, **params)

    packed = getattr(first, "params", np.zeros(1))
    if packed.ndim != 1 or packed.dtype != np.float64 or np.isnan(packed).any():
        raise _fail(name, "pack() must give a 1-D float64 array without NaN")

    # reset: zero state, idempotent
    first.reset()
    once = getattr(first, "state", np.zeros(1)).copy()
    first.reset()
    if not (np.array_equal(once, getattr(first, "state", once)) and not once.any()):
        raise _fail(name, "reset() must leave an all-zero state, the same each time")

    # grid of poses and goals, each from a fresh state
    for goal in _GOALS:
        poses = [(gx, gy, th) for gx in _GRID_XY for gy in _GRID_XY for th in _GRID_THETA]
        poses.append((float(goal[0]), float(goal[1]), 0.3))  # sitting on the goal
        for pose in poses:
            first.reset()
            command = first(Observation(0.0, CHECK_DT, np.array(pose), goal, None))[:2]
            _check_command(name, first, command, f"at pose {pose}, goal {goal.tolist()}")

    # closed-loop runs: reset restores a fresh controller's behaviour, bit for bit
    for start in _ROLLOUT_STARTS:
        for goal in _GOALS:
            first.reset()
            a = _rollout(name, first, start, goal)
            first.reset()
            if getattr(first, "state", np.zeros(1)).any():
                raise _fail(name, "reset() after a run must leave an all-zero state")
            b = _rollout(name, first, start, goal)
            second.reset()
            c = _rollout(name, second, start, goal)
            if not np.array_equal(a, b):
                raise _fail(name, f"a run after reset() differs from the first (start {start})")
            if not np.array_equal(a, c):
                raise _fail(name, f"two controllers with equal parameters differ (start {start})")


def check_registered(params: Mapping[str, Mapping[str, Any]] | None = None) -> list[str]:
    """Run :func:`check_controller` over every registered controller; return the names.

    Parameters
    ----------
    params : mapping, optional
        Parameters per controller name. A controller not named gets the ``example_params()``
        of its config class when it has one, and its defaults otherwise.

    Examples
    --------
    >>> "cartesian" in check_registered()
    True
    """
    given = dict(params or {})
    names = []
    for name, spec in sorted(registered().items()):
        if name in given:
            chosen = dict(given[name])
        elif hasattr(spec.config_cls, "example_params"):
            chosen = dict(spec.config_cls.example_params())
        else:
            chosen = {}
        check_controller(name, **chosen)
        names.append(name)
    return names

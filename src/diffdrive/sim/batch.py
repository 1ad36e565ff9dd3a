"""A batch stated as arrays: one scenario, and a start, goal and seed per robot.

``simulate_batch(scenario, starts=..., goals=..., seeds=...)`` runs robot ``i`` as
``simulate(scenario)`` with ``start = starts[i]``, ``goal = goals[i]`` and ``seed = seeds[i]``
would, bit for bit, without building a :class:`~diffdrive.sim.Scenario` per robot. Its result,
a :class:`BatchResult`, holds every run's outcome as arrays (one row per robot) and builds a
robot's :class:`~diffdrive.sim.Trajectory` only when it is asked for; so the Python work of
a batch does not grow with its robots, only the compiled loop's does.

This module holds the result and the checks of the arrays; :mod:`diffdrive.sim.simulate`
runs them, next to the batch of scenarios whose loop they share.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..params import ParameterError
from ..world import WorldError, check_free
from . import kernel as K
from .scenario import Scenario
from .trajectory import Trajectory, TrajectorySequence, _frozen

__all__ = ["BatchResult", "batch_arrays", "from_trajectories", "goal_vectors"]

#: Status codes (``kernel.STATUS_*``) by name, as a trajectory's ``status`` spells them.
STATUS_NAMES = np.array(["running", "goal", "collided", "timeout", "invalid"])


def batch_arrays(
    scenario: Scenario, starts: ArrayLike | None, goals: ArrayLike | None, seeds: ArrayLike | None
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]]:
    """Check the per-robot arrays of an array batch.

    Returns ``starts`` ``(n, 3)``, ``goals`` ``(n, 2)`` or ``(n, 3)`` and ``seeds`` ``(n,)``;
    an omitted one is the scenario's own, repeated.
    """
    if not isinstance(scenario, Scenario):
        raise ParameterError(f"simulate_batch() takes a Scenario, got {type(scenario).__name__}")
    given = {}
    for name, value, widths in (("starts", starts, (3,)), ("goals", goals, (2, 3))):
        if value is None:
            continue
        try:
            arr = np.array(value, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError(f"{name} must be an array of numbers") from None
        if arr.ndim != 2 or arr.shape[1] not in widths:
            want = " or ".join(f"(n, {w})" for w in widths)
            raise ParameterError(f"{name} must have shape {want}, got {arr.shape}")
        if not np.all(np.isfinite(arr)):
            row = int(np.argwhere(~np.isfinite(arr))[0, 0])
            raise ParameterError(f"{name}[{row}] must be finite, got {arr[row].tolist()}")
        given[name] = arr
    if seeds is not None:
        raw = np.asarray(seeds)
        if raw.ndim != 1 or not (raw.size == 0 or np.issubdtype(raw.dtype, np.integer)):
            raise ParameterError(
                f"seeds must be a 1-D array of integers, got {raw.dtype} of shape {raw.shape}"
            )
        if raw.size and raw.min() < 0:
            raise ParameterError(f"seeds must be >= 0, got {int(raw.min())}")
        given["seeds"] = raw.astype(np.int64)
    if not given:
        raise ParameterError("simulate_batch(scenario, ...) needs starts, goals or seeds")
    sizes = {name: len(a) for name, a in given.items()}
    if len(set(sizes.values())) > 1:
        raise ParameterError(
            "starts, goals and seeds must have one row per robot, got "
            + ", ".join(f"{len_} {name}" for name, len_ in sizes.items())
        )
    n = next(iter(sizes.values()))
    s = given.get("starts")
    g = given.get("goals")
    if s is None:
        s = np.tile(np.array(scenario.start), (n, 1))
    if g is None:
        g = np.tile(np.array(scenario.goal), (n, 1))
    seed_arr = given.get("seeds")
    if seed_arr is None:
        seed_arr = np.full(n, scenario.sim.seed, dtype=np.int64)
    if scenario.obstacles or scenario.bounds is not None:
        assert scenario.world is not None
        radius = scenario.robot.footprint_radius
        try:
            for i in range(n):
                check_free(scenario.world, s[i, :2], radius, what=f"starts[{i}]")
                check_free(scenario.world, g[i, :2], 0.0, what=f"goals[{i}]")
        except WorldError as exc:
            raise ParameterError(str(exc)) from None
    return s, g, seed_arr


def goal_vectors(goals: NDArray[np.float64]) -> NDArray[np.float64]:
    """Goals ``(n, 2)`` or ``(n, 3)`` as the kernel's ``(n, 4)``: x, y, theta, has_theta."""
    out = np.zeros((len(goals), 4))
    out[:, : goals.shape[1]] = goals
    out[:, 3] = 1.0 if goals.shape[1] == 3 else 0.0
    return out


class BatchResult(TrajectorySequence):
    """The outcome of an array batch: arrays over the robots, and each robot's trajectory.

    Indexing (``result[i]``) or iterating gives :class:`~diffdrive.sim.Trajectory` objects,
    each built when it is first asked for and then kept; a slice gives a list of them. The
    arrays (read-only, one row per robot) need no trajectory built:

    ``final_pose``, ``final_pose_odom`` ``(n, 3)`` [m, m, rad] (heading unwrapped);
    ``status`` ``(n,)`` of ``"goal"``, ``"collided"``, ``"timeout"``, ``"invalid"``;
    ``reached_goal``, ``collided`` ``(n,)`` bool; ``time_to_goal`` ``(n,)`` [s] (``nan``:
    never reached); ``path_length`` ``(n,)`` [m]; ``min_clearance`` ``(n,)`` [m] (``inf``:
    no obstacles); ``final_distance`` ``(n,)`` [m] to the goal; ``starts``, ``goals``,
    ``seeds``: what each robot ran with.

    Examples
    --------
    Three robots of the go-to-point law, from three starts to the origin:

    >>> import numpy as np
    >>> from diffdrive.controllers import make_controller
    >>> from diffdrive.sim import Scenario, simulate_batch
    >>> sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5), goal=(0.0, 0.0))
    >>> out = simulate_batch(sc, starts=[[1, 0, 0], [0, 1, 0], [-1, -1, 0]], record=False)
    >>> len(out), out.status.tolist()
    (3, ['goal', 'goal', 'goal'])
    >>> bool(np.all(out.final_distance <= sc.sim.goal_tolerance))
    True
    >>> out[1].final_pose == tuple(out.final_pose[1])
    True
    """

    def __init__(
        self,
        scenario: Scenario,
        starts: NDArray[np.float64],
        goals: NDArray[np.float64],
        seeds: NDArray[np.int64],
        state: NDArray[np.float64],
        build: Any,
    ) -> None:
        self._scenario = scenario
        self._build = build
        self._items: dict[int, Trajectory] = {}
        self.starts = _frozen(starts)
        self.goals = _frozen(goals)
        self.seeds = _frozen(seeds)
        st = state
        self.final_pose = _frozen(st[:, K.S_X : K.S_TH + 1])
        self.final_pose_odom = _frozen(st[:, K.S_XO : K.S_THO + 1])
        self.status = _frozen(STATUS_NAMES[st[:, K.S_STATUS].astype(np.int64)])
        self.time_to_goal = _frozen(st[:, K.S_TGOAL])
        self.reached_goal = _frozen(~np.isnan(self.time_to_goal))
        self.collided = _frozen(self.status == "collided")
        self.path_length = _frozen(st[:, K.S_PATH])
        self.min_clearance = _frozen(st[:, K.S_MINCLR])
        self.final_distance = _frozen(
            np.hypot(
                self.goals[:, 0] - self.final_pose[:, 0], self.goals[:, 1] - self.final_pose[:, 1]
            )
        )

    @property
    def scenario(self) -> Scenario:
        """The scenario every robot shares (its own start, goal and seed aside)."""
        return self._scenario

    def __len__(self) -> int:
        return len(self.starts)

    def _trajectory(self, i: int) -> Trajectory:
        traj = self._items.get(i)
        if traj is None:
            traj = self._items[i] = self._build(i)
        return traj

    def scenario_of(self, i: int) -> Scenario:
        """Robot ``i``'s run as a scenario of its own (``simulate()`` of it gives ``self[i]``)."""
        j = range(len(self))[i]
        goal = self.goals[j]
        return self._scenario.replace(
            start=tuple(self.starts[j]),
            goal=tuple(goal),
            sim=replace(self._scenario.sim, seed=int(self.seeds[j])),
        )

    def __repr__(self) -> str:
        n = len(self)
        reached = int(self.reached_goal.sum())
        return f"<BatchResult of {n} runs of {self._scenario.name!r}: {reached} reached the goal>"


def from_trajectories(
    scenario: Scenario,
    starts: NDArray[np.float64],
    goals: NDArray[np.float64],
    seeds: NDArray[np.int64],
    trajectories: list[Trajectory],
) -> BatchResult:
    """A :class:`BatchResult` over trajectories already run (a recorded array batch)."""
    st = np.zeros((len(trajectories), K.STATE_SIZE))
    codes = {str(name): code for code, name in enumerate(STATUS_NAMES)}
    for i, t in enumerate(trajectories):
        st[i, K.S_X : K.S_TH + 1] = t.final_pose
        st[i, K.S_XO : K.S_THO + 1] = t.final_pose_odom
        st[i, K.S_STATUS] = codes[t.status]
        st[i, K.S_TGOAL] = math.nan if t.time_to_goal is None else t.time_to_goal
        st[i, K.S_PATH] = t.path_length
        st[i, K.S_MINCLR] = math.inf if t.min_clearance is None else t.min_clearance
    return BatchResult(scenario, starts, goals, seeds, st, trajectories.__getitem__)

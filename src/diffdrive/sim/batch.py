"""A batch stated as arrays: one scenario, and a start, goal and seed per robot.

``simulate_batch(scenario, starts=..., goals=..., seeds=...)`` runs robot ``i`` as
``simulate(scenario)`` with ``start = starts[i]``, ``goal = goals[i]`` and ``seed = seeds[i]``
would, bit for bit, without building a :class:`~diffdrive.sim.Scenario` per robot. Its result,
a :class:`BatchResult`, holds every run's outcome as arrays (one row per robot) and builds a
robot's :class:`~diffdrive.sim.Trajectory` only when it is asked for; so the Python work of
a batch does not grow with its robots, only the compiled loop's does.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..controllers.base import CompiledController
from ..law import state_size
from ..observation import obs_size
from ..params import ParameterError
from ..world import WorldError, check_free
from . import kernel as K
from .budget import available_memory
from .scenario import Scenario
from .trajectory import Trajectory, TrajectorySequence

__all__ = ["BatchResult", "batch_arrays"]

#: Status codes (``kernel.STATUS_*``) by name, as a trajectory's ``status`` spells them.
STATUS_NAMES = np.array(["running", "goal", "collided", "timeout", "invalid"])


def _frozen(a: NDArray[Any]) -> NDArray[Any]:
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


def batch_arrays(
    scenario: Scenario, starts: ArrayLike | None, goals: ArrayLike | None, seeds: ArrayLike | None
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.int64]]:
    """Check the per-robot arrays of an array batch.

    Returns ``starts`` ``(n, 3)``, ``goals`` ``(n, 2)`` or ``(n, 3)`` and ``seeds`` ``(n,)``;
    an omitted one is the scenario's own, repeated.
    """
    if not isinstance(scenario, Scenario):
        raise ParameterError(f"simulate_batch() takes a Scenario, got {type(scenario).__name__}")
    if not isinstance(scenario.controller, CompiledController):
        raise ParameterError(
            f"{scenario.name}: a Python controller; batches run built-in controllers only "
            "(use simulate() for it)"
        )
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


def run_arrays(
    scenario: Scenario,
    starts: NDArray[np.float64],
    goals: NDArray[np.float64],
    seeds: NDArray[np.int64],
) -> BatchResult:
    """Run an array batch without recording (the arrays checked by :func:`batch_arrays`)."""
    import importlib

    # the single-run helpers (``sim.simulate`` imports this module; the package's name
    # ``simulate`` is the function)
    S = importlib.import_module(f"{__package__}.simulate")
    from .slices import run_batch_sliced, run_one_sliced

    n = len(starts)
    s = scenario.sim
    ctrl = scenario.controller
    assert isinstance(ctrl, CompiledController)
    law = ctrl.law
    w, sensors = S._world_and_sensors(scenario)
    width = K.N_REC + sensors.shape[0]
    # every robot's arrays (state, parameters, events, observation, law), refused before
    # any is made when they would not fit
    per_robot = 8 * (
        K.STATE_SIZE + K.PARAM_SIZE + 64 * 3 + obs_size(sensors.shape[0]) + 2 * width
        + len(ctrl.params) + state_size(law) + 8
    )  # fmt: skip
    free = available_memory()
    if free is not None and n * per_robot > free:
        raise ParameterError(
            f"a batch of {n:,} robots takes about {n * per_robot / 1e9:.3g} GB, more than the "
            f"{free / 1e9:.3g} GB of memory available; run it in parts"
        )
    p = np.tile(S.pack_params(scenario), (n, 1))
    g = goal_vectors(goals)
    st_arr = np.ascontiguousarray(starts)
    unique, inverse = np.unique(seeds, return_inverse=True)
    keys = np.array([S.run_key(int(v)) for v in unique], dtype=np.uint64)[inverse]
    obs = np.zeros((n, obs_size(sensors.shape[0])))
    events = np.zeros((n, 64, 3))
    st = np.zeros((n, K.STATE_SIZE))
    rows = np.zeros(n, dtype=np.int64)
    rec = np.zeros((n, 0, width))
    e = scenario.estimation
    if e is None:
        est, ep, erec = np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 0, 0))
    else:
        from ..estimation.filters import EST_COLUMNS

        est = np.zeros((n, e.state_size))
        ep = np.stack([e.pack(scenario.robot, tuple(st_arr[i])) for i in range(n)])
        erec = np.zeros((n, 0, len(EST_COLUMNS)))
    loop = S._loop_for(law, w, sensors, ep)
    cparams = np.tile(ctrl.params, (n, 1))
    cstate = np.zeros((n, state_size(law)))
    args = (s.n_steps, s.control_every, s.record_every)
    if n < S.SMALL_BATCH:  # a few robots: one after another, as simulate_batch does
        for i in range(n):
            rows[i] = run_one_sliced(
                loop, st[i], p[i], cparams[i], cstate[i], g[i], st_arr[i], *args, keys[i],
                rec[i], events[i], w, sensors, obs[i], est[i], ep[i], erec[i],
            )  # fmt: skip
    elif n:
        run_batch_sliced(
            loop, st, p, cparams, cstate, g, st_arr, *args, keys, rec, events, rows, w,
            sensors, obs, est, ep, erec,
        )  # fmt: skip
    mode_names = S._mode_names(scenario)

    def build(i: int) -> Trajectory:
        ends = S._start_and_end(st_arr[i], st[i], obs[i], width)
        r_i = None
        if ep.shape[1] > 0:
            e_i, p_i, r_i = S._estimation_start_and_end(scenario, est[i], ep[i], keys[i])
            S._close_estimate(e_i, p_i, r_i, 2)
        return S.trajectory_from_state(
            st[i],
            ends,
            2,
            events[i],
            goal=tuple(float(v) for v in goals[i]),
            seed=int(seeds[i]),
            name=scenario.name,
            mode_names=mode_names,
            erec=r_i,
        )

    return BatchResult(scenario, starts, goals, seeds, st, build)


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

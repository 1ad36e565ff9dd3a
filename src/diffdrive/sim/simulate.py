"""``simulate()`` and ``simulate_batch()``: run scenarios through the compiled loop."""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Iterable, Sequence
from dataclasses import replace
from typing import Any, overload

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..controllers.base import CompiledController
from ..controllers.wheel_pi import ContinuousPIConfig, FirmwarePIConfig
from ..kinematics import INTEGRATORS
from ..law import (
    Command,
    FunctionController,
    Observation,
    as_controller,
    goal_vector,
    state_size,
)
from ..motors import MotorParams, motor_discrete
from ..observation import OBS_HEADER, obs_size
from ..params import ParameterError
from ..robot import PLANT_MODELS, Robot
from . import kernel as K
from .batch import BatchResult, batch_arrays, from_trajectories, goal_vectors
from .budget import available_memory
from .config import Faults, SimConfig
from .scenario import Scenario
from .sensing import pack_sensors
from .slices import run_batch_sliced, run_one_sliced
from .stream import BatchRecording, BatchWriter, load_batch
from .trajectory import Trajectory, record_columns

__all__ = ["pack_params", "run_key", "simulate", "simulate_batch", "trajectory_from_state"]

_STATUS = {
    K.STATUS_GOAL: "goal",
    K.STATUS_COLLIDED: "collided",
    K.STATUS_TIMEOUT: "timeout",
    K.STATUS_INVALID: "invalid",
    K.STATUS_RUNNING: "running",
}


@functools.lru_cache(maxsize=4096)
def run_key(seed: int) -> np.uint64:
    """The run's noise key, drawn from its ``numpy.random.Generator(seed)``.

    A pure function of the seed, remembered for the last few thousand seeds (a batch's
    robots often share one, and a generator costs tens of microseconds to make).
    """
    rng = np.random.default_rng(seed)
    return np.uint64(rng.integers(0, 2**63 - 1, dtype=np.int64))


@functools.lru_cache(maxsize=64)
def _motor_discrete(
    motor: MotorParams, dt: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    # one matrix exponential per (motor, dt), not one per scenario of a batch
    return motor_discrete(motor, dt)


def pack_params(scenario: Scenario) -> NDArray[np.float64]:
    """The plant parameter vector (layout ``kernel.P_*``) of a scenario (a new array)."""
    r, s, f = scenario.robot, scenario.sim, scenario.faults
    try:
        return _packed_params(r, s, f).copy()
    except TypeError:  # a config holding something unhashable: pack it afresh
        return _pack(r, s, f)


@functools.lru_cache(maxsize=256)
def _packed_params(r: Robot, s: SimConfig, f: Faults) -> NDArray[np.float64]:
    # a pure function of three immutable configs: a batch's robots often share them
    return _pack(r, s, f)


def _pack(r: Robot, s: SimConfig, f: Faults) -> NDArray[np.float64]:
    p = np.zeros(K.PARAM_SIZE)
    p[K.P_R] = r.wheel_radius
    p[K.P_SEP] = r.wheel_separation
    p[K.P_RL] = r.wheel_radius * (1.0 + f.wheel_radius_error[0])
    p[K.P_RR] = r.wheel_radius * (1.0 + f.wheel_radius_error[1])
    p[K.P_TPR] = r.ticks_per_rev
    p[K.P_ENC] = 0.0 if r.encoder == "single" else 1.0
    p[K.P_MODEL] = PLANT_MODELS[r.model]
    p[K.P_DT] = s.dt
    p[K.P_INTEG] = INTEGRATORS[s.integrator]
    p[K.P_SLIP] = f.slip
    p[K.P_MISS] = f.missed_tick_prob
    p[K.P_KP] = r.wheel_kp
    p[K.P_SUPPLY] = r.motor.supply_voltage
    p[K.P_GEAR] = r.motor.gear_ratio
    ad, bd = _motor_discrete(r.motor, s.dt)
    p[K.P_AD : K.P_AD + 4] = ad.ravel()
    p[K.P_BD : K.P_BD + 2] = bd
    p[K.P_GTOL] = s.goal_tolerance
    p[K.P_HTOL] = math.inf if s.heading_tolerance is None else s.heading_tolerance
    p[K.P_ODOM] = INTEGRATORS[s.odometry]
    p[K.P_FEEDBACK] = {"truth": 0.0, "odometry": 1.0, "estimate": 2.0}[s.feedback]
    p[K.P_RADIUS] = r.footprint_radius
    p[K.P_DCGAIN] = r.motor.dc_gain
    p[K.P_STOP] = 1.0 if s.stop_at_goal else 0.0
    p[K.P_CTRL_DT] = s.dt * s.control_every
    p[K.P_TICKS_PER_RAD] = r.ticks_per_rev / (2.0 * math.pi)
    p[K.P_INV_R] = 1.0 / r.wheel_radius
    p[K.P_INV_SEP] = 1.0 / (r.wheel_separation * (1.0 + f.wheel_separation_error))  # plant only
    p[K.P_WMAX] = r.wheel_speed_limit
    wl = r.wheel_loop
    if isinstance(wl, FirmwarePIConfig):
        p[K.P_WLOOP] = K.WHEEL_FIRMWARE
        packed = wl.pack()
    elif isinstance(wl, ContinuousPIConfig):
        p[K.P_WLOOP] = K.WHEEL_CONTINUOUS
        # run the design at the plant step, limited to the supply voltage
        packed = replace(wl, sample_time=s.dt, u_max=r.motor.supply_voltage).pack()
    else:
        p[K.P_WLOOP] = K.WHEEL_P
        packed = np.zeros(0)
    if len(packed) > K.P_WMAX - K.P_WPARAMS:
        raise ParameterError("wheel loop has too many parameters for the kernel")
    p[K.P_WPARAMS : K.P_WPARAMS + len(packed)] = packed
    return p


#: Below this many robots of one law a batch runs them one after another.
SMALL_BATCH = 8

#: A recorded batch runs in chunks of robots whose record takes about this much [bytes].
RECORD_CHUNK_BYTES = 64 * 2**20

#: Most recorded rows one run may keep in memory (about 1.6 GB with 20 columns).
MAX_ROWS = 10_000_000


def _n_rows(scenario: Scenario) -> int:
    rows = scenario.sim.n_steps // scenario.sim.record_every + 2
    if rows > MAX_ROWS:
        raise ParameterError(
            f"{scenario.name}: recording {rows:.3g} rows is more than {MAX_ROWS:.0e}; raise "
            "simulation.record_dt or shorten simulation.duration (or run without recording)"
        )
    return rows


def _estimation(scenario: Scenario, rows: int) -> tuple[NDArray[np.float64], ...]:
    """The filter's state, parameters and record arrays (empty without one)."""
    from ..estimation.filters import EST_COLUMNS

    e = scenario.estimation
    if e is None:
        return np.zeros(0), np.zeros(0), np.zeros((0, len(EST_COLUMNS)))
    return (
        np.zeros(e.state_size),
        e.pack(scenario.robot, scenario.start),
        np.zeros((rows, len(EST_COLUMNS))),
    )


def _close_estimate(
    est: NDArray[np.float64], ep: NDArray[np.float64], erec: NDArray[np.float64], rows: int
) -> None:
    """The final recorded row's estimate (``finish`` records the plant's final row)."""
    from ..estimation.filters import record_estimate

    if ep.shape[0] > 0 and 0 < rows <= erec.shape[0]:
        record_estimate(est, erec, rows - 1)


def _world_and_sensors(scenario: Scenario) -> tuple[Any, NDArray[np.float64]]:
    assert scenario.world is not None  # built in Scenario.__post_init__
    return scenario.world.arrays, pack_sensors(scenario.sensors)


def _has_world(w: Any) -> bool:
    """Whether a world has anything to collide with (obstacles or walls)."""
    return bool(w.segments.shape[0] + w.circles.shape[0] > 0 or math.isfinite(w.bounds[0]))


def _loop_for(law: Any, w: Any, sensors: NDArray[np.float64], ep: NDArray[np.float64]) -> K.Loop:
    """The compiled loop copy for ``law`` and the features the scenario has."""
    # ``ep`` is 2-D in a batch (one row per robot); any filter parameters at all mean a filter
    return K.specialised(law.step, sensors.shape[0] > 0, _has_world(w), ep.size > 0)


def _trajectory(
    scenario: Scenario,
    st: NDArray[np.float64],
    rec: NDArray[np.float64],
    rows: int,
    events: NDArray[np.float64],
    erec: NDArray[np.float64] | None = None,
    columns: dict[str, NDArray[np.float64]] | None = None,
    mode_names: tuple[str, ...] | None = None,
) -> Trajectory:
    return trajectory_from_state(
        st,
        rec,
        rows,
        events,
        goal=scenario.goal,
        seed=scenario.sim.seed,
        name=scenario.name,
        mode_names=_mode_names(scenario) if mode_names is None else mode_names,
        erec=erec,
        columns=columns,
    )


def trajectory_from_state(
    st: NDArray[np.float64],
    rec: NDArray[np.float64],
    rows: int,
    events: NDArray[np.float64],
    *,
    goal: tuple[float, ...],
    seed: int,
    name: str,
    mode_names: tuple[str, ...],
    erec: NDArray[np.float64] | None = None,
    columns: dict[str, NDArray[np.float64]] | None = None,
) -> Trajectory:
    """The :class:`Trajectory` of a run from the kernel's state, record and events.

    The one place a run's status, goal time, clearance and final poses are read from the
    state (``kernel.S_*``): the simulator's runs and the hardware-in-the-loop runs
    (:mod:`diffdrive.embedded.hil`) both end here. ``columns``: the record's first ``rows``
    rows already split into fields (:func:`~diffdrive.sim.trajectory.record_columns`).
    """
    tg = st[K.S_TGOAL]
    mc = st[K.S_MINCLR]
    return Trajectory.from_columns(
        record_columns(rec[:rows]) if columns is None else columns,
        events=events,
        n_events=int(st[K.S_NSWITCH]),
        status=_STATUS[int(st[K.S_STATUS])],
        time_to_goal=None if math.isnan(tg) else float(tg),
        path_length=float(st[K.S_PATH]),
        min_clearance=None if math.isinf(mc) else float(mc),
        final_pose=(float(st[K.S_X]), float(st[K.S_Y]), float(st[K.S_TH])),
        final_pose_odom=(float(st[K.S_XO]), float(st[K.S_YO]), float(st[K.S_THO])),
        goal=goal,
        seed=seed,
        scenario=name,
        mode_names=mode_names,
        estimate=None if erec is None or erec.shape[0] == 0 else erec[:rows],
    )


def _mode_names(scenario: Scenario) -> tuple[str, ...]:
    ctrl = scenario.controller
    spec = getattr(ctrl, "spec", None)
    modes: Any = getattr(spec, "modes", None) or getattr(ctrl, "modes", None) or ()
    return tuple(str(m) for m in modes)


def simulate(scenario: Scenario, *, record: bool = True) -> Trajectory:
    """Run one scenario and return its :class:`Trajectory`.

    A built-in controller runs entirely in the compiled loop; a Python callable is called
    once per control sample between compiled plant steps: slower, never different.

    Parameters
    ----------
    scenario : Scenario
        What to run.
    record : bool
        Record the time series (otherwise only the first and final rows).

    Examples
    --------
    >>> from diffdrive.controllers import make_controller
    >>> sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5), goal=(1.0, 1.0))
    >>> simulate(sc).reached_goal
    True

    Open loop, ``v = 0.05`` m/s and ``omega = 0.25`` rad/s drive a circle of radius
    ``v / omega = 0.2`` m about ``(0, 0.2)`` (the outer wheel at ``v + omega L / 2``, well
    below the default robot's top speed): its top is at ``y = 0.4`` m, and after one period
    ``2 pi / omega`` the robot is back at the start, having driven ``2 pi 0.2 = 1.2566`` m
    (the goal is far away, so the run times out):

    >>> import math
    >>> from diffdrive.sim import SimConfig
    >>> circle = make_controller("constant", v=0.05, omega=0.25)
    >>> traj = simulate(Scenario(circle, goal=(5.0, 5.0), sim=SimConfig(duration=8 * math.pi)))
    >>> traj.status, round(traj.path_length, 4), round(float(traj.pose[:, 1].max()), 3)
    ('timeout', 1.2566, 0.4)
    >>> math.hypot(traj.final_pose[0], traj.final_pose[1]) < 1e-3
    True
    """
    if not isinstance(scenario, Scenario):
        raise ParameterError(f"simulate() takes a Scenario, got {type(scenario).__name__}")
    p = pack_params(scenario)
    s = scenario.sim
    n_steps, ce, re = s.n_steps, s.control_every, s.record_every
    w, sensors = _world_and_sensors(scenario)
    width = K.N_REC + sensors.shape[0]
    rec = np.zeros((_n_rows(scenario) if record else 0, width))
    events = np.zeros((K.MAX_EVENTS, 3))
    obs = np.zeros(obs_size(sensors.shape[0]))
    st = np.zeros(K.STATE_SIZE)
    goal = goal_vector(scenario.goal)
    start = np.array(scenario.start)
    key = run_key(s.seed)
    est, ep, erec = _estimation(scenario, rec.shape[0])
    ctrl = scenario.controller
    if isinstance(ctrl, CompiledController):
        ctrl.reset()
        rows = run_one_sliced(  # in slices: Ctrl-C is honoured between two
            _loop_for(ctrl.law, w, sensors, ep),
            st,
            p,
            ctrl.params,
            ctrl.state,
            goal,
            start,
            n_steps,
            ce,
            re,
            key,
            rec,
            events,
            w,
            sensors,
            obs,
            est,
            ep,
            erec,
        )
    else:
        rows = _run_python(
            ctrl,
            scenario,
            st,
            p,
            goal,
            start,
            n_steps,
            ce,
            re,
            key,
            rec,
            events,
            w,
            sensors,
            obs,
            (est, ep, erec),
        )
    if not record:
        rec, rows = _start_and_end(start, st, obs, width), 2
        est, ep, erec = _estimation_start_and_end(scenario, est, ep, key)
    _close_estimate(est, ep, erec, rows)
    return _trajectory(scenario, st, rec, rows, events, erec)


def _batch_estimation(items: Sequence[Scenario], rows: int) -> tuple[NDArray[np.float64], ...]:
    """Filter arrays of a batch (a leading robot axis): every scenario has a filter, or none."""
    from ..estimation.filters import EST_COLUMNS

    with_filter = [sc.estimation is not None for sc in items]
    n = len(items)
    if not any(with_filter):
        return np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 0, len(EST_COLUMNS)))
    if not all(with_filter):
        i = with_filter.index(False)
        raise ParameterError(
            f"scenario {i} ({items[i].name}) has no estimator but others do; a batch runs "
            "a filter on every robot or on none"
        )
    parts = [_estimation(sc, rows) for sc in items]
    width = max(e.shape[0] for e, _, _ in parts)
    est = np.zeros((n, width))
    ep = np.stack([q for _, q, _ in parts])
    erec = np.zeros((n, rows, len(EST_COLUMNS)))
    return est, ep, erec


def _estimation_start_and_end(
    scenario: Scenario, est: NDArray[np.float64], ep: NDArray[np.float64], key: np.uint64
) -> tuple[NDArray[np.float64], ...]:
    """An unrecorded run's two filter rows: the prior and (by ``_close_estimate``) the end."""
    from ..estimation.filters import EST_COLUMNS, estimator_init, record_estimate

    erec = np.zeros((2 if ep.shape[0] else 0, len(EST_COLUMNS)))
    if ep.shape[0]:
        prior = np.zeros_like(est)
        estimator_init(prior, ep, key)
        record_estimate(prior, erec, 0)
    return est, ep, erec


def _start_and_end(
    start: Any, st: NDArray[np.float64], obs: NDArray[np.float64], width: int
) -> NDArray[np.float64]:
    """The two rows an unrecorded run keeps: the start at rest and the final state."""
    rec = np.zeros((2, width))
    rec[0, 1:4], rec[0, 4:7] = start, start
    K.record_row(st, rec, 1, obs)
    return rec


def _run_python(
    ctrl: Any,
    scenario: Scenario,
    st: NDArray[np.float64],
    p: NDArray[np.float64],
    goal: NDArray[np.float64],
    start: NDArray[np.float64],
    n_steps: int,
    ce: int,
    re: int,
    key: np.uint64,
    rec: NDArray[np.float64],
    events: NDArray[np.float64],
    w: Any,
    sensors: NDArray[np.float64],
    obs: NDArray[np.float64],
    estimation: tuple[NDArray[np.float64], ...],
) -> int:
    """The loop for a Python controller: one compiled call per control sample.

    The controller is called in the one convention, ``controller(Observation) -> Command``
    (a plain function ``f(t, pose, goal)`` through :class:`~diffdrive.law.FunctionController`).
    """
    controller = as_controller(ctrl)
    controller.reset()
    g_user = np.array(scenario.goal)
    dt = scenario.sim.dt
    dt_ctrl = dt * ce
    K.init_state(st, start)
    est, ep, erec = estimation
    if ep.shape[0] > 0:  # estimation: a pose filter steps at each sample, as in the kernel
        from ..estimation.filters import estimator_init

        estimator_init(est, ep, key)
    block = obs[OBS_HEADER:]
    pose = np.zeros(3)
    step = K.python_sample  # one compiled call a control period: plant, then the next sample
    k, row = step(
        st, p, goal, 0, 0, re, key, rec, 0, events, w, sensors, obs, est, ep, erec,
        0.0, 0.0, 0.0, pose, n_steps,
    )  # fmt: skip
    step = _entry_point(step, (st, p, goal, k, k, re, key, rec, row, events, w, sensors, obs,
                               est, ep, erec, 0.0, 0.0, 0.0, pose, n_steps))  # fmt: skip
    # a plain f(t, pose, goal) is called as FunctionController calls it, without building the
    # Observation and Command it never reads (a third of the time of a cheap step)
    fn = controller.function if isinstance(controller, FunctionController) else None
    twist, mode = FunctionController.twist, 0
    while k < n_steps and st[K.S_STATUS] == K.STATUS_RUNNING:
        if fn is not None:
            v, omega = twist(fn(k * dt, pose.copy(), g_user))
        else:
            out = controller(Observation(k * dt, dt_ctrl, pose.copy(), g_user, block.copy()))
            v, omega, mode = _command(out)
        k, row = step(
            st, p, goal, k, min(k + ce, n_steps), re, key, rec, row, events, w, sensors, obs,
            est, ep, erec, v, omega, float(mode), pose, n_steps,
        )  # fmt: skip
    return int(K.finish(st, n_steps, k, rec, row, obs))


def _entry_point(dispatcher: Any, args: tuple[Any, ...]) -> Any:
    """The machine code ``dispatcher`` runs for ``args``, without the per-call type dispatch.

    A call through a numba dispatcher first works out the type of every argument (ten arrays
    of the world among them) to pick the compiled version; a Python controller's loop calls
    the same version many times with arguments of the same types, so it looks it up once.
    Falls back to the dispatcher itself when the version cannot be found.
    """
    try:
        sig = tuple(dispatcher.typeof_pyval(a) for a in args)
        return dispatcher.overloads[sig].entry_point
    except (KeyError, AttributeError):
        return dispatcher


def _command(out: Any) -> tuple[float, float, int]:
    """A controller's output as ``(v, omega, mode)``, or a clear error."""
    try:
        if isinstance(out, Command):
            v, omega, mode = float(out.v), float(out.omega), int(out.mode)
        else:
            v, omega = float(out[0]), float(out[1])
            mode = int(out[2]) if len(out) > 2 else 0
    except (TypeError, IndexError, ValueError, OverflowError):
        text = repr(out)
        raise ParameterError(
            "the Python controller must return a Command (v, omega[, mode]), got "
            + (text if len(text) < 60 else text[:60] + "...")
        ) from None
    return v, omega, mode


@overload
def simulate_batch(
    scenarios: Sequence[Scenario], *, record: bool = True, stream: None = None
) -> list[Trajectory]: ...
@overload
def simulate_batch(
    scenarios: Sequence[Scenario], *, record: bool = True, stream: str | os.PathLike[str]
) -> BatchRecording: ...
@overload
def simulate_batch(
    scenarios: Scenario,
    *,
    starts: ArrayLike | None = None,
    goals: ArrayLike | None = None,
    seeds: ArrayLike | None = None,
    record: bool = True,
    stream: None = None,
) -> BatchResult: ...
@overload
def simulate_batch(
    scenarios: Scenario,
    *,
    starts: ArrayLike | None = None,
    goals: ArrayLike | None = None,
    seeds: ArrayLike | None = None,
    record: bool = True,
    stream: str | os.PathLike[str],
) -> BatchRecording: ...
def simulate_batch(
    scenarios: Sequence[Scenario] | Scenario,
    *,
    starts: ArrayLike | None = None,
    goals: ArrayLike | None = None,
    seeds: ArrayLike | None = None,
    record: bool = True,
    stream: str | os.PathLike[str] | None = None,
) -> list[Trajectory] | BatchRecording | BatchResult:
    """Run many scenarios in one compiled, parallel batch.

    Two ways to state a batch:

    - a sequence of scenarios; the result is a list of trajectories;
    - one scenario and arrays over the robots, ``starts`` ``(n, 3)``, ``goals`` ``(n, 2)``
      or ``(n, 3)`` and ``seeds`` ``(n,)`` (any of them; an omitted one is the scenario's,
      for every robot): robot ``i`` runs as the scenario would with ``starts[i]``,
      ``goals[i]`` and ``seeds[i]``. No scenario is built per robot, and the result, a
      :class:`~diffdrive.sim.batch.BatchResult`, holds the outcomes as arrays and builds a
      robot's trajectory only when it is asked for: the fast way to run many robots.

    Every scenario must use a built-in controller and share ``dt``, ``duration``,
    ``control_period`` and ``record_dt``; robots, gains, starts, goals, faults and seeds may
    differ. Each result equals ``simulate(scenario)`` bit for bit.

    A recorded batch runs in chunks of robots, so its peak memory is that of its results
    plus one chunk's record (:data:`RECORD_CHUNK_BYTES`). One whose results would not fit in
    the memory available is refused before it starts, unless it streams: with ``stream`` (a
    path ending in ``.npz``) each chunk's trajectories go to that file
    (:mod:`diffdrive.sim.stream`), and the result is a
    :class:`~diffdrive.sim.stream.BatchRecording`, which reads each trajectory back from it
    when asked for.
    """
    if isinstance(scenarios, Scenario):
        return _simulate_arrays(scenarios, starts, goals, seeds, record, stream)
    if starts is not None or goals is not None or seeds is not None:
        raise ParameterError(
            "starts, goals and seeds go with one scenario (simulate_batch(scenario, starts=...)),"
            " not with a sequence of scenarios"
        )
    if isinstance(scenarios, (str, bytes)) or not isinstance(scenarios, Iterable):
        raise ParameterError(
            "simulate_batch() takes a sequence of scenarios or one scenario, got "
            + type(scenarios).__name__
        )
    items = list(scenarios)
    if stream is not None:
        if not record:
            raise ParameterError("stream: a batch streams its recording; drop record=False")
        writer = BatchWriter(stream)  # checks the path before any work
    if not items:
        if stream is None:
            return []
        with writer:
            pass
        return load_batch(stream)
    s0 = items[0]
    first = s0.sim
    shared = (first.dt, first.n_steps, first.control_every, first.record_every)
    for i, sc in enumerate(items):
        if not isinstance(sc, Scenario):
            raise ParameterError(f"scenario {i} is a {type(sc).__name__}, not a Scenario")
        _built_in_only(sc, f"scenario {i} ({sc.name})")
        s = sc.sim  # (the same object, as a batch's scenarios often share it: equal at once)
        if s is not first and (s.dt, s.n_steps, s.control_every, s.record_every) != shared:
            raise ParameterError(
                f"scenario {i} ({sc.name}) has a different dt, duration, control_period or "
                "record_dt from scenario 0; a batch shares them"
            )
        if sc.sensors is not s0.sensors and sc.sensors != s0.sensors:
            raise ParameterError(
                f"scenario {i} ({sc.name}) has other sensors than scenario 0; a batch shares "
                "its sensors"
            )
        if sc.world is not s0.world and (sc.obstacles, sc.bounds) != (s0.obstacles, s0.bounds):
            raise ParameterError(
                f"scenario {i} ({sc.name}) has other obstacles than scenario 0; a batch "
                "shares its world"
            )
    w, sensors = _world_and_sensors(s0)
    if not record:
        return _run_batch(items, False, w, sensors)
    # recorded: in chunks of robots, each chunk's record freed once its trajectories have
    # copied their columns out, so the peak is the results plus one chunk's record
    rows = _n_rows(items[0])
    per_robot = 8 * rows * (K.N_REC + sensors.shape[0] + _estimate_columns(items[0]))
    chunk = max(SMALL_BATCH, 4 * numba.get_num_threads(), RECORD_CHUNK_BYTES // per_robot)
    chunks = range(0, len(items), chunk)
    if stream is None:
        need = per_robot * len(items) + per_robot * chunk
        free = available_memory()
        if free is not None and need > free:
            raise ParameterError(
                f"recording {len(items):,} runs of {rows:,} rows takes about {need / 1e9:.3g} GB,"
                f" more than the {free / 1e9:.3g} GB of memory available; stream it to disk "
                "(simulate_batch(..., stream='runs.npz')), run without recording, or raise "
                "simulation.record_dt",
                field="simulation.record_dt",
            )
        out: list[Trajectory] = []
        for start in chunks:
            out += _run_batch(items[start : start + chunk], True, w, sensors)
        return out
    with writer:
        for start in chunks:
            for traj in _run_batch(items[start : start + chunk], True, w, sensors):
                writer.add(traj)
    return load_batch(stream)


def _built_in_only(scenario: Scenario, label: str) -> None:
    """Refuse a Python controller in a batch (``label`` names the scenario in the message)."""
    if not isinstance(scenario.controller, CompiledController):
        raise ParameterError(
            f"{label} has a Python controller; batches run built-in controllers only (use "
            "simulate() for it)"
        )


def _simulate_arrays(
    scenario: Scenario,
    starts: ArrayLike | None,
    goals: ArrayLike | None,
    seeds: ArrayLike | None,
    record: bool,
    stream: str | os.PathLike[str] | None,
) -> BatchResult | BatchRecording:
    """``simulate_batch(scenario, starts=..., goals=..., seeds=...)``."""
    s, g, seed_arr = batch_arrays(scenario, starts, goals, seeds)
    _built_in_only(scenario, scenario.name)
    if not record and stream is None:
        return _run_arrays(scenario, s, g, seed_arr)
    # recorded: the robots' scenarios through the chunked path (the record dominates)
    items = [
        scenario.replace(
            start=tuple(s[i]), goal=tuple(g[i]), sim=replace(scenario.sim, seed=int(seed_arr[i]))
        )
        for i in range(len(s))
    ]
    if stream is not None:
        return simulate_batch(items, record=record, stream=stream)
    return from_trajectories(scenario, s, g, seed_arr, simulate_batch(items, record=True))


def _run_arrays(
    scenario: Scenario,
    starts: NDArray[np.float64],
    goals: NDArray[np.float64],
    seeds: NDArray[np.int64],
) -> BatchResult:
    """Run an array batch without recording (the arrays checked by ``batch_arrays``)."""
    n = len(starts)
    s = scenario.sim
    ctrl = scenario.controller
    assert isinstance(ctrl, CompiledController)
    law = ctrl.law
    w, sensors = _world_and_sensors(scenario)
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
    p = np.tile(pack_params(scenario), (n, 1))
    g = goal_vectors(goals)
    st_arr = np.ascontiguousarray(starts)
    unique, inverse = np.unique(seeds, return_inverse=True)
    keys = np.array([run_key(int(v)) for v in unique], dtype=np.uint64)[inverse]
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
    loop = _loop_for(law, w, sensors, ep)
    cparams = np.tile(ctrl.params, (n, 1))
    cstate = np.zeros((n, state_size(law)))
    args = (s.n_steps, s.control_every, s.record_every)
    if n < SMALL_BATCH:  # a few robots: one after another, as simulate_batch does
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
    mode_names = _mode_names(scenario)

    def build(i: int) -> Trajectory:
        ends = _start_and_end(st_arr[i], st[i], obs[i], width)
        r_i = None
        if ep.shape[1] > 0:
            e_i, p_i, r_i = _estimation_start_and_end(scenario, est[i], ep[i], keys[i])
            _close_estimate(e_i, p_i, r_i, 2)
        return trajectory_from_state(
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


def _estimate_columns(scenario: Scenario) -> int:
    """Columns of a run's filter record (0 without a pose filter)."""
    from ..estimation.filters import EST_COLUMNS

    return len(EST_COLUMNS) if scenario.estimation is not None else 0


def _run_batch(
    items: list[Scenario], record: bool, w: Any, sensors: NDArray[np.float64]
) -> list[Trajectory]:
    """Run validated ``items`` (sharing their settings, world and sensors) in one batch."""
    first = items[0].sim
    n = len(items)
    # the robots of a batch often share their configs: pack each combination once
    packed: dict[tuple[int, int, int], NDArray[np.float64]] = {}
    p = np.empty((n, K.PARAM_SIZE))
    for i, sc in enumerate(items):
        ids = (id(sc.robot), id(sc.sim), id(sc.faults))
        row = packed.get(ids)
        if row is None:
            row = packed[ids] = pack_params(sc)
        p[i] = row
    goals = np.stack([goal_vector(sc.goal) for sc in items])
    starts = np.array([sc.start for sc in items])
    keys = np.array([run_key(sc.sim.seed) for sc in items], dtype=np.uint64)
    width = K.N_REC + sensors.shape[0]
    rows_per = _n_rows(items[0]) if record else 0
    rec = np.zeros((n, rows_per, width))
    obs = np.zeros((n, obs_size(sensors.shape[0])))
    events = np.zeros((n, K.MAX_EVENTS if record else 64, 3))
    st = np.zeros((n, K.STATE_SIZE))
    rows = np.zeros(n, dtype=np.int64)
    est, ep, erec = _batch_estimation(items, rows_per)
    # one compiled call per law: robots of the same law run in one parallel loop
    groups: dict[Any, list[int]] = {}
    for i, sc in enumerate(items):
        groups.setdefault(sc.controller.law, []).append(i)  # type: ignore[union-attr]
    for law, idx in groups.items():
        loop = _loop_for(law, w, sensors, ep)
        if len(idx) < SMALL_BATCH:
            # a few robots: one after another (the parallel loop's compile and thread start
            # cost more than they save); the same code per robot, so the same bits
            for i in idx:
                c = items[i].controller
                cstate1 = np.zeros(state_size(law))
                rows[i] = run_one_sliced(
                    loop,
                    st[i],
                    p[i],
                    c.params,  # type: ignore[union-attr]
                    cstate1,
                    goals[i],
                    starts[i],
                    first.n_steps,
                    first.control_every,
                    first.record_every,
                    keys[i],
                    rec[i],
                    events[i],
                    w,
                    sensors,
                    obs[i],
                    est[i],
                    ep[i],
                    erec[i],
                )
            continue
        sel = np.array(idx)
        ctrls = [items[i].controller for i in idx]
        cwidth = max(len(c.params) for c in ctrls)  # type: ignore[union-attr]
        cparams = np.zeros((len(idx), cwidth))
        for j, c in enumerate(ctrls):
            cparams[j, : len(c.params)] = c.params  # type: ignore[union-attr]
        cstate = np.zeros((len(idx), state_size(law)))
        whole = len(idx) == n
        g_st, g_rec, g_ev, g_rows, g_obs = (
            (st, rec, events, rows, obs)
            if whole
            else (st[sel], rec[sel], events[sel], rows[sel], obs[sel])
        )
        g_est, g_erec = (est, erec) if whole else (est[sel], erec[sel])
        run_batch_sliced(  # in slices: Ctrl-C is honoured between two
            loop,
            g_st,
            p if whole else p[sel],
            cparams,
            cstate,
            goals if whole else goals[sel],
            starts if whole else starts[sel],
            first.n_steps,
            first.control_every,
            first.record_every,
            keys if whole else keys[sel],
            g_rec,
            g_ev,
            g_rows,
            w,
            sensors,
            g_obs,
            g_est,
            ep if whole else ep[sel],
            g_erec,
        )
        if not whole:
            st[sel], rec[sel], events[sel], rows[sel], obs[sel] = g_st, g_rec, g_ev, g_rows, g_obs
            est[sel], erec[sel] = g_est, g_erec
    out = []
    names: dict[int, tuple[str, ...]] = {}  # the mode names of each controller object

    def modes(sc: Scenario) -> tuple[str, ...]:
        got = names.get(id(sc.controller))
        if got is None:
            got = names[id(sc.controller)] = _mode_names(sc)
        return got

    if record:
        for i, sc in enumerate(items):
            e_i, p_i, r_i, n_i = est[i], ep[i], erec[i], int(rows[i])
            _close_estimate(e_i, p_i, r_i, n_i)
            out.append(_trajectory(sc, st[i], rec[i], n_i, events[i], r_i, None, modes(sc)))
        return out
    # unrecorded: every run's two rows (the start at rest, the final state) in one stack,
    # split into fields once; each trajectory's fields are views of those (two rows a run)
    ends = np.zeros((n, 2, width))
    ends[:, 0, 1:4] = starts
    ends[:, 0, 4:7] = starts
    K.record_rows(st, ends, 1, obs)
    cols = record_columns(ends)
    filtered = ep.shape[1] > 0
    for i, sc in enumerate(items):
        r_i = None
        if filtered:
            e_i, p_i, r_i = _estimation_start_and_end(sc, est[i], ep[i], keys[i])
            _close_estimate(e_i, p_i, r_i, 2)
        columns = {name: a[i] for name, a in cols.items()}
        out.append(_trajectory(sc, st[i], ends[i], 2, events[i], r_i, columns, modes(sc)))
    return out

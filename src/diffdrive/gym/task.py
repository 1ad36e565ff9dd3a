"""What an environment runs: a scenario packed into the compiled kernel's arrays.

A :class:`Task` is built once per environment from the environment's options (or a
scenario file) and holds everything the compiled step needs except the per-robot state:
the plant parameters (:func:`diffdrive.sim.simulate.pack_params`), the packed sensors
(:func:`diffdrive.sim.sensing.pack_sensors`), the world, the episode table, the reward
weights and the action limits. :class:`Batch` adds the state of ``n`` robots and runs the
kernel (:mod:`diffdrive.gym.kernel`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ..controllers.dispatch import goal_vector
from ..observation import block_size
from ..params import ParameterError, did_you_mean
from ..robot import Robot
from ..sensors import Ring, Ultrasonic
from ..sim import kernel as K
from ..sim.config import SimConfig
from ..sim.scenario import Scenario
from ..sim.sensing import T_NEAREST, pack_sensors
from ..sim.simulate import pack_params
from ..world.world import World, WorldArrays
from . import kernel as G

__all__ = ["ActionType", "Batch", "RewardWeights", "Task", "TaskKind", "build_task"]

TaskKind = Literal["gotopose", "navigate"]
ActionType = Literal["twist", "wheels"]


def _hold(controller_t: float, pose: Any, goal: Any) -> tuple[float, float]:
    """Placeholder controller of the scenarios the environments build: the agent drives."""
    return 0.0, 0.0


@dataclass(frozen=True)
class RewardWeights:
    """Weights of the named reward terms; the reward of a step is their sum.

    With ``phi = distance to the goal [m] + heading * |heading error| [rad]`` (the heading
    part only when the goal has a heading), a step that ends in state ``s'`` earns:

    Attributes
    ----------
    progress : float
        ``progress * (phi(s) - phi(s'))`` [1/m]: getting closer (a potential-based shaping
        term, so it does not change which policies are best).
    heading : float
        Metres of distance one radian of heading error is worth in ``phi`` [m/rad], >= 0.
    time : float
        ``-time`` every step, >= 0: a cost of taking longer.
    goal : float
        ``+goal`` on the step that reaches the goal (terminates), >= 0.
    collision : float
        ``-collision`` on the step that touches an obstacle (terminates), >= 0.
    """

    progress: float = 10.0
    heading: float = 0.1
    time: float = 0.01
    goal: float = 10.0
    collision: float = 10.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ParameterError(f"reward weight {f.name} must be a number, got {value!r}")
            if not (math.isfinite(value) and value >= 0.0):
                raise ParameterError(
                    f"reward weight {f.name} must be finite and >= 0, got {value!r}"
                )

    def pack(self) -> NDArray[np.float64]:
        """The weights in the kernel's ``W_*`` order."""
        w = np.zeros(G.W_SIZE)
        w[G.W_PROGRESS] = self.progress
        w[G.W_HEADING] = self.heading
        w[G.W_TIME] = self.time
        w[G.W_GOAL] = self.goal
        w[G.W_COLLISION] = self.collision
        return w


#: Names of the reward terms, in the kernel's order (``heading`` weights ``progress``).
REWARD_TERMS = ("progress", "time", "goal", "collision")
_TERM_COLUMNS = (G.W_PROGRESS, G.W_TIME, G.W_GOAL, G.W_COLLISION)


def _writable(a: NDArray[Any]) -> NDArray[Any]:
    return np.array(a, copy=True, order="C")


def _pair(name: str, value: Any, low: float = 0.0) -> tuple[float, float]:
    try:
        a, b = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be two numbers (low, high), got {value!r}") from None
    if not (math.isfinite(a) and math.isfinite(b) and low <= a <= b):
        raise ParameterError(f"{name} must be finite with {low:g} <= low <= high, got {value!r}")
    return a, b


def _positive(name: str, value: Any, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(f"{name} must be a number, got {value!r}")
    v = float(value)
    ok = v >= 0.0 if allow_zero else v > 0.0
    if not (math.isfinite(v) and ok):
        bound = ">= 0" if allow_zero else "> 0"
        raise ParameterError(f"{name} must be finite and {bound}, got {value!r}")
    return v


def _count(name: str, value: Any, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < low:
        raise ParameterError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


#: The options each kind takes, with their defaults (documented on the environments).
DEFAULTS: dict[str, dict[str, Any]] = {
    "gotopose": {
        "goal_distance": (0.2, 0.8),
        "goal_heading": True,
        "goal_tolerance": 0.05,
        "heading_tolerance": 0.3,
        "duration": 30.0,
        "dt": 0.1,
        "control_period": 0.1,
    },
    "navigate": {
        "arena": (-1.0, -1.0, 1.0, 1.0),
        "n_obstacles": 8,
        "obstacle_radius": (0.05, 0.15),
        "min_goal_distance": 1.0,
        "clearance": 0.05,
        "n_readings": 16,
        "range_max": 1.0,
        "goal_tolerance": 0.05,
        "duration": 60.0,
        "dt": 0.1,
        "control_period": 0.1,
    },
}


@dataclass(frozen=True, eq=False)
class Task:
    """One environment's packed description (see the module docstring).

    Attributes
    ----------
    kind : {"gotopose", "navigate"}
        Which environment.
    scenario : Scenario
        The scenario it was built from (the robot, the simulation settings, the sensors).
    action : {"twist", "wheels"}
        What an action means.
    random_world : bool
        Whether each episode draws its own cluttered arena.
    """

    kind: str
    scenario: Scenario
    action: str
    random_world: bool
    p: NDArray[np.float64]
    ep: NDArray[np.float64]
    lim: NDArray[np.float64]
    wb: WorldArrays
    base_circles: NDArray[np.float64]
    n_circles: int
    sensors: NDArray[np.float64]
    caps: NDArray[np.float64]
    weights: RewardWeights
    wts: NDArray[np.float64]
    high: NDArray[np.float32]
    n_steps: int
    control_every: int

    @property
    def obs_dim(self) -> int:
        """Observation length."""
        return int(self.high.shape[0])

    @property
    def control_period(self) -> float:
        """Time one step covers [s]."""
        return self.scenario.sim.dt * self.control_every


def _scenario_of(value: Any) -> Scenario:
    if isinstance(value, Scenario):
        return value
    if isinstance(value, str):
        from ..scenarios import load_scenario

        return load_scenario(value)
    raise ParameterError(
        f"scenario must be a Scenario or a scenario name or path, got {type(value).__name__}"
    )


def _default_ring(n: int, range_max: float) -> Ring:
    beam = Ultrasonic(min_range=0.02, max_range=range_max, cone_half_angle=0.0, rays=1)
    return Ring(beam, count=n, radius=0.05)


def _check_options(kind: str, options: Mapping[str, Any], scenario: bool) -> dict[str, Any]:
    known = DEFAULTS[kind]
    for key in options:
        if key not in known:
            raise ParameterError(
                f"unknown option {key!r}{did_you_mean(key, list(known))}; "
                f"{kind} takes {', '.join(known)}"
            )
    if scenario and options:
        raise ParameterError(
            f"options {', '.join(options)} shape the random episodes; an environment built "
            "from a scenario takes its settings from the scenario file"
        )
    return {**known, **options}


def build_task(
    kind: str,
    scenario: Scenario | str | None = None,
    action: str = "twist",
    reward: RewardWeights | Mapping[str, float] | None = None,
    **options: Any,
) -> Task:
    """Pack an environment's description.

    Parameters
    ----------
    kind : {"gotopose", "navigate"}
        The environment.
    scenario : Scenario or str, optional
        Build from this scenario (or packaged name or file path): its robot, simulation
        settings, start, goal, obstacles and sensors. Without one, every episode is drawn
        at random (see :mod:`diffdrive.gym.kernel`).
    action : {"twist", "wheels"}
        Actions ``(v, omega)`` or wheel speeds ``(left, right)``, each scaled to [-1, 1].
    reward : RewardWeights or mapping, optional
        Reward weights.
    **options
        The random episodes' settings (``DEFAULTS[kind]``).
    """
    if kind not in DEFAULTS:
        raise ParameterError(f"kind must be one of {sorted(DEFAULTS)}, got {kind!r}")
    if action not in ("twist", "wheels"):
        raise ParameterError(
            f"action_type must be 'twist' (v, omega) or 'wheels' (left, right), got {action!r}"
        )
    if reward is None:
        weights = RewardWeights()
    elif isinstance(reward, RewardWeights):
        weights = reward
    elif isinstance(reward, Mapping):
        known = [f.name for f in fields(RewardWeights)]
        for key in reward:
            if key not in known:
                raise ParameterError(
                    f"unknown reward weight {key!r}{did_you_mean(str(key), known)}; "
                    f"known: {', '.join(known)}"
                )
        weights = RewardWeights(**reward)
    else:
        raise ParameterError(f"reward must be a mapping of weights, got {reward!r}")
    opts = _check_options(kind, options, scenario is not None)
    ep = np.zeros(G.E_SIZE)
    if scenario is not None:
        sc = _scenario_of(scenario)
        if kind == "gotopose" and (sc.obstacles or sc.bounds is not None):
            raise ParameterError(
                f"{sc.name} has obstacles; GoToPose-v0 is free space, use diffdrive/Navigate-v0"
            )
        if kind == "navigate" and not sc.sensors:
            sc = sc.replace(sensors=(_default_ring(16, 1.0),))
        if kind == "gotopose" and sc.sensors:
            sc = sc.replace(sensors=())
        ep[G.E_KIND] = G.KIND_FIXED
        random_world = False
    else:
        s = SimConfig(
            dt=_positive("dt", opts["dt"]),
            duration=_positive("duration", opts["duration"]),
            control_period=_positive("control_period", opts["control_period"]),
            goal_tolerance=_positive("goal_tolerance", opts["goal_tolerance"]),
            heading_tolerance=opts.get("heading_tolerance"),
            integrator="arc",
        )
        sensors: tuple[Any, ...] = ()
        if kind == "navigate":
            n = _count("n_readings", opts["n_readings"], 1)
            sensors = (_default_ring(n, _positive("range_max", opts["range_max"])),)
        sc = Scenario(_hold, robot=Robot(), sim=s, sensors=sensors, name=f"diffdrive/{kind}")
        if kind == "gotopose":
            ep[G.E_KIND] = G.KIND_FREE
            ep[G.E_DMIN], ep[G.E_DMAX] = _pair("goal_distance", opts["goal_distance"])
            if not isinstance(opts["goal_heading"], bool):
                raise ParameterError(
                    f"goal_heading must be true or false, got {opts['goal_heading']!r}"
                )
            ep[G.E_HEADING] = 1.0 if opts["goal_heading"] else 0.0
        else:
            ep[G.E_KIND] = G.KIND_CLUTTER
            try:
                arena = np.asarray(opts["arena"], dtype=float).reshape(4)
            except (TypeError, ValueError):
                raise ParameterError(
                    f"arena must be [xmin, ymin, xmax, ymax], got {opts['arena']!r}"
                ) from None
            margin = sc.robot.footprint_radius + _positive("clearance", opts["clearance"], True)
            if not (
                np.all(np.isfinite(arena))
                and arena[2] - arena[0] > 2 * margin
                and arena[3] - arena[1] > 2 * margin
            ):
                raise ParameterError(
                    f"arena must be [xmin, ymin, xmax, ymax] with room for the robot "
                    f"(each side > {2 * margin:.3g} m), got {opts['arena']!r}"
                )
            ep[G.E_ARENA : G.E_ARENA + 4] = arena
            ep[G.E_NCIRC] = _count("n_obstacles", opts["n_obstacles"], 0)
            ep[G.E_RMIN], ep[G.E_RMAX] = _pair("obstacle_radius", opts["obstacle_radius"])
            if ep[G.E_RMIN] <= 0.0:
                raise ParameterError(
                    f"obstacle_radius must be > 0, got {opts['obstacle_radius']!r}"
                )
            ep[G.E_DMIN] = _positive("min_goal_distance", opts["min_goal_distance"], True)
            ep[G.E_CLEAR] = opts["clearance"]
        random_world = kind == "navigate"
    ep[G.E_START : G.E_START + 3] = sc.start
    ep[G.E_GOAL : G.E_GOAL + 4] = goal_vector(sc.goal)
    p = pack_params(sc)
    r = sc.robot
    w_max = r.motor.dc_gain * r.motor.supply_voltage
    lim = np.array(
        [r.wheel_radius * w_max, 2.0 * r.wheel_radius * w_max / r.wheel_separation, w_max]
    )
    sensors_arr = pack_sensors(sc.sensors)
    if random_world:
        arena = ep[G.E_ARENA : G.E_ARENA + 4]
        walls = World(bounds=arena).arrays
        n_circ = int(ep[G.E_NCIRC])
        side = float(max(arena[2] - arena[0], arena[3] - arena[1]))
        wb = WorldArrays(
            _writable(walls.segments),
            np.zeros((0, 3)),
            np.zeros((0, 2)),
            np.zeros(1, dtype=np.int64),
            np.zeros((0, 4)),
            _writable(walls.bounds),
            np.array([arena[0], arena[1], side]),
            np.array([1, 1], dtype=np.int64),
            np.array([0, walls.segments.shape[0] + n_circ], dtype=np.int64),
            np.arange(walls.segments.shape[0] + n_circ, dtype=np.int64),
        )
        base_circles = np.zeros((n_circ, 3))
        extent = float(math.hypot(arena[2] - arena[0], arena[3] - arena[1]))
    else:
        assert sc.world is not None
        wb = WorldArrays(*(_writable(a) for a in sc.world.arrays))
        base_circles = _writable(sc.world.arrays.circles)
        n_circ = base_circles.shape[0]
        b = sc.world.arrays.bounds
        if math.isfinite(b[0]):
            extent = float(math.hypot(b[2] - b[0], b[3] - b[1]))
        else:
            reach = math.hypot(sc.goal[0] - sc.start[0], sc.goal[1] - sc.start[1])
            if kind == "gotopose" and scenario is None:
                reach = ep[G.E_DMAX]
            slip = 1.0 + max(0.0, *sc.faults.wheel_radius_error)
            extent = reach + sc.sim.duration * lim[0] * slip
    caps = np.array([row[5] if math.isfinite(row[5]) else extent for row in sensors_arr])
    high = [extent, 1.0, 1.0, 1.0, 1.0, lim[0], lim[1]]
    for row, cap in zip(sensors_arr, caps, strict=True):
        high.append(cap)
        if int(row[0]) == T_NEAREST:
            high += [1.0, 1.0]
    return Task(
        kind=kind,
        scenario=sc,
        action=action,
        random_world=random_world,
        p=p,
        ep=ep,
        lim=lim,
        wb=wb,
        base_circles=base_circles,
        n_circles=n_circ,
        sensors=sensors_arr,
        caps=caps,
        weights=weights,
        wts=weights.pack(),
        high=np.array(high, dtype=np.float32),
        n_steps=sc.sim.n_steps,
        control_every=sc.sim.control_every,
    )


#: Work (robots x (1 + readings)) from which a :class:`Batch` steps on several threads.
PARALLEL_FROM = 4096


class Batch:
    """The state of ``n`` robots of one task, stepped by one compiled call.

    Parameters
    ----------
    task : Task
        What they run.
    n : int
        Number of robots, >= 1.
    parallel : bool or None
        Step the robots on all of numba's threads (``prange``) or on the calling thread.
        ``None`` picks threads from ``PARALLEL_FROM`` robot-sensor units of work on (robots
        times one plus the readings): below that a parallel launch costs more than it saves
        (and much more on a busy machine).
    """

    def __init__(self, task: Task, n: int, parallel: bool | None = None) -> None:
        self.task = task
        self.n = n
        work = n * (1 + task.sensors.shape[0])
        self.parallel = work >= PARALLEL_FROM if parallel is None else bool(parallel)
        self._reset = G.reset_parallel if self.parallel else G.reset_serial
        self._step = G.step_parallel if self.parallel else G.step_serial
        self.st = np.zeros((n, K.STATE_SIZE))
        self.goals = np.zeros((n, 4))
        self.starts = np.zeros((n, 3))
        self.ks = np.zeros(n, dtype=np.int64)
        self.bases = np.zeros(n, dtype=np.uint64)
        self.episodes = np.zeros(n, dtype=np.int64)
        self.keys = np.zeros(n, dtype=np.uint64)
        self.phi = np.zeros(n)
        self.clr = np.zeros((n, 2))  # last distance to the obstacles [m], path then [m]
        if task.random_world:
            self.pool = np.zeros((n, task.n_circles, 3))
            self.widx = np.arange(n, dtype=np.int64)
        else:
            self.pool = np.ascontiguousarray(task.base_circles[None])
            self.widx = np.zeros(n, dtype=np.int64)
        self.buf = np.zeros((n, block_size(task.sensors.shape[0])))
        self.obs = np.zeros((n, task.obs_dim), dtype=np.float32)
        self.reward = np.zeros(n)
        self.terms = np.zeros((n, G.W_SIZE))
        self.terminated = np.zeros(n, dtype=np.bool_)
        self.truncated = np.zeros(n, dtype=np.bool_)
        self.success = np.zeros(n, dtype=np.bool_)
        self.collided = np.zeros(n, dtype=np.bool_)
        self.action_kind = G.ACTION_TWIST if task.action == "twist" else G.ACTION_WHEELS

    def _common(self) -> tuple[Any, ...]:
        t = self.task
        return (
            self.st,
            t.p,
            t.ep,
            self.goals,
            self.starts,
            self.ks,
            self.bases,
            self.episodes,
            self.keys,
            self.phi,
            self.clr,
            self.pool,
            self.widx,
            t.wb,
            t.sensors,
            t.caps,
            t.wts,
            self.buf,
            t.high,
            self.obs,
        )

    def reset(self, mask: NDArray[np.bool_]) -> None:
        """Start the current episode (``episodes``) of the robots in ``mask``."""
        self._reset(mask, *self._common())

    def step(self, actions: NDArray[np.float64], autoreset: NDArray[np.bool_]) -> None:
        """One control period of every robot; those in ``autoreset`` start their next episode."""
        t = self.task
        self._step(
            actions,
            self.action_kind,
            t.lim,
            t.n_steps,
            t.control_every,
            autoreset,
            *self._common(),
            self.reward,
            self.terms,
            self.terminated,
            self.truncated,
            self.success,
            self.collided,
        )

    def term_columns(self) -> dict[str, NDArray[np.float64]]:
        """Each named reward term of the last step, ``(n,)`` arrays."""
        return {
            name: self.terms[:, c].copy()
            for name, c in zip(REWARD_TERMS, _TERM_COLUMNS, strict=True)
        }

    def world(self, i: int) -> World | None:
        """Robot ``i``'s world as a :class:`World` (for drawing), or None in free space."""
        t = self.task
        if t.random_world:
            return World(circles=self.pool[i], bounds=t.ep[G.E_ARENA : G.E_ARENA + 4])
        w = t.scenario.world
        if w is None or (w.n_segments == 0 and w.n_circles == 0):
            return None
        return w


def check_actions(actions: Any, shape: Sequence[int]) -> NDArray[np.float64]:
    """Actions as a float64 array of ``shape``, or a one-line error."""
    try:
        a = np.asarray(actions, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"actions must be numbers, got {actions!r}") from None
    if a.shape != tuple(shape):
        if a.size == math.prod(shape):
            a = a.reshape(shape)
        else:
            raise ValueError(f"actions must have shape {tuple(shape)}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError("actions must be finite (got nan or inf)")
    return np.ascontiguousarray(a)

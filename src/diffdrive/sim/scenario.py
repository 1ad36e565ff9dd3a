"""A scenario: everything one run needs, as validated plain data."""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..controllers.base import CompiledController
from ..params import ParameterError
from ..robot import Robot
from ..world import World, WorldError, check_free
from .config import Faults, SimConfig

__all__ = ["PythonController", "Scenario"]

#: A user's controller: ``f(t [s], pose (3,), goal (2,) or (3,)) -> (v [m/s], omega [rad/s])``.
PythonController = Callable[[float, NDArray[np.float64], NDArray[np.float64]], Any]


def _vector(name: str, value: Any, sizes: tuple[int, ...]) -> tuple[float, ...]:
    try:
        arr = np.asarray(value, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a list of numbers, got {value!r}") from None
    if arr.size not in sizes:
        want = " or ".join(str(s) for s in sizes)
        raise ParameterError(f"{name} must have {want} numbers, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"{name} must be finite, got {value!r}")
    return tuple(float(v) for v in arr)


@functools.lru_cache(maxsize=1)
def _empty_world() -> World:
    """The world of free space, built once (a :class:`World` is immutable)."""
    return World.from_spec([])


@functools.lru_cache(maxsize=1)
def _default_robot() -> Robot:
    return Robot()


@functools.lru_cache(maxsize=1)
def _default_sim() -> SimConfig:
    return SimConfig()


@functools.lru_cache(maxsize=1)
def _default_faults() -> Faults:
    return Faults()


@dataclass(frozen=True)
class Scenario:
    """A complete run description.

    Attributes
    ----------
    controller : Controller or callable
        A built-in controller (``make_controller(...)``) or a Python callable
        ``f(t, pose, goal) -> (v, omega)``.
    start : tuple of float
        ``[x, y, theta]`` [m, m, rad].
    goal : tuple of float
        ``[x, y]`` or ``[x, y, theta]``.
    robot, sim, faults :
        The robot, the simulation settings and the injected faults.
    name : str
        Shown in results and used for default output folders.
    obstacles : tuple of dict
        Obstacle descriptions (``{segment: ...}``, ``{polygon: ...}``, ... as in
        :meth:`diffdrive.world.World.from_spec`); empty for free space.
    description : str
        Free text: what the scenario shows (a figure's caption, a claim to check).
    bounds : tuple of float or None
        ``[xmin, ymin, xmax, ymax]`` [m] walls around the world, or none.
    sensors : tuple
        Range sensors on the robot (:mod:`diffdrive.sensors` configs); their readings reach
        the controller at each control sample.
    world : World
        Built from ``obstacles`` and ``bounds`` (pass one to skip the build).
    estimation : Estimation or None
        Localisation (beacons, their sensor, the estimator), or none.
    hil : HILPlant or None
        How rough the emulated robot is in hardware in the loop
        (:class:`diffdrive.embedded.hil.HILPlant`); only ``diffdrive hil`` reads it.
    """

    controller: CompiledController | PythonController
    start: tuple[float, ...] = (0.0, 0.0, 0.0)
    goal: tuple[float, ...] = (1.0, 1.0)
    # the defaults are immutable, so every scenario shares one of each
    robot: Robot = field(default_factory=_default_robot)
    sim: SimConfig = field(default_factory=_default_sim)
    faults: Faults = field(default_factory=_default_faults)
    name: str = "scenario"
    obstacles: tuple[Any, ...] = ()
    description: str = ""
    bounds: tuple[float, ...] | None = None
    sensors: tuple[Any, ...] = ()
    world: World | None = None
    estimation: Any = None
    hil: Any = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", _vector("start", self.start, (3,)))
        object.__setattr__(self, "goal", _vector("goal", self.goal, (2, 3)))
        if not (isinstance(self.controller, CompiledController) or callable(self.controller)):
            raise ParameterError("controller must be a built-in Controller or a callable")
        for attr, kind in (("robot", Robot), ("sim", SimConfig), ("faults", Faults)):
            if not isinstance(getattr(self, attr), kind):
                raise ParameterError(f"{attr} must be a {kind.__name__}")
        self.robot.check_step(self.sim.dt)  # the dynamic model's step bound (robot.max_dt)
        if not math.isfinite(sum(self.start)):
            raise ParameterError("start must be finite")
        object.__setattr__(self, "obstacles", tuple(self.obstacles))
        object.__setattr__(self, "sensors", tuple(self.sensors))
        if self.estimation is not None:
            from ..estimation.config import Estimation

            if not isinstance(self.estimation, Estimation):
                raise ParameterError("estimation must be a diffdrive.estimation.Estimation")
        if self.sim.feedback == "estimate" and self.estimation is None:
            raise ParameterError(
                "simulation.feedback: estimate needs an estimator (and beacons) in the scenario"
            )
        from ..controllers.wheel_pi import ContinuousPIConfig
        from .sensing import pack_sensors

        if isinstance(self.robot.wheel_loop, ContinuousPIConfig):
            # the simulator runs eq 4.2 at the plant step: check the design holds there
            try:
                replace(self.robot.wheel_loop, sample_time=self.sim.dt)
            except ParameterError as exc:
                raise ParameterError(
                    f"robot.wheel_loop at the plant step dt = {self.sim.dt} s: {exc}"
                ) from None

        try:
            pack_sensors(self.sensors)
        except ParameterError as exc:
            raise ParameterError(f"sensors: {exc}") from None
        check_sensors = getattr(getattr(self.controller, "config", None), "check_sensors", None)
        if callable(check_sensors):  # a law that needs particular sensors says so
            check_sensors(self.sensors)
        if self.world is None and not self.obstacles and self.bounds is None:
            object.__setattr__(self, "world", _empty_world())  # immutable: one for all
        if self.world is None:
            try:
                world = World.from_spec(list(self.obstacles), bounds=self.bounds)
            except WorldError as exc:
                raise ParameterError(f"obstacles: {exc}") from None
            object.__setattr__(self, "world", world)
        if self.obstacles or self.bounds is not None:
            radius = self.robot.footprint_radius
            assert self.world is not None
            try:
                check_free(self.world, self.start[:2], radius, what="start")
                check_free(self.world, self.goal[:2], 0.0, what="goal")
            except WorldError as exc:
                raise ParameterError(str(exc)) from None

    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (validated again).

        New ``obstacles`` or ``bounds`` build a new world (unless a ``world`` is given too).
        """
        if ("obstacles" in changes or "bounds" in changes) and "world" not in changes:
            changes["world"] = None
        return replace(self, **changes)

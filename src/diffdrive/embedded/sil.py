"""Software in the loop: the firmware's C controllers as registered controllers.

``firmware.cartesian``, ``firmware.posture``, ``firmware.path``, ``firmware.switching`` and
``firmware.boundary_following`` take exactly the keys of ``cartesian``, ``posture``, ``path``,
``switching`` and ``boundary_following`` (they share the config classes) and compute each
command with the C core of ``firmware/``, compiled into the package's extension when it was
installed (:mod:`diffdrive.embedded.binding`), in single precision as on the robot. The C
config structs are filled from the config's ``pack()`` through the field-by-field plan the
binding checked against the headers. The simulator runs them through its Python path, one call
per control sample, so a scenario can swap ``type: cartesian`` for ``type: firmware.cartesian``
and compare the two closed loops.

The extension is loaded when a controller is built, never when this module is imported; a
missing, stale or mismatched one raises :class:`~diffdrive.embedded.binding.FirmwareError`
then, whose message names the fix.

The heading is wrapped to (-pi, pi] in double precision before it reaches the C code, as the
firmware's odometry keeps it: the simulator's heading is continuous and, in float, would lose
precision as the robot turns round and round.

Each object mirrors its state into ``state`` the way the compiled controller keeps it, so the
conformance check and the mode codes read the same: for ``posture`` the driving direction in
``state[0]`` and the mode code in ``state[-1]``, for ``path`` the waypoint index in both; a
behaviour mirrors every field of its C state struct into the declared state field of the same
name (:data:`diffdrive.embedded.layout.STATE_LAYOUTS`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..behaviours.boundary import BOUNDARY_MODES, BoundaryFollowingConfig
from ..behaviours.switching import SWITCHING_MODES, SwitchingConfig
from ..controllers.cartesian import CartesianConfig
from ..controllers.path import PathConfig
from ..controllers.posture import PostureConfig
from ..controllers.tracking import TrackingConfig
from ..law import Command, Law, Observation, goal_vector, state_size
from ..registry import ControllerSpec, get_controller, register
from . import binding as firmware

__all__ = [
    "FirmwareBoundary",
    "FirmwareCartesian",
    "FirmwareController",
    "FirmwarePath",
    "FirmwarePosture",
    "FirmwareSwitching",
    "FirmwareTracking",
]


class FirmwareController:
    """A C controller of the firmware in the one call convention of the package.

    ``controller(obs) -> Command`` with ``obs`` an :class:`~diffdrive.law.Observation`;
    ``reset()`` clears the state, never the gains.

    Parameters
    ----------
    spec : ControllerSpec
        The registry entry.
    config : object
        The validated configuration (the Python controller's config class).

    Raises
    ------
    diffdrive.embedded.binding.FirmwareError
        If the firmware library is missing or does not match; the message names the fix.
    """

    observes = True

    def __init__(self, spec: ControllerSpec, config: Any) -> None:
        self.spec = spec
        self.config = config
        self.params: NDArray[np.float64] = np.ascontiguousarray(config.pack(), dtype=np.float64)
        self.state: NDArray[np.float64] = np.zeros(state_size(spec))
        self._setup()

    def _setup(self) -> None:
        raise NotImplementedError

    @property
    def name(self) -> str:
        """The registered name."""
        return self.spec.name

    def reset(self) -> None:
        """Clear the controller's state; the configuration is kept."""
        self.state[:] = 0.0

    @property
    def modes(self) -> tuple[str, ...]:
        """The law's mode names."""
        return self.spec.modes

    def __call__(self, obs: Observation) -> Command:
        """The command for the pose and goal of ``obs``."""
        p = np.asarray(obs.pose, dtype=float)
        v, w = self._step(float(p[0]), float(p[1]), wrap_angle(float(p[2])), goal_vector(obs.goal))
        return Command(v, w, int(self.state[-1]))

    def _step(
        self, x: float, y: float, theta: float, goal: NDArray[np.float64]
    ) -> tuple[float, float]:
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.spec.name!r}, {self.config!r})"


class FirmwareBehaviour(FirmwareController):
    """A C obstacle-avoidance behaviour: the observation's readings reach the C code.

    After each step the C state struct is mirrored into ``state`` by name, each C field into
    the declared state field it is checked against (the mode into ``mode``). The
    single-precision command is clamped to the config's ``v_max`` and ``omega_max`` in double:
    ``float(0.15)`` is a hair above 0.15.
    """

    _c: Any
    _state_type = ""

    def __init__(self, spec: ControllerSpec, config: Any) -> None:
        from .layout import STATE_LAYOUTS

        super().__init__(spec, config)
        c_state = next(x for x in STATE_LAYOUTS if x.c_type == self._state_type)
        index = {name: i for i, name in enumerate(spec.state)}
        self._plan = [(tuple(p.split(".")), index[c_state.rename.get(p, p)]) for p in c_state.types]

    def _mirror(self) -> None:
        for path, i in self._plan:
            value: Any = self._c.state
            for part in path:
                value = getattr(value, part)
            self.state[i] = float(value)

    def reset(self) -> None:
        """Back to go to goal, forgetting what the behaviour remembers; gains are kept."""
        super().reset()
        self._c.reset()

    def __call__(self, obs: Observation) -> Command:
        """The command for the pose, goal and readings of ``obs``."""
        p = np.asarray(obs.pose, dtype=float)
        g = goal_vector(obs.goal)
        v, omega = self._c.step(
            float(p[0]),
            float(p[1]),
            wrap_angle(float(p[2])),
            float(g[0]),
            float(g[1]),
            obs.readings,
            obs.dt,
        )
        self._mirror()
        v_max, omega_max = float(self.config.v_max), float(self.config.omega_max)
        v, omega = min(max(v, -v_max), v_max), min(max(omega, -omega_max), omega_max)
        return Command(v, omega, int(self._c.mode))


class FirmwareSwitching(FirmwareBehaviour):
    """``firmware.switching``: the C switching behaviour (``ddc_switching_step``)."""

    _state_type = "ddc_switching_t"

    def _setup(self) -> None:
        self._c = firmware.SwitchingC(self.params)


class FirmwareBoundary(FirmwareBehaviour):
    """``firmware.boundary_following``: the C boundary follower (``ddc_boundary_step``)."""

    _state_type = "ddc_boundary_t"

    def _setup(self) -> None:
        self._c = firmware.BoundaryC(self.params)


class FirmwareCartesian(FirmwareController):
    """``firmware.cartesian``: the C cartesian law (``ddc_cartesian_step``)."""

    def _setup(self) -> None:
        self._c = firmware.CartesianC(self.params)

    def _step(
        self, x: float, y: float, theta: float, goal: NDArray[np.float64]
    ) -> tuple[float, float]:
        return self._c.step(x, y, theta, float(goal[0]), float(goal[1]))


class FirmwareTracking(FirmwareController):
    """``firmware.tracking``: the C tracking law (``ddc_tracking_step``); the goal is ignored."""

    def _setup(self) -> None:
        self._c = firmware.TrackingC(self.params)

    def __call__(self, obs: Observation) -> Command:
        """The command at the observation's time for its pose."""
        p = np.asarray(obs.pose, dtype=float)
        v, w = self._c.step(float(obs.t), float(p[0]), float(p[1]), wrap_angle(float(p[2])))
        return Command(v, w, 0)


class FirmwarePosture(FirmwareController):
    """``firmware.posture``: the C running-reference posture law (``ddc_posture_step``)."""

    def _setup(self) -> None:
        self._c = firmware.PostureC(self.params)

    def reset(self) -> None:
        """Forget the driving direction; the configuration is kept."""
        super().reset()
        self._c.reset()

    def _step(
        self, x: float, y: float, theta: float, goal: NDArray[np.float64]
    ) -> tuple[float, float]:
        command = self._c.step(x, y, theta, [float(g) for g in goal])
        self.state[0] = self._c.direction
        self.state[-1] = self._c.mode
        return command


class FirmwarePath(FirmwareController):
    """``firmware.path``: the C waypoint tracker (``ddc_path_step``); the goal is ignored."""

    def _setup(self) -> None:
        self._c = firmware.PathC(self.params)

    def reset(self) -> None:
        """Start again from the first waypoint; the configuration is kept."""
        super().reset()
        self._c.reset()

    def _step(
        self, x: float, y: float, theta: float, goal: NDArray[np.float64]
    ) -> tuple[float, float]:
        command = self._c.step(x, y, theta)
        self.state[0] = self.state[-1] = self._c.index
        return command


def _factory(name: str, cls: type[FirmwareController]) -> Any:
    def build(config: Any) -> FirmwareController:
        return cls(get_controller(name), config)

    build.__doc__ = f"Build ``{name}`` from its validated configuration."
    return build


_ENTRIES: tuple[tuple[str, type, type[FirmwareController], str], ...] = (
    ("firmware.cartesian", CartesianConfig, FirmwareCartesian, "the C cartesian law, in the loop"),
    ("firmware.posture", PostureConfig, FirmwarePosture, "the C posture law, in the loop"),
    ("firmware.path", PathConfig, FirmwarePath, "the C waypoint tracker, in the loop"),
    ("firmware.tracking", TrackingConfig, FirmwareTracking, "the C tracking law, in the loop"),
    (
        "firmware.switching",
        SwitchingConfig,
        FirmwareSwitching,
        "the C switching behaviour, in the loop",
    ),
    (
        "firmware.boundary_following",
        BoundaryFollowingConfig,
        FirmwareBoundary,
        "the C boundary follower, in the loop",
    ),
)

_MODES = {
    "firmware.switching": SWITCHING_MODES,
    "firmware.boundary_following": BOUNDARY_MODES,
}


def register_sil() -> None:
    """Register the firmware's C controllers (``firmware.*``); called by the registry."""
    for name, config_cls, cls, summary in _ENTRIES:
        twin = get_controller(name.removeprefix("firmware."))  # the Python law it mirrors
        register(
            Law(
                name,
                config_cls,
                summary,
                factory=_factory(name, cls),
                state=twin.state,
                modes=twin.modes,
            )
        )

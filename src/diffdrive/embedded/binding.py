"""The firmware's C core in Python: a cffi extension compiled from the firmware's own headers.

``diffdrive.embedded._ddc`` is built when the package is installed (``pip install .`` or
``pip install -e .``; ``setup.py`` runs ``_build_ffi.py`` through cffi's ``cffi_modules``): its
declarations are read out of ``firmware/src/ddc.h`` and the headers it includes, and it
compiles the same C99 sources that run on the robot. This module loads it, checks its interface
version, checks that it was built from the sources now in the tree (in a source checkout),
checks every config and state struct field by field against the Python declarations
(:mod:`diffdrive.embedded.layout`), and exposes thin wrappers with the signatures of the
Python kernels they mirror, so the two can be compared on the same inputs and the C
controllers run inside the simulator.

The extension is loaded on first use, never at import; a missing, stale or mismatched one
raises :class:`FirmwareError` naming the command that fixes it.

The C core computes in single precision (``float``), as it does on the ATmega328P; expect
agreement with the double-precision Python kernels to about 1e-5 relative.
"""

from __future__ import annotations

import functools
import importlib
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .layout import LayoutError, Slot, check_layouts
from .layout import avr_offset as _avr_offset

__all__ = [
    "ABI_VERSION",
    "EXTENSION",
    "BoundaryC",
    "CartesianC",
    "Core",
    "FirmwareError",
    "LimiterC",
    "PathC",
    "PostureC",
    "SwitchingC",
    "WheelPIC",
    "avr_offset",
    "c_arc_increment",
    "c_cartesian_command",
    "c_odometry_increment",
    "c_path_command",
    "c_posture_command",
    "c_twist_to_wheels",
    "c_wrap_to_pi",
    "load",
    "source_dir",
]

#: The interface version this module speaks (``DDC_ABI_VERSION`` in ``ddc_abi.h``).
ABI_VERSION = 2
#: The compiled extension's module name.
EXTENSION = "diffdrive.embedded._ddc"
_BUILD_HINT = (
    "install the package to compile it (`pip install -e .` in the repository, or "
    "`make .venv/.installed`; it needs a C compiler, see firmware/install-deps.sh)"
)
_REBUILD_HINT = "rebuild it with `make ffi` (or `python src/diffdrive/embedded/_build_ffi.py`)"
_CONFIGS = {
    "cartesian": "diffdrive.controllers.cartesian:CartesianConfig",
    "posture": "diffdrive.controllers.posture:PostureConfig",
    "path": "diffdrive.controllers.path:PathConfig",
    "switching": "diffdrive.behaviours.switching:SwitchingConfig",
    "boundary": "diffdrive.behaviours.boundary:BoundaryFollowingConfig",
    "tracking": "diffdrive.controllers.tracking:TrackingConfig",
}


class FirmwareError(RuntimeError, OSError):
    """The firmware extension is missing, stale, or does not match this module.

    It is an :class:`OSError` too, so that the scenario loader reports it as a scenario error
    (naming the file and the fix) when a scenario asks for a ``firmware.*`` controller.
    """


@dataclass(frozen=True)
class Core:
    """The loaded extension: its ``ffi`` and ``lib`` and the checked fill plan of each config.

    ``plans[name]`` (``name`` in ``cartesian``, ``posture``, ``path``, ``switching``,
    ``boundary``) lists, for each field of the C config struct, the slot of the Python config's
    ``pack()`` it is filled from.
    """

    ffi: Any
    lib: Any
    plans: dict[str, list[Slot]]
    module: str


def source_dir() -> Path | None:
    """``firmware/src`` of the source checkout this module lives in, or None when installed."""
    root = Path(__file__).resolve().parents[3]
    src = root / "firmware" / "src"
    return src if (src / "ddc.h").is_file() and (root / "src" / "diffdrive").is_dir() else None


def load(module: str | None = None) -> Core:
    """Load and check the firmware extension (cached per module name).

    Parameters
    ----------
    module : str, optional
        The extension's module name; default :data:`EXTENSION` (the tests load variants).

    Returns
    -------
    Core
        The checked extension.

    Raises
    ------
    FirmwareError
        If the extension is missing or cannot be imported, is not the firmware's, speaks
        another interface version, was built from other sources than the checkout's
        ``firmware/src`` holds, or a struct differs from its Python declaration; the message
        names the fix.
    """
    return _load(module or EXTENSION)


@functools.lru_cache(maxsize=8)
def _load(module: str) -> Core:
    try:
        ext = importlib.import_module(module)
    except ImportError as exc:
        raise FirmwareError(
            f"the firmware extension {module} is not built ({exc}): {_BUILD_HINT}"
        ) from exc
    if not (hasattr(ext, "ffi") and hasattr(getattr(ext, "lib", None), "ddc_abi_version")):
        raise FirmwareError(f"{module} is not the diffdrive firmware extension: {_BUILD_HINT}")
    ffi, lib = ext.ffi, ext.lib
    version = int(lib.ddc_abi_version())
    if version != ABI_VERSION:
        raise FirmwareError(
            f"{module} has interface version {version}, this module expects {ABI_VERSION}: "
            f"{_REBUILD_HINT}"
        )
    src = source_dir()
    if module == EXTENSION and src is not None:
        from ._build_ffi import source_hash

        built = ffi.string(lib.ddc_ffi_source_hash()).decode()
        if built != source_hash(src):
            raise FirmwareError(
                f"{module} was built from other firmware sources than {src} now holds: "
                f"{_REBUILD_HINT}"
            )
    try:
        plans = check_layouts(ffi)
    except LayoutError as exc:
        raise FirmwareError(
            f"{module}: the C structs differ from the Python declarations:\n{exc}"
        ) from exc
    return Core(ffi, lib, {k: plans[v] for k, v in _CONFIGS.items()}, module)


def avr_offset(c_type: str, path: str) -> int:
    """Byte offset of field ``path`` of ``c_type`` on the ATmega328P (1-byte alignment).

    From the headers the extension was built from; see :func:`.layout.avr_offset`.
    """
    try:
        return _avr_offset(load().ffi, c_type, path)
    except LayoutError as exc:
        raise FirmwareError(str(exc)) from exc


def _fill(target: Any, plan: list[Slot], params: Sequence[float]) -> None:
    """Write each C field of ``target`` from its ``pack()`` slot (integers for code fields)."""
    for slot in plan:
        obj = target
        for part in slot.path[:-1]:
            obj = getattr(obj, part)
        value = params[slot.index]
        setattr(obj, slot.path[-1], int(value) if slot.integer else float(value))


def _floats(params: Iterable[float], count: int, what: str) -> list[float]:
    p = [float(v) for v in params]
    if len(p) != count:
        raise ValueError(f"params must be {what}.pack() ({count} values), got {len(p)}")
    return p


def _config(core: Core, kind: str, params: Sequence[float]) -> Any:
    c_type = {
        "cartesian": "ddc_cartesian_config_t *",
        "posture": "ddc_posture_config_t *",
        "path": "ddc_path_config_t *",
        "switching": "ddc_switching_config_t *",
        "boundary": "ddc_boundary_config_t *",
        "tracking": "ddc_tracking_config_t *",
    }[kind]
    cfg = core.ffi.new(c_type)
    _fill(cfg, core.plans[kind], params)
    return cfg


def c_wrap_to_pi(angle: float) -> float:
    """C ``ddc_wrap_to_pi``: ``angle`` [rad] wrapped to (-pi, pi]."""
    return float(load().lib.ddc_wrap_to_pi(angle))


def c_arc_increment(theta: float, ds: float, dtheta: float) -> tuple[float, float]:
    """C ``ddc_arc_increment``: ``(dx, dy)`` of an arc, as ``kinematics.arc_increment``."""
    core = load()
    dx, dy = core.ffi.new("float *"), core.ffi.new("float *")
    core.lib.ddc_arc_increment(theta, ds, dtheta, dx, dy)
    return float(dx[0]), float(dy[0])


def c_odometry_increment(
    x: float,
    y: float,
    theta: float,
    ticks_left: float,
    ticks_right: float,
    metres_per_tick: float,
    wheel_separation: float,
    method: int,
) -> tuple[float, float, float]:
    """C ``ddc_odometry_step`` with the signature of ``odometry.odometry_increment``.

    The C heading is wrapped to (-pi, pi]; the Python one is not.
    """
    core = load()
    cfg = core.ffi.new("ddc_odometry_config_t *")
    cfg.metres_per_tick = metres_per_tick
    cfg.wheel_separation = wheel_separation
    cfg.method = 0 if method == 0 else 1
    pose = core.ffi.new("ddc_pose_t *", {"x": x, "y": y, "theta": theta})
    core.lib.ddc_odometry_step(cfg, pose, ticks_left, ticks_right)
    return float(pose.x), float(pose.y), float(pose.theta)


def c_cartesian_command(
    params: Sequence[float], x: float, y: float, theta: float, gx: float, gy: float
) -> tuple[float, float]:
    """C ``ddc_cartesian_step`` with the signature of ``cartesian.cartesian_command``.

    ``params`` is ``CartesianConfig(...).pack()``.
    """
    c = CartesianC(params)
    return c.step(x, y, theta, gx, gy)


def c_twist_to_wheels(
    v: float, omega: float, wheel_radius: float, wheel_separation: float
) -> tuple[float, float]:
    """C ``ddc_twist_to_wheels``: wheel speeds ``(left, right)`` [rad/s] (eq 4.5)."""
    core = load()
    out = core.ffi.new("float[2]")
    twist = core.ffi.new("ddc_twist_t *", {"v": v, "omega": omega})
    core.lib.ddc_twist_to_wheels(twist, wheel_radius, wheel_separation, out)
    return float(out[0]), float(out[1])


def c_posture_command(
    params: Sequence[float],
    direction: int,
    x: float,
    y: float,
    theta: float,
    goal: Sequence[float],
) -> tuple[float, float, int, int]:
    """C ``ddc_posture_step`` for ``PostureConfig(...).pack()`` and a packed goal.

    Parameters
    ----------
    params : sequence of float
        ``PostureConfig.pack()`` (7 values).
    direction : int
        The remembered driving direction: 0 (undecided), +1 or -1.
    x, y, theta : float
        Pose [m, m, rad].
    goal : sequence of float
        ``[x, y, theta, has_theta]`` as ``dispatch.goal_vector`` packs it.

    Returns
    -------
    tuple
        ``(v, omega, direction, mode)`` after the step.
    """
    c = PostureC(params)
    c.state.direction = int(direction)
    v, omega = c.step(x, y, theta, goal)
    return v, omega, c.direction, c.mode


def c_path_command(
    params: Sequence[float], index: int, x: float, y: float, theta: float
) -> tuple[float, float, int]:
    """C ``ddc_path_step`` for ``PathConfig(...).pack()``; returns ``(v, omega, index)``."""
    c = PathC(params)
    c.state.index = int(index)
    v, omega = c.step(x, y, theta)
    return v, omega, c.index


class _Unit:
    """What every wrapper holds: the loaded core and its pose, goal and command buffers."""

    def __init__(self) -> None:
        self._core = load()
        ffi = self._core.ffi
        self._lib = self._core.lib
        self._pose = ffi.new("ddc_pose_t *")
        self._point = ffi.new("ddc_point_t *")
        self._cmd = ffi.new("ddc_twist_t *")

    def _set_pose(self, x: float, y: float, theta: float) -> None:
        self._pose.x, self._pose.y, self._pose.theta = x, y, theta


class WheelPIC(_Unit):
    """The C velocity-form wheel PI (``ddc_wheel_pi_step``) with its own state.

    Parameters
    ----------
    kp, ki : float
        Gains on ticks per sample (thesis firmware: 50 and 5).
    out_min, out_max : float
        Output limits [PWM counts]; ``out_min = 0`` for unsigned output.
    """

    def __init__(
        self, kp: float = 50.0, ki: float = 5.0, out_min: float = -255.0, out_max: float = 255.0
    ) -> None:
        if not (math.isfinite(out_min) and math.isfinite(out_max) and out_min < out_max):
            raise ValueError(f"need finite out_min < out_max, got {out_min}, {out_max}")
        super().__init__()
        ffi = self._core.ffi
        self.config = ffi.new(
            "ddc_wheel_pi_config_t *", {"kp": kp, "ki": ki, "out_min": out_min, "out_max": out_max}
        )
        self.state = ffi.new("ddc_wheel_pi_t *")
        self.reset()

    def reset(self) -> None:
        """Zero the output and the error memory; gains are kept."""
        self._lib.ddc_wheel_pi_reset(self.state)

    def step(self, target_ticks: float, measured_ticks: float) -> float:
        """One sample: return the new output [PWM counts]."""
        return float(
            self._lib.ddc_wheel_pi_step(self.config, self.state, target_ticks, measured_ticks)
        )


class LimiterC(_Unit):
    """The C speed and acceleration limiter (``ddc_limiter_step``) for one channel.

    Parameters
    ----------
    max_value : float
        ``|output|`` limit, > 0 (``inf`` for none).
    max_rate : float
        ``|d output / dt|`` limit per second, > 0 (``inf`` for none).
    """

    def __init__(self, max_value: float = math.inf, max_rate: float = math.inf) -> None:
        super().__init__()
        ffi = self._core.ffi
        self.config = ffi.new(
            "ddc_limiter_config_t *", {"max_value": max_value, "max_rate": max_rate}
        )
        self.state = ffi.new("ddc_limiter_t *")
        self.reset()

    def reset(self, value: float = 0.0) -> None:
        """Restart from ``value``."""
        self._lib.ddc_limiter_reset(self.state, value)

    def step(self, target: float, dt: float) -> float:
        """One step of ``dt`` [s] towards ``target``; return the limited output."""
        return float(self._lib.ddc_limiter_step(self.config, self.state, target, dt))


def _cartesian_floats(params: Iterable[float]) -> list[float]:
    """The six numbers of ``CartesianConfig.pack()`` that the C law reads.

    The seventh, ``wrap_heading_error``, must be on: the C law always wraps.
    """
    p = [float(v) for v in params]
    if len(p) not in (6, 7):
        raise ValueError(f"params must be CartesianConfig.pack() (6 or 7 values), got {len(p)}")
    if len(p) == 7 and p[6] == 0.0:
        raise ValueError(
            "wrap_heading_error: false has no C twin (the C cartesian law always wraps)"
        )
    return p[:6]


class CartesianC(_Unit):
    """The C cartesian law (``ddc_cartesian_step``) with its configuration held in C form.

    The law has no state; the object keeps the C structs so that a call in the simulator's
    loop allocates nothing on the C side.

    Parameters
    ----------
    params : sequence of float
        ``CartesianConfig(...).pack()`` (the six numbers, optionally the wrap switch on).
    """

    def __init__(self, params: Iterable[float]) -> None:
        p = _cartesian_floats(params)
        super().__init__()
        self.config = _config(self._core, "cartesian", p)

    def reset(self) -> None:
        """Nothing to clear: the cartesian law is memoryless."""

    def step(self, x: float, y: float, theta: float, gx: float, gy: float) -> tuple[float, float]:
        """Return ``(v [m/s], omega [rad/s])`` for pose ``(x, y, theta)`` and goal ``(gx, gy)``."""
        self._set_pose(x, y, theta)
        self._point.x, self._point.y = gx, gy
        self._lib.ddc_cartesian_step(self.config, self._pose, self._point, self._cmd)
        return float(self._cmd.v), float(self._cmd.omega)


class TrackingC(_Unit):
    """The C tracking law (``ddc_tracking_step``): the Kanayama law on its reference.

    Parameters
    ----------
    params : sequence of float
        ``TrackingConfig(...).pack()`` (10 values).
    """

    def __init__(self, params: Iterable[float]) -> None:
        p = _floats(params, 10, "TrackingConfig")
        super().__init__()
        self.config = _config(self._core, "tracking", p)

    def reset(self) -> None:
        """Nothing to clear: the law is a function of the time and the pose."""

    def step(self, t: float, x: float, y: float, theta: float) -> tuple[float, float]:
        """Return ``(v [m/s], omega [rad/s])`` at time ``t`` [s] for pose ``(x, y, theta)``."""
        self._set_pose(x, y, theta)
        self._lib.ddc_tracking_step(self.config, t, self._pose, self._cmd)
        return float(self._cmd.v), float(self._cmd.omega)


class PostureC(_Unit):
    """The C running-reference posture law (``ddc_posture_step``) with its own state.

    Parameters
    ----------
    params : sequence of float
        ``PostureConfig(...).pack()`` (7 values; the last is ``allow_reverse``).
    """

    def __init__(self, params: Iterable[float]) -> None:
        p = _floats(params, 7, "PostureConfig")
        p[6] = 1.0 if p[6] != 0.0 else 0.0
        super().__init__()
        self.config = _config(self._core, "posture", p)
        self.state = self._core.ffi.new("ddc_posture_t *")
        self._goal_pose = self._core.ffi.new("ddc_pose_t *")
        self.reset()

    @property
    def direction(self) -> int:
        """Driving direction: 0 before the first decision, +1 forwards, -1 backwards."""
        return int(self.state.direction)

    @property
    def mode(self) -> int:
        """Mode of the last step (``posture.POSTURE_MODES`` codes)."""
        return int(self.state.mode)

    def reset(self) -> None:
        """Forget the driving direction; gains are kept."""
        self._lib.ddc_posture_reset(self.state)

    def step(self, x: float, y: float, theta: float, goal: Sequence[float]) -> tuple[float, float]:
        """Return ``(v, omega)`` for the pose and a goal packed as ``[x, y, theta, has_theta]``."""
        self._set_pose(x, y, theta)
        g = self._goal_pose
        g.x, g.y, g.theta = float(goal[0]), float(goal[1]), float(goal[2])
        has_theta = 1 if goal[3] != 0.0 else 0
        self._lib.ddc_posture_step(self.config, self.state, self._pose, g, has_theta, self._cmd)
        return float(self._cmd.v), float(self._cmd.omega)


class PathC(_Unit):
    """The C waypoint tracker (``ddc_path_step``) with its waypoints and state.

    Parameters
    ----------
    params : sequence of float
        ``PathConfig(...).pack()``: the six cartesian values, the look-ahead, the waypoint
        count ``n`` (1 to 255) and ``n`` pairs ``x, y``.
    """

    def __init__(self, params: Iterable[float]) -> None:
        p = [float(v) for v in params]
        n = int(p[7]) if len(p) > 7 else 0
        if n < 1 or n > 255 or len(p) != 8 + 2 * n:
            raise ValueError("params must be PathConfig.pack() with 1 to 255 waypoints")
        super().__init__()
        ffi = self._core.ffi
        self.config = _config(self._core, "path", p)
        # the C config points into this array: it lives as long as the object
        self._points = ffi.new(
            "ddc_point_t[]", [{"x": p[8 + 2 * i], "y": p[9 + 2 * i]} for i in range(n)]
        )
        self.config.waypoints = self._points
        self.config.count = n
        self.state = ffi.new("ddc_path_t *")
        self.reset()

    @property
    def index(self) -> int:
        """Index of the waypoint now driven to."""
        return int(self.state.index)

    def reset(self) -> None:
        """Start again from the first waypoint."""
        self._lib.ddc_path_reset(self.state)

    def step(self, x: float, y: float, theta: float) -> tuple[float, float]:
        """Return ``(v, omega)`` towards the current waypoint, advancing it when within reach."""
        self._set_pose(x, y, theta)
        self._lib.ddc_path_step(self.config, self.state, self._pose, self._cmd)
        return float(self._cmd.v), float(self._cmd.omega)


#: Most readings a C behaviour step takes (its count argument is a uint8_t).
C_MAX_READINGS = 255


class _BehaviourC(_Unit):
    """What the C behaviours share: the readings buffer, reset and step.

    A subclass names its config kind and C types; ``config`` and ``state`` are cffi structs.
    """

    _kind = ""
    _state_type = ""

    def __init__(self, params: Iterable[float]) -> None:
        from ..law import index_of
        from .layout import _resolve

        declared = _resolve(_CONFIGS[self._kind])  # the count and name from the declaration
        p = _floats(params, len(index_of(declared)), declared.__name__)
        super().__init__()
        ffi = self._core.ffi
        self.config = _config(self._core, self._kind, p)
        self.state = ffi.new(f"{self._state_type} *")
        self._readings = ffi.new("ddc_reading_t[]", C_MAX_READINGS)
        self._c_reset = getattr(self._lib, f"ddc_{self._kind}_reset")
        self._c_step = getattr(self._lib, f"ddc_{self._kind}_step")
        self.reset()

    @property
    def mode(self) -> int:
        """Mode code (the Python behaviour's mode names index it)."""
        return int(self.state.mode)

    def reset(self) -> None:
        """Back to the behaviour's first mode, with everything it remembered forgotten."""
        self._c_reset(self.state)

    def step(
        self,
        x: float,
        y: float,
        theta: float,
        gx: float,
        gy: float,
        obs: Any = None,
        period: float = 0.0,
    ) -> tuple[float, float]:
        """Return ``(v, omega)`` for the pose, the goal and an observation array (or none).

        With ``period`` [s] > 0 the command then passes ``ddc_avoid_guard_period`` for a
        command held that long (diffdrive.behaviours.common's period guard).
        """
        n = self._fill(x, y, theta, gx, gy, obs)
        self._c_step(self.config, self.state, self._pose, self._point, self._readings, n, self._cmd)
        if period > 0.0:
            limits = self._core.ffi.addressof(self.config, "limits")
            self._lib.ddc_avoid_guard_period(
                limits, self._readings, n, self._pose, float(period), self._cmd
            )
        return float(self._cmd.v), float(self._cmd.omega)

    def _fill(self, x: float, y: float, theta: float, gx: float, gy: float, obs: Any) -> int:
        """Copy pose, goal and the readings of ``obs`` (or none) into the C buffers."""
        from ..observation import N_READINGS_AT, READING_FIELDS, READINGS_AT, block_size

        self._set_pose(x, y, theta)
        self._point.x, self._point.y = gx, gy
        if obs is None:
            return 0
        o = np.asarray(obs, dtype=float)
        if o.ndim != 1 or o.shape[0] < block_size(0):
            raise ValueError("obs must be a readings block (diffdrive.observation)")
        n = int(o[N_READINGS_AT])
        if not 0 <= n <= C_MAX_READINGS:
            raise ValueError(
                f"obs holds {n} readings, the C behaviours take at most {C_MAX_READINGS}"
            )
        if o.shape[0] != block_size(n):
            raise ValueError(
                f"obs must be a readings block of {block_size(n)} floats for its {n} "
                f"readings, got {o.shape[0]}"
            )
        for i in range(n):
            r = self._readings[i]
            base = READINGS_AT + READING_FIELDS * i
            rng, ang, mx, my, flag = o[base : base + READING_FIELDS]
            r.range, r.angle, r.mount_x, r.mount_y = float(rng), float(ang), float(mx), float(my)
            r.flag = int(flag)
        return n


class SwitchingC(_BehaviourC):
    """The C switching behaviour (``ddc_switching_step``) with its state.

    Parameters
    ----------
    params : sequence of float
        ``SwitchingConfig(...).pack()`` (16 values).
    """

    _kind = "switching"
    _state_type = "ddc_switching_t"


class BoundaryC(_BehaviourC):
    """The C boundary-following (and Bug2) behaviour (``ddc_boundary_step``) with its state.

    Parameters
    ----------
    params : sequence of float
        ``BoundaryFollowingConfig(...).pack()`` or ``Bug2Config(...).pack()`` (20 values).
    """

    _kind = "boundary"
    _state_type = "ddc_boundary_t"

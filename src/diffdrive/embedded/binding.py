"""The firmware's C core, loaded from the host shared library through ctypes.

``make -C firmware shared`` builds ``firmware/build/libddc.so`` from the same C99 sources
that run on the robot; this module finds it (or the file named by the environment variable
``DIFFDRIVE_LIBDDC``), checks that its interface version and struct layouts match what is
declared here, and exposes thin wrappers with the signatures of the Python kernels they
mirror, so the two can be compared on the same inputs and the C controllers run inside the
simulator.

The library is never built implicitly: a missing or mismatched one raises
:class:`FirmwareError` naming the command that fixes it.

The C core computes in single precision (``float``), as it does on the ATmega328P; expect
agreement with the double-precision Python kernels to about 1e-5 relative.
"""

from __future__ import annotations

import ctypes
import functools
import math
import os
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "ABI_VERSION",
    "ENV_VAR",
    "BoundaryC",
    "CartesianC",
    "FirmwareError",
    "LimiterC",
    "PathC",
    "PostureC",
    "SwitchingC",
    "WheelPIC",
    "c_arc_increment",
    "c_cartesian_command",
    "c_odometry_increment",
    "c_path_command",
    "c_posture_command",
    "c_twist_to_wheels",
    "c_wrap_to_pi",
    "default_library_path",
    "library_path",
    "load",
]

#: The interface version this module speaks (``DDC_ABI_VERSION`` in ``ddc_abi.h``).
ABI_VERSION = 1
#: Environment variable that overrides the library's location.
ENV_VAR = "DIFFDRIVE_LIBDDC"
_BUILD_HINT = "build it with `make -C firmware shared` from the repository root"


class FirmwareError(RuntimeError, OSError):
    """The firmware library is missing, cannot be loaded, or does not match this module.

    It is an :class:`OSError` too, so that the scenario loader reports it as a scenario error
    (naming the file and the fix) when a scenario asks for a ``firmware.*`` controller.
    """


class Pose(ctypes.Structure):
    """``ddc_pose_t``: x [m], y [m], theta [rad]."""

    _fields_ = (("x", ctypes.c_float), ("y", ctypes.c_float), ("theta", ctypes.c_float))


class Twist(ctypes.Structure):
    """``ddc_twist_t``: v [m/s], omega [rad/s]."""

    _fields_ = (("v", ctypes.c_float), ("omega", ctypes.c_float))


class Point(ctypes.Structure):
    """``ddc_point_t``: x [m], y [m]."""

    _fields_ = (("x", ctypes.c_float), ("y", ctypes.c_float))


class OdometryConfig(ctypes.Structure):
    """``ddc_odometry_config_t``."""

    _fields_ = (
        ("metres_per_tick", ctypes.c_float),
        ("wheel_separation", ctypes.c_float),
        ("method", ctypes.c_uint8),
    )


class WheelPIConfig(ctypes.Structure):
    """``ddc_wheel_pi_config_t``."""

    _fields_ = (
        ("kp", ctypes.c_float),
        ("ki", ctypes.c_float),
        ("out_min", ctypes.c_float),
        ("out_max", ctypes.c_float),
    )


class WheelPIState(ctypes.Structure):
    """``ddc_wheel_pi_t``."""

    _fields_ = (("output", ctypes.c_float), ("last_error", ctypes.c_float))


class LimiterConfig(ctypes.Structure):
    """``ddc_limiter_config_t``."""

    _fields_ = (("max_value", ctypes.c_float), ("max_rate", ctypes.c_float))


class LimiterState(ctypes.Structure):
    """``ddc_limiter_t``."""

    _fields_ = (("value", ctypes.c_float),)


class CartesianConfigC(ctypes.Structure):
    """``ddc_cartesian_config_t``, fields in ``CartesianConfig.pack()`` order."""

    _fields_ = (
        ("k_s", ctypes.c_float),
        ("k_theta", ctypes.c_float),
        ("v_max", ctypes.c_float),
        ("omega_max", ctypes.c_float),
        ("stop_radius", ctypes.c_float),
        ("singular_radius", ctypes.c_float),
    )


class DriveConfig(ctypes.Structure):
    """``ddc_drive_config_t``."""

    _fields_ = (
        ("wheel_radius", ctypes.c_float),
        ("wheel_separation", ctypes.c_float),
        ("ticks_per_rev", ctypes.c_uint16),
        ("pi", WheelPIConfig),
    )


class DriveState(ctypes.Structure):
    """``ddc_drive_t``."""

    _fields_ = (("wheel", WheelPIState * 2),)


class PostureConfigC(ctypes.Structure):
    """``ddc_posture_config_t``, fields in ``PostureConfig.pack()`` order."""

    _fields_ = (
        ("k_s", ctypes.c_float),
        ("k_theta", ctypes.c_float),
        ("v_max", ctypes.c_float),
        ("omega_max", ctypes.c_float),
        ("stop_radius", ctypes.c_float),
        ("singular_radius", ctypes.c_float),
        ("allow_reverse", ctypes.c_uint8),
    )


class PostureState(ctypes.Structure):
    """``ddc_posture_t``: driving direction (0, +1, -1) and mode code."""

    _fields_ = (("direction", ctypes.c_int8), ("mode", ctypes.c_uint8))


class PathConfigC(ctypes.Structure):
    """``ddc_path_config_t``; ``waypoints`` points at memory the caller keeps alive."""

    _fields_ = (
        ("law", CartesianConfigC),
        ("lookahead", ctypes.c_float),
        ("waypoints", ctypes.POINTER(Point)),
        ("count", ctypes.c_uint8),
    )


class PathState(ctypes.Structure):
    """``ddc_path_t``: index of the current waypoint."""

    _fields_ = (("index", ctypes.c_uint8),)


class Reading(ctypes.Structure):
    """``ddc_reading_t``: one range reading, as a row of an observation array."""

    _fields_ = (
        ("range", ctypes.c_float),
        ("angle", ctypes.c_float),
        ("mount_x", ctypes.c_float),
        ("mount_y", ctypes.c_float),
        ("flag", ctypes.c_uint8),
    )


class AvoidLimits(ctypes.Structure):
    """``ddc_avoid_limits_t``: the five shared behaviour parameters, in ``pack()`` order."""

    _fields_ = (
        ("v_max", ctypes.c_float),
        ("omega_max", ctypes.c_float),
        ("stop_radius", ctypes.c_float),
        ("guard_distance", ctypes.c_float),
        ("guard_gain", ctypes.c_float),
    )


class SwitchingConfigC(ctypes.Structure):
    """``ddc_switching_config_t``, fields in ``SwitchingConfig.pack()`` order."""

    _fields_ = (
        ("limits", AvoidLimits),
        ("goal_law", CartesianConfigC),
        ("k_o", ctypes.c_float),
        ("k_theta_o", ctypes.c_float),
        ("d_avoid", ctypes.c_float),
        ("d_clear", ctypes.c_float),
        ("hold_band", ctypes.c_float),
    )


class SwitchingState(ctypes.Structure):
    """``ddc_switching_t``: the mode code and the held sense of the avoid turn."""

    _fields_ = (("mode", ctypes.c_uint8), ("turn", ctypes.c_int8))


class BoundaryConfigC(ctypes.Structure):
    """``ddc_boundary_config_t``; ``BoundaryFollowingConfig.pack()`` with the direction last."""

    _fields_ = (
        ("limits", AvoidLimits),
        ("goal_law", CartesianConfigC),
        ("k_o", ctypes.c_float),
        ("k_theta_o", ctypes.c_float),
        ("d_avoid", ctypes.c_float),
        ("d_follow", ctypes.c_float),
        ("k_d", ctypes.c_float),
        ("progress", ctypes.c_float),
        ("mline_tolerance", ctypes.c_float),
        ("hold_band", ctypes.c_float),
        ("direction", ctypes.c_uint8),
    )


class BoundaryState(ctypes.Structure):
    """``ddc_boundary_t``: mode, direction ``s``, Bug2's start, avoid's held turn, ``d_tau``."""

    _fields_ = (
        ("mode", ctypes.c_uint8),
        ("direction", ctypes.c_int8),
        ("has_start", ctypes.c_uint8),
        ("turn", ctypes.c_int8),
        ("d_tau", ctypes.c_float),
        ("start", Point),
    )


# struct id in ddc_avoid_common.h -> the mirror declared here
_AVOID_STRUCTS: dict[int, type[ctypes.Structure]] = {
    0: Reading,
    1: AvoidLimits,
    2: SwitchingConfigC,
    3: SwitchingState,
    4: BoundaryConfigC,
    5: BoundaryState,
}

# struct id in ddc_abi.h -> the mirror declared here
_STRUCTS: dict[int, type[ctypes.Structure]] = {
    0: Pose,
    1: Twist,
    2: Point,
    3: OdometryConfig,
    4: WheelPIConfig,
    5: WheelPIState,
    6: LimiterConfig,
    7: LimiterState,
    8: CartesianConfigC,
    9: DriveConfig,
    10: DriveState,
    11: PostureConfigC,
    12: PostureState,
    13: PathConfigC,
    14: PathState,
}

_P = ctypes.POINTER
_F = ctypes.c_float
_SIGNATURES: dict[str, tuple[object, list[object]]] = {
    "ddc_abi_version": (ctypes.c_uint16, []),
    "ddc_abi_struct_size": (ctypes.c_uint16, [ctypes.c_uint8]),
    "ddc_wrap_to_pi": (_F, [_F]),
    "ddc_angle_diff": (_F, [_F, _F]),
    "ddc_sinc": (_F, [_F]),
    "ddc_arc_increment": (None, [_F, _F, _F, _P(_F), _P(_F)]),
    "ddc_odometry_step": (None, [_P(OdometryConfig), _P(Pose), _F, _F]),
    "ddc_cartesian_step": (ctypes.c_uint8, [_P(CartesianConfigC), _P(Pose), _P(Point), _P(Twist)]),
    "ddc_wheel_pi_reset": (None, [_P(WheelPIState)]),
    "ddc_wheel_pi_step": (_F, [_P(WheelPIConfig), _P(WheelPIState), _F, _F]),
    "ddc_wheel_ticks_per_sample": (_F, [_F, ctypes.c_uint16, _F]),
    "ddc_limiter_reset": (None, [_P(LimiterState), _F]),
    "ddc_limiter_step": (_F, [_P(LimiterConfig), _P(LimiterState), _F, _F]),
    "ddc_twist_to_wheels": (None, [_P(Twist), _F, _F, _P(_F)]),
    "ddc_posture_reset": (None, [_P(PostureState)]),
    "ddc_posture_step": (
        ctypes.c_uint8,
        [_P(PostureConfigC), _P(PostureState), _P(Pose), _P(Pose), ctypes.c_uint8, _P(Twist)],
    ),
    "ddc_path_reset": (None, [_P(PathState)]),
    "ddc_path_step": (ctypes.c_uint8, [_P(PathConfigC), _P(PathState), _P(Pose), _P(Twist)]),
    "ddc_avoid_struct_size": (ctypes.c_uint16, [ctypes.c_uint8]),
    "ddc_switching_reset": (None, [_P(SwitchingState)]),
    "ddc_switching_step": (
        ctypes.c_uint8,
        [
            _P(SwitchingConfigC),
            _P(SwitchingState),
            _P(Pose),
            _P(Point),
            _P(Reading),
            ctypes.c_uint8,
            _P(Twist),
        ],
    ),
    "ddc_boundary_reset": (None, [_P(BoundaryState)]),
    "ddc_boundary_step": (
        ctypes.c_uint8,
        [
            _P(BoundaryConfigC),
            _P(BoundaryState),
            _P(Pose),
            _P(Point),
            _P(Reading),
            ctypes.c_uint8,
            _P(Twist),
        ],
    ),
    "ddc_drive_reset": (None, [_P(DriveState)]),
    "ddc_drive_step": (None, [_P(DriveConfig), _P(DriveState), _P(Twist), _P(_F), _F, _P(_F)]),
}


def default_library_path() -> Path:
    """Return ``firmware/build/libddc.so`` of the source tree this module lives in."""
    return Path(__file__).resolve().parents[3] / "firmware" / "build" / "libddc.so"


def library_path() -> Path:
    """Return the library's path: ``$DIFFDRIVE_LIBDDC`` if set, else the build folder's."""
    env = os.environ.get(ENV_VAR)
    return Path(env) if env else default_library_path()


def load(path: str | os.PathLike[str] | None = None) -> ctypes.CDLL:
    """Load and check the firmware library (cached per path).

    Parameters
    ----------
    path : path-like, optional
        The shared library; default :func:`library_path`.

    Returns
    -------
    ctypes.CDLL
        The library with argument and result types declared.

    Raises
    ------
    FirmwareError
        If the file is missing, cannot be loaded, lacks a function, or its interface
        version or struct sizes differ from this module's; the message names the fix.
    """
    return _load(str(Path(path) if path is not None else library_path()))


@functools.lru_cache(maxsize=8)
def _load(path: str) -> ctypes.CDLL:
    where = f"{path}" + (f" (from ${ENV_VAR})" if os.environ.get(ENV_VAR) else "")
    if not Path(path).is_file():
        raise FirmwareError(f"firmware library not found at {where}: {_BUILD_HINT}")
    try:
        lib = ctypes.CDLL(path)
    except OSError as exc:
        raise FirmwareError(f"cannot load firmware library {where}: {exc}; {_BUILD_HINT}") from exc
    for name, (restype, argtypes) in _SIGNATURES.items():
        try:
            fn = getattr(lib, name)
        except AttributeError:
            raise FirmwareError(
                f"{where} is not the diffdrive firmware library (no {name}); {_BUILD_HINT}"
            ) from None
        fn.restype = restype
        fn.argtypes = argtypes
    version = lib.ddc_abi_version()
    if version != ABI_VERSION:
        raise FirmwareError(
            f"{where} has interface version {version}, this module expects {ABI_VERSION}: "
            f"rebuild it (`make -C firmware clean shared`)"
        )
    for sid, struct in _STRUCTS.items():
        size = lib.ddc_abi_struct_size(sid)
        if size != ctypes.sizeof(struct):
            raise FirmwareError(
                f"{where}: struct {struct.__name__} is {size} bytes in C but "
                f"{ctypes.sizeof(struct)} here; rebuild it (`make -C firmware clean shared`)"
            )
    for sid, struct in _AVOID_STRUCTS.items():
        size = lib.ddc_avoid_struct_size(sid)
        if size != ctypes.sizeof(struct):
            raise FirmwareError(
                f"{where}: struct {struct.__name__} is {size} bytes in C but "
                f"{ctypes.sizeof(struct)} here; rebuild it (`make -C firmware clean shared`)"
            )
    return lib


def c_wrap_to_pi(angle: float) -> float:
    """C ``ddc_wrap_to_pi``: ``angle`` [rad] wrapped to (-pi, pi]."""
    return float(load().ddc_wrap_to_pi(angle))


def c_arc_increment(theta: float, ds: float, dtheta: float) -> tuple[float, float]:
    """C ``ddc_arc_increment``: ``(dx, dy)`` of an arc, as ``kinematics.arc_increment``."""
    dx, dy = _F(), _F()
    load().ddc_arc_increment(theta, ds, dtheta, ctypes.byref(dx), ctypes.byref(dy))
    return dx.value, dy.value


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
    cfg = OdometryConfig(metres_per_tick, wheel_separation, 0 if method == 0 else 1)
    pose = Pose(x, y, theta)
    load().ddc_odometry_step(ctypes.byref(cfg), ctypes.byref(pose), ticks_left, ticks_right)
    return pose.x, pose.y, pose.theta


def c_cartesian_command(
    params: Sequence[float], x: float, y: float, theta: float, gx: float, gy: float
) -> tuple[float, float]:
    """C ``ddc_cartesian_step`` with the signature of ``cartesian.cartesian_command``.

    ``params`` is ``CartesianConfig(...).pack()``.
    """
    cfg = CartesianConfigC(*_cartesian_floats(params))
    cmd = Twist()
    load().ddc_cartesian_step(
        ctypes.byref(cfg),
        ctypes.byref(Pose(x, y, theta)),
        ctypes.byref(Point(gx, gy)),
        ctypes.byref(cmd),
    )
    return cmd.v, cmd.omega


def c_twist_to_wheels(
    v: float, omega: float, wheel_radius: float, wheel_separation: float
) -> tuple[float, float]:
    """C ``ddc_twist_to_wheels``: wheel speeds ``(left, right)`` [rad/s] (eq 4.5)."""
    out = (_F * 2)()
    load().ddc_twist_to_wheels(ctypes.byref(Twist(v, omega)), wheel_radius, wheel_separation, out)
    return out[0], out[1]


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
    if len(params) != 7:
        raise ValueError(f"params must be PostureConfig.pack() (7 values), got {len(params)}")
    p = [float(v) for v in params]
    cfg = PostureConfigC(*p[:6], 1 if p[6] != 0.0 else 0)
    state = PostureState(int(direction), 0)
    cmd = Twist()
    mode = load().ddc_posture_step(
        ctypes.byref(cfg),
        ctypes.byref(state),
        ctypes.byref(Pose(x, y, theta)),
        ctypes.byref(Pose(goal[0], goal[1], goal[2])),
        1 if goal[3] != 0.0 else 0,
        ctypes.byref(cmd),
    )
    return cmd.v, cmd.omega, int(state.direction), int(mode)


def c_path_command(
    params: Sequence[float], index: int, x: float, y: float, theta: float
) -> tuple[float, float, int]:
    """C ``ddc_path_step`` for ``PathConfig(...).pack()``; returns ``(v, omega, index)``."""
    p = [float(v) for v in params]
    n = int(p[7])
    if n < 1 or len(p) != 8 + 2 * n or n > 255:
        raise ValueError("params must be PathConfig.pack() with 1 to 255 waypoints")
    points = (Point * n)(*(Point(p[8 + 2 * i], p[9 + 2 * i]) for i in range(n)))
    cfg = PathConfigC(CartesianConfigC(*p[:6]), p[6], points, n)
    state = PathState(int(index))
    cmd = Twist()
    out = load().ddc_path_step(
        ctypes.byref(cfg), ctypes.byref(state), ctypes.byref(Pose(x, y, theta)), ctypes.byref(cmd)
    )
    return cmd.v, cmd.omega, int(out)


class WheelPIC:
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
        self._lib = load()
        self.config = WheelPIConfig(kp, ki, out_min, out_max)
        self.state = WheelPIState()
        self.reset()

    def reset(self) -> None:
        """Zero the output and the error memory; gains are kept."""
        self._lib.ddc_wheel_pi_reset(ctypes.byref(self.state))

    def step(self, target_ticks: float, measured_ticks: float) -> float:
        """One sample: return the new output [PWM counts]."""
        return float(
            self._lib.ddc_wheel_pi_step(
                ctypes.byref(self.config), ctypes.byref(self.state), target_ticks, measured_ticks
            )
        )


class LimiterC:
    """The C speed and acceleration limiter (``ddc_limiter_step``) for one channel.

    Parameters
    ----------
    max_value : float
        ``|output|`` limit, > 0 (``inf`` for none).
    max_rate : float
        ``|d output / dt|`` limit per second, > 0 (``inf`` for none).
    """

    def __init__(self, max_value: float = math.inf, max_rate: float = math.inf) -> None:
        self._lib = load()
        self.config = LimiterConfig(max_value, max_rate)
        self.state = LimiterState()
        self.reset()

    def reset(self, value: float = 0.0) -> None:
        """Restart from ``value``."""
        self._lib.ddc_limiter_reset(ctypes.byref(self.state), value)

    def step(self, target: float, dt: float) -> float:
        """One step of ``dt`` [s] towards ``target``; return the limited output."""
        return float(
            self._lib.ddc_limiter_step(
                ctypes.byref(self.config), ctypes.byref(self.state), target, dt
            )
        )


def _floats(params: Iterable[float], count: int, what: str) -> list[float]:
    p = [float(v) for v in params]
    if len(p) != count:
        raise ValueError(f"params must be {what}.pack() ({count} values), got {len(p)}")
    return p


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


class CartesianC:
    """The C cartesian law (``ddc_cartesian_step``) with its configuration held in C form.

    The law has no state; the object keeps the C structs so that a call in the simulator's
    loop allocates nothing on the C side.

    Parameters
    ----------
    params : sequence of float
        ``CartesianConfig(...).pack()`` (the six numbers, optionally the wrap switch on).
    """

    def __init__(self, params: Iterable[float]) -> None:
        self._lib = load()
        self.config = CartesianConfigC(*_cartesian_floats(params))
        self._pose, self._goal, self._cmd = Pose(), Point(), Twist()

    def reset(self) -> None:
        """Nothing to clear: the cartesian law is memoryless."""

    def step(self, x: float, y: float, theta: float, gx: float, gy: float) -> tuple[float, float]:
        """Return ``(v [m/s], omega [rad/s])`` for pose ``(x, y, theta)`` and goal ``(gx, gy)``."""
        self._pose.x, self._pose.y, self._pose.theta = x, y, theta
        self._goal.x, self._goal.y = gx, gy
        self._lib.ddc_cartesian_step(
            ctypes.byref(self.config),
            ctypes.byref(self._pose),
            ctypes.byref(self._goal),
            ctypes.byref(self._cmd),
        )
        return self._cmd.v, self._cmd.omega


class PostureC:
    """The C running-reference posture law (``ddc_posture_step``) with its own state.

    Parameters
    ----------
    params : sequence of float
        ``PostureConfig(...).pack()`` (7 values; the last is ``allow_reverse``).
    """

    def __init__(self, params: Iterable[float]) -> None:
        p = _floats(params, 7, "PostureConfig")
        self._lib = load()
        self.config = PostureConfigC(*p[:6], 1 if p[6] != 0.0 else 0)
        self.state = PostureState()
        self._pose, self._goal, self._cmd = Pose(), Pose(), Twist()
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
        self._lib.ddc_posture_reset(ctypes.byref(self.state))

    def step(self, x: float, y: float, theta: float, goal: Sequence[float]) -> tuple[float, float]:
        """Return ``(v, omega)`` for the pose and a goal packed as ``[x, y, theta, has_theta]``."""
        self._pose.x, self._pose.y, self._pose.theta = x, y, theta
        self._goal.x, self._goal.y, self._goal.theta = goal[0], goal[1], goal[2]
        self._lib.ddc_posture_step(
            ctypes.byref(self.config),
            ctypes.byref(self.state),
            ctypes.byref(self._pose),
            ctypes.byref(self._goal),
            1 if goal[3] != 0.0 else 0,
            ctypes.byref(self._cmd),
        )
        return self._cmd.v, self._cmd.omega


class PathC:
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
        self._lib = load()
        # the C config points into this array: it lives as long as the object
        self._points = (Point * n)(*(Point(p[8 + 2 * i], p[9 + 2 * i]) for i in range(n)))
        self.config = PathConfigC(CartesianConfigC(*p[:6]), p[6], self._points, n)
        self.state = PathState()
        self._pose, self._cmd = Pose(), Twist()
        self.reset()

    @property
    def index(self) -> int:
        """Index of the waypoint now driven to."""
        return int(self.state.index)

    def reset(self) -> None:
        """Start again from the first waypoint."""
        self._lib.ddc_path_reset(ctypes.byref(self.state))

    def step(self, x: float, y: float, theta: float) -> tuple[float, float]:
        """Return ``(v, omega)`` towards the current waypoint, advancing it when within reach."""
        self._pose.x, self._pose.y, self._pose.theta = x, y, theta
        self._lib.ddc_path_step(
            ctypes.byref(self.config),
            ctypes.byref(self.state),
            ctypes.byref(self._pose),
            ctypes.byref(self._cmd),
        )
        return self._cmd.v, self._cmd.omega


class _BehaviourC:
    """What the C behaviours share: the readings buffer, reset and step.

    A subclass sets ``config`` and ``state`` (ctypes structures) and names its C functions
    in ``_c_reset`` and ``_c_step``.
    """

    _c_reset = ""
    _c_step = ""
    config: Any
    state: Any

    def __init__(self) -> None:
        from ..observation import MAX_READINGS

        self._lib = load()
        self._readings = (Reading * MAX_READINGS)()
        self._pose, self._goal, self._cmd = Pose(), Point(), Twist()

    @property
    def mode(self) -> int:
        """Mode code (the Python behaviour's mode names index it)."""
        return int(self.state.mode)

    def reset(self) -> None:
        """Back to the behaviour's first mode, with everything it remembered forgotten."""
        getattr(self._lib, self._c_reset)(ctypes.byref(self.state))

    def step(
        self, x: float, y: float, theta: float, gx: float, gy: float, obs: Any = None
    ) -> tuple[float, float]:
        """Return ``(v, omega)`` for the pose, the goal and an observation array (or none)."""
        n = self._fill(x, y, theta, gx, gy, obs)
        getattr(self._lib, self._c_step)(
            ctypes.byref(self.config),
            ctypes.byref(self.state),
            ctypes.byref(self._pose),
            ctypes.byref(self._goal),
            self._readings,
            n,
            ctypes.byref(self._cmd),
        )
        return self._cmd.v, self._cmd.omega

    def _fill(self, x: float, y: float, theta: float, gx: float, gy: float, obs: Any) -> int:
        """Copy pose, goal and the readings of ``obs`` (or none) into the C buffers."""
        from ..observation import MAX_READINGS, READING_FIELDS, READINGS_SIZE

        self._pose.x, self._pose.y, self._pose.theta = x, y, theta
        self._goal.x, self._goal.y = gx, gy
        if obs is None:
            return 0
        o = np.asarray(obs, dtype=float)
        if o.ndim != 1 or o.shape[0] < 1 + READING_FIELDS * int(o[0] if o.size else 0):
            raise ValueError(
                f"obs must be a readings block (count, then {READING_FIELDS} floats a reading)"
            )
        if o.shape[0] > READINGS_SIZE:
            raise ValueError(f"obs must be a readings block of at most {READINGS_SIZE} floats")
        n = int(o[0])
        if not 0 <= n <= MAX_READINGS:
            raise ValueError(f"obs holds {n} readings, at most {MAX_READINGS} fit")
        for i in range(n):
            r = self._readings[i]
            rng, ang, mx, my, flag = o[1 + READING_FIELDS * i : 1 + READING_FIELDS * (i + 1)]
            r.range, r.angle, r.mount_x, r.mount_y, r.flag = rng, ang, mx, my, int(flag)
        return n


class SwitchingC(_BehaviourC):
    """The C switching behaviour (``ddc_switching_step``) with its state.

    Parameters
    ----------
    params : sequence of float
        ``SwitchingConfig(...).pack()`` (16 values).
    """

    _c_reset = "ddc_switching_reset"
    _c_step = "ddc_switching_step"

    def __init__(self, params: Iterable[float]) -> None:
        p = _floats(params, 16, "SwitchingConfig")
        super().__init__()
        self.config = SwitchingConfigC(AvoidLimits(*p[:5]), CartesianConfigC(*p[5:11]), *p[11:])
        self.state = SwitchingState()
        self.reset()


class BoundaryC(_BehaviourC):
    """The C boundary-following (and Bug2) behaviour (``ddc_boundary_step``) with its state.

    Parameters
    ----------
    params : sequence of float
        ``BoundaryFollowingConfig(...).pack()`` or ``Bug2Config(...).pack()`` (20 values).
    """

    _c_reset = "ddc_boundary_reset"
    _c_step = "ddc_boundary_step"

    def __init__(self, params: Iterable[float]) -> None:
        p = _floats(params, 20, "BoundaryFollowingConfig")
        super().__init__()
        k_o, k_theta_o, d_avoid, d_follow, k_d, direction, progress, mline, hold_band = p[11:]
        self.config = BoundaryConfigC(
            AvoidLimits(*p[:5]),
            CartesianConfigC(*p[5:11]),
            k_o,
            k_theta_o,
            d_avoid,
            d_follow,
            k_d,
            progress,
            mline,
            hold_band,
            int(direction),
        )
        self.state = BoundaryState()
        self.reset()

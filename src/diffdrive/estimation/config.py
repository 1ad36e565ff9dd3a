"""Filter configurations and their packing into the compiled layout of :mod:`.filters`.

A scenario names one estimator (``estimator: {type: ekf, ...}`` or ``{type: particle, ...}``),
the beacons and the beacon sensor; :func:`pack_estimator` turns them, with the robot's
nominal wheel radius, separation and encoder resolution, into the filter's parameter vector.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..params import ParameterError, check_nonnegative, did_you_mean
from ..robot import Robot
from . import filters as F
from .beacons import BeaconMap, BeaconSensor

__all__ = [
    "EKF",
    "ESTIMATORS",
    "Estimation",
    "Estimator",
    "ParticleFilter",
    "estimator_from_spec",
    "pack_estimator",
]

#: A count is the difference of two positions each rounded down to a tick: 2 x 1/12 ticks^2.
DEFAULT_TICK_STD = 1.0 / math.sqrt(6.0)


def _pose3(value: Any, name: str) -> tuple[float, float, float] | None:
    if value is None:
        return None
    try:
        out = tuple(float(v) for v in value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be [x, y, theta], got {value!r}") from None
    if len(out) != 3 or not all(math.isfinite(v) for v in out):
        raise ParameterError(f"{name} must be three finite numbers [x, y, theta], got {value!r}")
    return (out[0], out[1], out[2])


@dataclass(frozen=True)
class _Common:
    initial_pose: tuple[float, float, float] | None = None
    initial_std: tuple[float, float, float] = (0.01, 0.01, 0.02)
    tick_std: float = DEFAULT_TICK_STD
    slip: float = 0.0
    wheel_std: float = 0.01

    def _check(self) -> None:
        object.__setattr__(self, "initial_pose", _pose3(self.initial_pose, "initial_pose"))
        std = _pose3(self.initial_std, "initial_std")
        assert std is not None
        if not all(s > 0 for s in std):
            raise ParameterError(f"initial_std must be three numbers > 0, got {std!r}")
        object.__setattr__(self, "initial_std", std)
        check_nonnegative(self, "tick_std", "slip", "wheel_std")
        if not self.slip < 1.0:
            raise ParameterError(f"slip must be a fraction in [0, 1), got {self.slip}")


@dataclass(frozen=True)
class EKF(_Common):
    """Extended Kalman filter on wheel-tick odometry and beacon readings.

    Attributes
    ----------
    initial_pose : (float, float, float) or None
        Prior mean ``[x, y, theta]`` [m, m, rad]; ``None``: the scenario's start.
    initial_std : (float, float, float)
        Prior standard deviations [m, m, rad], each > 0.
    tick_std : float
        Standard deviation of one sample's count [ticks], >= 0 (default ``1/sqrt(6)``: the
        rounding of the count's two end positions).
    slip : float
        Expected mean wheel slip, a fraction in [0, 1): the arcs are scaled by ``1 - slip``.
    wheel_std : float
        Relative standard deviation of each wheel's arc per sample, >= 0 (spread of slip and
        what the model leaves out). Too small and the filter trusts drifting odometry; too
        large and it follows the beacon noise.
    gate : float
        Readings with squared Mahalanobis distance above it are rejected (``inf``: none).
    """

    gate: float = math.inf

    def __post_init__(self) -> None:
        self._check()
        if not (isinstance(self.gate, int | float) and self.gate > 0):
            raise ParameterError(f"gate must be a number > 0 (inf: no gate), got {self.gate!r}")


@dataclass(frozen=True)
class ParticleFilter(_Common):
    """Particle filter (Monte Carlo localisation) on wheel ticks and beacon readings.

    Attributes
    ----------
    initial_pose : (float, float, float) or None
        Prior mean ``[x, y, theta]`` [m, m, rad]; ``None``: the scenario's start.
    initial_std : (float, float, float)
        Prior standard deviations [m, m, rad], each > 0 (particles drawn around the mean).
    tick_std : float
        Standard deviation of one sample's count [ticks], >= 0 (as for the EKF).
    slip : float
        Expected mean wheel slip, a fraction in [0, 1): the arcs are scaled by ``1 - slip``.
    wheel_std : float
        Relative standard deviation of each wheel's sampled arc per sample (default 0.05:
        particles need more spread than the EKF's covariance).
    particles : int
        Number of particles, 10 .. 100000.
    global_init : bool
        Start spread uniformly over ``bounds`` (the robot does not know where it is).
    bounds : (float, float, float, float) or None
        ``[x_min, x_max, y_min, y_max]`` [m] of the world the particles may be drawn in;
        ``None``: the beacons' bounding box grown by 1 m.
    augmented : bool
        Inject random particles when the measurement likelihood drops (recovers from
        kidnapping).
    alpha_slow, alpha_fast : float
        Rates of the long- and short-term likelihood averages, 0 < slow < fast <= 1.
    """

    wheel_std: float = 0.05
    particles: int = 1000
    global_init: bool = False
    bounds: tuple[float, float, float, float] | None = None
    augmented: bool = True
    alpha_slow: float = 0.01
    alpha_fast: float = 0.2

    def __post_init__(self) -> None:
        self._check()
        if (
            isinstance(self.particles, bool)
            or not isinstance(self.particles, int)
            or not 10 <= self.particles <= 100_000
        ):
            raise ParameterError(
                f"particles must be an integer in 10 .. 100000, got {self.particles!r}"
            )
        for name in ("global_init", "augmented"):
            if not isinstance(getattr(self, name), bool):
                raise ParameterError(f"{name} must be true or false, got {getattr(self, name)!r}")
        if not 0.0 < self.alpha_slow < self.alpha_fast <= 1.0:
            raise ParameterError(
                f"need 0 < alpha_slow < alpha_fast <= 1, got {self.alpha_slow}, {self.alpha_fast}"
            )
        if self.bounds is not None:
            try:
                b = tuple(float(v) for v in self.bounds)
            except (TypeError, ValueError):
                raise ParameterError("bounds must be [x_min, x_max, y_min, y_max]") from None
            if len(b) != 4 or not (b[0] < b[1] and b[2] < b[3]) or not all(map(math.isfinite, b)):
                raise ParameterError(
                    "bounds must be finite [x_min, x_max, y_min, y_max] with min < max, "
                    f"got {self.bounds!r}"
                )
            object.__setattr__(self, "bounds", b)


Estimator = EKF | ParticleFilter
#: Estimator type names in scenarios.
ESTIMATORS: dict[str, type[EKF] | type[ParticleFilter]] = {"ekf": EKF, "particle": ParticleFilter}


def estimator_from_spec(raw: Any) -> Estimator:
    """Build an estimator from a scenario mapping ``{type: ekf | particle, ...}``."""
    if not isinstance(raw, Mapping) or "type" not in raw:
        raise ParameterError(f"estimator must be a mapping with a type ({sorted(ESTIMATORS)})")
    kind = raw["type"]
    if kind not in ESTIMATORS:
        raise ParameterError(
            f"unknown estimator type {kind!r}" + did_you_mean(str(kind), list(ESTIMATORS))
        )
    cls = ESTIMATORS[kind]
    names = [f.name for f in fields(cls)]
    args: dict[str, Any] = {}
    for key, value in raw.items():
        if key == "type":
            continue
        if key not in names:
            raise ParameterError(
                f"unknown key {key!r} for type {kind}" + did_you_mean(str(key), names)
            )
        if isinstance(value, list):
            value = tuple(value)
        args[key] = value
    try:
        return cls(**args)
    except TypeError as exc:
        raise ParameterError(f"type {kind}: {exc}") from None


def pack_estimator(
    est: Estimator,
    beacons: BeaconMap,
    sensor: BeaconSensor,
    robot: Robot,
    start: Sequence[float],
) -> NDArray[np.float64]:
    """The filter's parameter vector (layout ``filters.E_*``)."""
    if not isinstance(est, EKF | ParticleFilter):
        raise ParameterError(
            f"estimator must be an EKF or ParticleFilter, got {type(est).__name__}"
        )
    if not isinstance(beacons, BeaconMap) or not isinstance(sensor, BeaconSensor):
        raise ParameterError("pack_estimator needs a BeaconMap and a BeaconSensor")
    p = np.zeros(F.PARAM_SIZE)
    p[F.E_KIND] = F.EST_PF if isinstance(est, ParticleFilter) else F.EST_EKF
    p[F.E_MPT] = 2.0 * math.pi * robot.wheel_radius / robot.ticks_per_rev
    p[F.E_SEP] = robot.wheel_separation
    p[F.E_TICK_VAR] = est.tick_std**2
    p[F.E_SLIP] = est.slip
    p[F.E_WHEEL_STD] = est.wheel_std
    p[F.E_GATE] = est.gate if isinstance(est, EKF) else math.inf
    init = est.initial_pose if est.initial_pose is not None else tuple(start)
    p[F.E_INIT : F.E_INIT + 3] = init
    p[F.E_INIT + 3 : F.E_INIT + 6] = est.initial_std
    p[F.E_SENSOR : F.E_SENSOR + len(sensor.pack())] = sensor.pack()
    b = beacons.array
    p[F.E_NB] = len(b)
    p[F.E_BEACONS : F.E_BEACONS + 2 * len(b)] = b.ravel()
    if isinstance(est, ParticleFilter):
        p[F.E_NPART] = est.particles
        p[F.E_AUGMENTED] = 1.0 if est.augmented else 0.0
        p[F.E_ASLOW] = est.alpha_slow
        p[F.E_AFAST] = est.alpha_fast
        p[F.E_GLOBAL] = 1.0 if est.global_init else 0.0
        if est.bounds is None:
            lo, hi = b.min(axis=0) - 1.0, b.max(axis=0) + 1.0
            bounds = (lo[0], hi[0], lo[1], hi[1])
        else:
            bounds = est.bounds
        p[F.E_BOUNDS : F.E_BOUNDS + 4] = bounds
    return p


@dataclass(frozen=True)
class Estimation:
    """What a scenario localises with: a filter, the beacons and the sensor that sees them.

    Attributes
    ----------
    estimator : EKF or ParticleFilter
        The filter, stepped at every control sample.
    beacons : BeaconMap
        The landmarks (``beacons:`` in a scenario).
    sensor : BeaconSensor
        The beacon sensor (``beacon_sensor:``; default range-bearing, 2 cm and 0.02 rad).
    """

    estimator: Estimator
    beacons: BeaconMap
    sensor: BeaconSensor = field(default_factory=BeaconSensor)

    def __post_init__(self) -> None:
        if not isinstance(self.estimator, EKF | ParticleFilter):
            raise ParameterError("estimator must be an EKF or a ParticleFilter")
        if not isinstance(self.beacons, BeaconMap):
            raise ParameterError("beacons must be a BeaconMap (the estimator needs beacons)")
        if not isinstance(self.sensor, BeaconSensor):
            raise ParameterError("beacon_sensor must be a BeaconSensor")

    def pack(self, robot: Robot, start: Sequence[float]) -> NDArray[np.float64]:
        """The filter's parameter vector (layout ``filters.E_*``)."""
        return pack_estimator(self.estimator, self.beacons, self.sensor, robot, start)

    @property
    def state_size(self) -> int:
        """Floats of filter state."""
        if isinstance(self.estimator, ParticleFilter):
            return F.state_size(F.EST_PF, self.estimator.particles)
        return F.state_size(F.EST_EKF)

    @classmethod
    def from_spec(cls, beacons: Any, sensor: Any, estimator: Any) -> Estimation:
        """Build from a scenario's ``beacons:``, ``beacon_sensor:`` and ``estimator:``."""
        if estimator is None:
            raise ParameterError("estimator: missing; beacons are used by an estimator")
        if beacons is None:
            raise ParameterError("beacons: missing; the estimator needs beacons")
        bm = BeaconMap.from_spec(beacons)
        if sensor is None:
            bs = BeaconSensor()
        elif isinstance(sensor, Mapping):
            bs = BeaconSensor.from_mapping(sensor)
        else:
            raise ParameterError(f"beacon_sensor must be a mapping, got {sensor!r}")
        return cls(estimator_from_spec(estimator), bm, bs)

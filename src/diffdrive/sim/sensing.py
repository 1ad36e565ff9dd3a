"""Range sensing inside the compiled loop: sensors packed as rows, readings into ``obs``.

Each sensor (a ring is flattened into its members) is one row of ``SENSOR_FIELDS`` floats:
``type`` (0 ideal nearest point, 1 Sharp GP2Y0A02 IR, 2 ultrasonic), the mount
``x, y, theta`` on the robot, ``min_range``, ``max_range``, ``noise_std`` (volts for the IR,
metres for the ultrasonic), the beam's ``half_angle`` and number of ``rays``, ``dropout``
probability, the ADC's ``vref`` and ``bits``. The readings are taken from the *true* pose
(the world is real); the controller turns them into obstacle points with its own estimate.
Noise comes from the run's counter-based generator: reading ``i`` of the sample whose
counter is ``c`` draws at ``c + 4 i`` and ``c + 4 i + 1`` (its noise) and ``c + 4 i + 2``
(dropout) for ``i < 32``, the block of 128 the loop gives each step; readings from 32 on
draw at ``c * 2^20 + 4 (i - 32)`` onwards instead, above every other counter of a run (see
:data:`WIDE_COUNTER_SHIFT`), so a sample with any number of readings never reuses a number.

Any number of sensors works (up to :data:`MAX_SENSOR_ROWS`); the observation array is
sized for them (:func:`diffdrive.observation.block_size`). The functions compile without
reference counting (``NO_ALLOC``, :mod:`diffdrive._jit`), and a beam's rays share one
"inside an obstacle?" test of their common origin.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .._jit import NO_ALLOC
from ..observation import (
    FLAG_NONE,
    FLAG_TOO_CLOSE,
    FLAG_VALID,
    N_READINGS_AT,
    READING_FIELDS,
    READINGS_AT,
)
from ..params import ParameterError
from ..sensors import Nearest, Ring, SharpGP2Y0A02, Ultrasonic
from ..sensors.sharp import (
    SHARP_MAX_RANGE,
    SHARP_MAX_RANGE_VOLTAGE,
    SHARP_MIN_RANGE,
    adc_count_kernel,
    sharp_adc_to_distance_kernel,
    sharp_voltage_kernel,
)
from ..world.queries import inside_kernel, ray_walk_kernel, world_distance_kernel
from ..world.world import WorldArrays
from .noise import uniform

__all__ = [
    "MAX_SENSOR_ROWS",
    "SENSOR_FIELDS",
    "beam_far",
    "beam_noise",
    "beam_reading",
    "beam_reading_with",
    "pack_sensors",
    "sense_all",
]

SENSOR_FIELDS = 12
T_NEAREST, T_SHARP, T_ULTRASONIC = 0, 1, 2
#: Readings that draw their noise in the sample's own block of counters (4 each of 128).
NARROW_READINGS = 32
#: Readings from ``NARROW_READINGS`` on draw at ``counter << WIDE_COUNTER_SHIFT`` onwards: with
#: the loop's counters (< 2^41 for 2^33 steps) that is >= 2^60, apart from every other use,
#: and leaves 2^20 numbers per sample, 4 per reading.
WIDE_COUNTER_SHIFT = 20
#: Most sensor rows (rings count each member) a table may have: 4 numbers each must fit the
#: sample's wide block.
MAX_SENSOR_ROWS = NARROW_READINGS + (1 << (WIDE_COUNTER_SHIFT - 2))


def _row(kind: int, mount: Sequence[float], **f: float) -> list[float]:
    return [
        float(kind),
        float(mount[0]),
        float(mount[1]),
        float(mount[2]),
        f.get("min_range", 0.0),
        f.get("max_range", math.inf),
        f.get("noise_std", 0.0),
        f.get("half_angle", 0.0),
        f.get("rays", 1.0),
        f.get("dropout", 0.0),
        f.get("vref", 5.0),
        f.get("bits", 10.0),
    ]


def _rows(sensor: Any, mount: Sequence[float] | None = None) -> list[list[float]]:
    if isinstance(sensor, Ring):
        out: list[list[float]] = []
        for member, m in zip(sensor.sensors(), sensor.mounts(), strict=True):
            out += _rows(member, tuple(m))
        return out
    m = sensor.mount if mount is None else mount
    if isinstance(sensor, Nearest):
        return [_row(T_NEAREST, m, max_range=sensor.max_range)]
    if isinstance(sensor, SharpGP2Y0A02):
        return [
            _row(
                T_SHARP,
                m,
                min_range=SHARP_MIN_RANGE,
                max_range=SHARP_MAX_RANGE,
                noise_std=sensor.noise_std,
                half_angle=sensor.beam_half_angle,
                rays=float(sensor.rays),
                vref=sensor.vref,
                bits=float(sensor.adc_bits),
            )
        ]
    if isinstance(sensor, Ultrasonic):
        return [
            _row(
                T_ULTRASONIC,
                m,
                min_range=sensor.min_range,
                max_range=sensor.max_range,
                noise_std=sensor.noise_std,
                half_angle=sensor.cone_half_angle,
                rays=float(sensor.rays),
                dropout=sensor.dropout,
            )
        ]
    raise ParameterError(f"unsupported sensor {sensor!r}")


def pack_sensors(sensors: Sequence[Any]) -> NDArray[np.float64]:
    """Rows of the compiled sensor table for a list of sensor configs (rings flattened).

    Any number of sensors up to :data:`MAX_SENSOR_ROWS` (a ring counts each member).
    """
    count = sum(s.count if isinstance(s, Ring) else 1 for s in sensors)
    if count > MAX_SENSOR_ROWS:
        raise ParameterError(
            f"at most {MAX_SENSOR_ROWS:,} sensors (rings count each member), got {count:,}"
        )
    rows: list[list[float]] = []
    for s in sensors:
        rows += _rows(s)
    return np.array(rows, dtype=float).reshape(-1, SENSOR_FIELDS)


@njit(cache=True, inline="always", **NO_ALLOC)
def _gauss(u1: float, u2: float) -> float:  # pragma: no cover - compiled
    return math.sqrt(-2.0 * math.log(1.0 - u1)) * math.cos(2.0 * math.pi * u2)


@njit(cache=True, inline="always", **NO_ALLOC)
def _min_ray(
    w: WorldArrays, ox: float, oy: float, heading: float, half: float, rays: int, far: float
) -> float:  # pragma: no cover - compiled
    if inside_kernel(w, ox, oy):  # once for every ray of the beam: they share the origin
        return 0.0
    best = math.inf
    for j in range(rays):
        off = 0.0 if rays == 1 else -half + 2.0 * half * j / (rays - 1)
        d = ray_walk_kernel(w, ox, oy, heading + off, far)
        if d < best:
            best = d
    return best


@njit(cache=True, inline="always", **NO_ALLOC)
def _noise_counter(counter: int, i: int) -> int:  # pragma: no cover - compiled
    if i < NARROW_READINGS:
        return counter + 4 * i
    return (counter << WIDE_COUNTER_SHIFT) + 4 * (i - NARROW_READINGS)


@njit(cache=True, inline="always", **NO_ALLOC)
def beam_noise(
    sensors: NDArray[np.float64], i: int, key: np.uint64, counter: int
) -> float:  # pragma: no cover - compiled
    """The noise of beam sensor row ``i``'s reading in the sample whose counter is ``counter``.

    Volts for the IR, metres for the ultrasonic. A noiseless sensor skips the draws: its
    standard deviation times a finite sample is +-0, which adds nothing to a distance or a
    voltage >= 0.
    """
    std = sensors[i, 6]
    if std == 0.0:
        return 0.0
    nc = _noise_counter(counter, i)
    return std * _gauss(uniform(key, nc), uniform(key, nc + 1))


@njit(cache=True, inline="always", **NO_ALLOC)
def beam_far(sensors: NDArray[np.float64], i: int, noise: float) -> float:  # pragma: no cover
    """How far [m] beam sensor row ``i``'s rays must be cast for a reading with ``noise``.

    No hit farther than this can change the reading: the ultrasonic reads nothing beyond its
    ``max_range``; the IR's voltage beyond its rated range is below the 150 cm voltage, so
    when that voltage plus the noise already reads "out of range", every farther hit (and
    none) reads so too; otherwise ``2 max_range + 1``, where the voltage is low enough for
    any likely noise.
    """
    hi = sensors[i, 5]
    kind = int(sensors[i, 0])
    if kind == T_ULTRASONIC:
        return hi
    if kind == T_SHARP:
        vref, bits = sensors[i, 10], int(sensors[i, 11])
        count = adc_count_kernel(SHARP_MAX_RANGE_VOLTAGE + noise, vref, bits)
        if sharp_adc_to_distance_kernel(count, vref, bits)[2]:
            return SHARP_MAX_RANGE
    return 2.0 * hi + 1.0


@njit(cache=True, inline="always", **NO_ALLOC)
def beam_reading(
    sensors: NDArray[np.float64], i: int, d: float, key: np.uint64, counter: int
) -> tuple[float, int]:  # pragma: no cover - compiled
    """Reading ``(range, flag)`` of beam sensor row ``i`` whose true distance is ``d`` [m].

    The noise, the IR's ADC and the ultrasonic's dropout of the sample whose counter is
    ``counter``; shared by :func:`sense_all` and the team loop (:mod:`diffdrive.multi`).
    """
    return beam_reading_with(sensors, i, d, beam_noise(sensors, i, key, counter), key, counter)


@njit(cache=True, inline="always", **NO_ALLOC)
def beam_reading_with(
    sensors: NDArray[np.float64], i: int, d: float, noise: float, key: np.uint64, counter: int
) -> tuple[float, int]:  # pragma: no cover - compiled
    """:func:`beam_reading` with its noise (:func:`beam_noise`) drawn already."""
    kind = int(sensors[i, 0])
    lo, hi = sensors[i, 4], sensors[i, 5]
    r, flag = math.inf, FLAG_NONE
    if kind == T_SHARP:
        vref, bits = sensors[i, 10], int(sensors[i, 11])
        v = sharp_voltage_kernel(d) + noise
        count = adc_count_kernel(v, vref, bits)
        dist, too_close, out = sharp_adc_to_distance_kernel(count, vref, bits)
        if too_close:
            r, flag = dist, FLAG_TOO_CLOSE
        elif not out:
            r, flag = dist, FLAG_VALID
    else:
        p_drop = sensors[i, 9]
        dropped = p_drop > 0.0 and uniform(key, _noise_counter(counter, i) + 2) < p_drop
        if not dropped and d <= hi:
            if d < lo:
                r, flag = lo, FLAG_TOO_CLOSE
            else:
                r, flag = max(lo, d + noise), FLAG_VALID
    return r, flag


@njit(cache=True, **NO_ALLOC)
def sense_all(
    w: WorldArrays,
    sensors: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    key: np.uint64,
    counter: int,
    obs: NDArray[np.float64],
) -> None:  # pragma: no cover - compiled
    """Fill ``obs`` with one reading per sensor row, from the true pose ``(x, y, theta)``.

    ``obs`` (a readings block) must hold ``block_size(sensors.shape[0])`` floats at least.
    """
    n = sensors.shape[0]
    obs[N_READINGS_AT] = n
    c, s = math.cos(theta), math.sin(theta)
    for i in range(n):
        kind = int(sensors[i, 0])
        mx, my, mth = sensors[i, 1], sensors[i, 2], sensors[i, 3]
        ox = x + c * mx - s * my
        oy = y + s * mx + c * my
        r, angle, flag = math.inf, mth, FLAG_NONE
        if kind == T_NEAREST:
            d, px, py = world_distance_kernel(w, ox, oy)
            if d <= sensors[i, 5]:
                r = d
                angle = math.atan2(py - oy, px - ox) - theta
                flag = FLAG_VALID
        else:
            noise = beam_noise(sensors, i, key, counter)
            far = beam_far(sensors, i, noise)
            d = _min_ray(w, ox, oy, theta + mth, sensors[i, 7], int(sensors[i, 8]), far)
            r, flag = beam_reading_with(sensors, i, d, noise, key, counter)
        base = READINGS_AT + READING_FIELDS * i
        obs[base] = r
        obs[base + 1] = angle
        obs[base + 2] = mx
        obs[base + 3] = my
        obs[base + 4] = flag

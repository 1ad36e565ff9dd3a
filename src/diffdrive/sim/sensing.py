"""Range sensing inside the compiled loop: sensors packed as rows, readings into ``obs``.

Each sensor (a ring is flattened into its members) is one row of ``SENSOR_FIELDS`` floats:
``type`` (0 ideal nearest point, 1 Sharp GP2Y0A02 IR, 2 ultrasonic), the mount
``x, y, theta`` on the robot, ``min_range``, ``max_range``, ``noise_std`` (volts for the IR,
metres for the ultrasonic), the beam's ``half_angle`` and number of ``rays``, ``dropout``
probability, the ADC's ``vref`` and ``bits``. The readings are taken from the *true* pose
(the world is real); the controller turns them into obstacle points with its own estimate.
Noise comes from the run's counter-based generator.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .._jit import WITH_REFCOUNT
from ..observation import FLAG_NONE, FLAG_TOO_CLOSE, FLAG_VALID, MAX_READINGS, READING_FIELDS
from ..params import ParameterError
from ..sensors import Nearest, Ring, SharpGP2Y0A02, Ultrasonic
from ..sensors.sharp import (
    SHARP_MAX_RANGE,
    SHARP_MIN_RANGE,
    adc_count_kernel,
    sharp_adc_to_distance_kernel,
    sharp_voltage_kernel,
)
from ..world.queries import raycast_kernel, world_distance_kernel
from ..world.world import WorldArrays
from .noise import uniform

__all__ = ["SENSOR_FIELDS", "pack_sensors", "sense_all"]

SENSOR_FIELDS = 12
T_NEAREST, T_SHARP, T_ULTRASONIC = 0, 1, 2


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
    """Rows of the compiled sensor table for a list of sensor configs (rings flattened)."""
    rows: list[list[float]] = []
    for s in sensors:
        rows += _rows(s)
    if len(rows) > MAX_READINGS:
        raise ParameterError(f"at most {MAX_READINGS} sensors (rings count each member)")
    return np.array(rows, dtype=float).reshape(-1, SENSOR_FIELDS)


@njit(cache=True)
def _gauss(u1: float, u2: float) -> float:  # pragma: no cover - compiled
    return math.sqrt(-2.0 * math.log(1.0 - u1)) * math.cos(2.0 * math.pi * u2)


@njit(cache=True)
def _min_ray(
    w: WorldArrays, ox: float, oy: float, heading: float, half: float, rays: int, far: float
) -> float:  # pragma: no cover - compiled
    best = math.inf
    for j in range(rays):
        off = 0.0 if rays == 1 else -half + 2.0 * half * j / (rays - 1)
        d = raycast_kernel(w, ox, oy, heading + off, far)
        if d < best:
            best = d
    return best


@njit(cache=True, **WITH_REFCOUNT)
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
    """Fill ``obs`` with one reading per sensor row, from the true pose ``(x, y, theta)``."""
    n = sensors.shape[0]
    obs[0] = n
    c, s = math.cos(theta), math.sin(theta)
    for i in range(n):
        row = sensors[i]
        kind = int(row[0])
        mx, my, mth = row[1], row[2], row[3]
        ox = x + c * mx - s * my
        oy = y + s * mx + c * my
        r, angle, flag = math.inf, mth, FLAG_NONE
        if kind == T_NEAREST:
            d, px, py = world_distance_kernel(w, ox, oy)
            if d <= row[5]:
                r = d
                angle = math.atan2(py - oy, px - ox) - theta
                flag = FLAG_VALID
        else:
            d = _min_ray(w, ox, oy, theta + mth, row[7], int(row[8]), 2.0 * row[5] + 1.0)
            u1 = uniform(key, counter + 4 * i)
            u2 = uniform(key, counter + 4 * i + 1)
            noise = row[6] * _gauss(u1, u2)
            if kind == T_SHARP:
                v = sharp_voltage_kernel(d) + noise
                count = adc_count_kernel(v, row[10], int(row[11]))
                dist, too_close, out = sharp_adc_to_distance_kernel(count, row[10], int(row[11]))
                if too_close:
                    r, flag = dist, FLAG_TOO_CLOSE
                elif not out:
                    r, flag = dist, FLAG_VALID
            else:
                dropped = row[9] > 0.0 and uniform(key, counter + 4 * i + 2) < row[9]
                if not dropped and d <= row[5]:
                    if d < row[4]:
                        r, flag = row[4], FLAG_TOO_CLOSE
                    else:
                        r, flag = max(row[4], d + noise), FLAG_VALID
        base = 1 + READING_FIELDS * i
        obs[base] = r
        obs[base + 1] = angle
        obs[base + 2] = mx
        obs[base + 3] = my
        obs[base + 4] = flag

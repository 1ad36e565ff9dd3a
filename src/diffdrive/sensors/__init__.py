"""Range sensors: the Sharp IR sensor, an ultrasonic sonar, rings of them, the ideal sensor.

Every sensor is a frozen, validated dataclass with ``sense(world, pose, rng) -> reading``
(:mod:`diffdrive.sensors.base` explains mount poses and batching). :func:`sensor_from_spec`
builds one from scenario data such as ``{"type": "ring", "count": 8, "sensor": {"type":
"ultrasonic"}}``; :func:`obstacle_point` turns a reading into the obstacle point the
firmware would estimate.

Examples
--------
>>> s = sensor_from_spec({"type": "ultrasonic", "mount": [0.05, 0.0, 0.0]})
>>> s.mount, s.max_range
((0.05, 0.0, 0.0), 4.0)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..params import ParameterError, config_from_mapping, did_you_mean
from .base import Sensor, check_mount, mount_origin_kernel, obstacle_point, sensor_rays
from .nearest import Nearest, NearestReading
from .ring import Ring, RingReading
from .sharp import (
    SHARP_MAX_RANGE,
    SHARP_MIN_RANGE,
    SHARP_TABLE_DISTANCE_M,
    SHARP_TABLE_VOLTAGE_V,
    SharpGP2Y0A02,
    SharpReading,
    adc_count_kernel,
    adc_to_distance,
    distance_to_voltage,
    sharp_adc_to_distance_kernel,
    sharp_voltage_kernel,
    voltage_to_count,
)
from .ultrasonic import Ultrasonic, UltrasonicReading

__all__ = [
    "SENSOR_TYPES",
    "SHARP_MAX_RANGE",
    "SHARP_MIN_RANGE",
    "SHARP_TABLE_DISTANCE_M",
    "SHARP_TABLE_VOLTAGE_V",
    "Nearest",
    "NearestReading",
    "Ring",
    "RingReading",
    "Sensor",
    "SharpGP2Y0A02",
    "SharpReading",
    "Ultrasonic",
    "UltrasonicReading",
    "adc_count_kernel",
    "adc_to_distance",
    "check_mount",
    "distance_to_voltage",
    "mount_origin_kernel",
    "obstacle_point",
    "sensor_from_spec",
    "sensor_rays",
    "sharp_adc_to_distance_kernel",
    "sharp_voltage_kernel",
    "voltage_to_count",
]

#: Scenario names of the sensor kinds.
SENSOR_TYPES: dict[str, type] = {
    "sharp_gp2y0a02": SharpGP2Y0A02,
    "ultrasonic": Ultrasonic,
    "ring": Ring,
    "nearest": Nearest,
}


def sensor_from_spec(spec: Mapping[str, Any]) -> Any:
    """Build a sensor from a mapping with a ``type`` key and the config's fields.

    A ring's ``sensor`` is itself such a mapping. Unknown types and fields are rejected with
    a "did you mean".

    Raises
    ------
    ParameterError
        For a missing or unknown type, an unknown field or an invalid value.
    """
    if not isinstance(spec, Mapping) or "type" not in spec:
        raise ParameterError(f"a sensor needs a 'type' ({', '.join(SENSOR_TYPES)}), got {spec!r}")
    params = dict(spec)
    kind = params.pop("type")
    if kind not in SENSOR_TYPES:
        names = list(SENSOR_TYPES)
        raise ParameterError(
            f"unknown sensor type {kind!r}{did_you_mean(str(kind), names)}; "
            f"known: {', '.join(names)}"
        )
    if "mount" in params:
        params["mount"] = check_mount(params["mount"])
    if kind == "ring" and isinstance(params.get("sensor"), Mapping):
        inner = sensor_from_spec(params["sensor"])
        if isinstance(inner, Ring | Nearest):
            raise ParameterError(
                "a ring's sensor must be 'sharp_gp2y0a02' or 'ultrasonic', got "
                f"{params['sensor']['type']!r}"
            )
        params["sensor"] = inner
    try:
        return config_from_mapping(SENSOR_TYPES[kind], params)
    except ParameterError as exc:
        raise ParameterError(f"sensor {kind!r}: {exc}") from None

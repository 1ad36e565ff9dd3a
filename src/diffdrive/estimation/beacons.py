"""Beacons (landmarks at known positions) and the sensors that measure them.

A :class:`BeaconMap` holds the beacons' ids and positions. A :class:`BeaconSensor` measures,
from the robot's centre and relative to its heading, the range [m] and/or the bearing [rad]
of every beacon inside its field of view and maximum range: range-bearing (a camera or a
lidar that recognises its landmarks), range-only (ultrasonic or radio beacons) or
bearing-only (a camera without depth). Each reading has Gaussian noise and may drop out;
with ``known_ids = False`` the reading does not say which beacon it came from and the filter
has to associate it.

The compiled :func:`measure_beacons` takes its randomness from the run's counter-based
generator (:func:`diffdrive.sim.noise.uniform`), in a counter space of its own
(``BEACON_COUNTER + k * 256 + 4 * beacon``), so a run's beacon readings depend only on its
seed and the step ``k``, never on the order in which robots or filters are computed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numba import njit
from numpy.typing import NDArray

from ..angles import wrap_angle
from ..params import ParameterError, check_nonnegative, check_positive, did_you_mean
from ..sim.noise import uniform

__all__ = [
    "BEACON_COUNTER",
    "MAX_BEACONS",
    "SENSOR_KINDS",
    "Z_FIELDS",
    "BeaconMap",
    "BeaconSensor",
    "gaussian",
    "measure_beacons",
]

#: Counter space of the beacon readings (the plant uses ``16 k``, range sensors ``2**40``).
BEACON_COUNTER = 2 << 40
#: Most beacons one map may hold (the counter space gives each 4 numbers of 256 per step).
MAX_BEACONS = 64
#: Sensor kinds and the codes the compiled kernels use.
SENSOR_KINDS: dict[str, int] = {"range_bearing": 0, "range": 1, "bearing": 2}
#: Floats per reading: beacon index (-1 when unknown), range [m], bearing [rad], valid (0/1).
Z_FIELDS = 4
#: Layout of a packed sensor: kind, fov, max_range, range_std, bearing_std, dropout, known.
SENSOR_PACK = 7


@dataclass(frozen=True)
class BeaconMap:
    """Beacons at known positions.

    Attributes
    ----------
    positions : tuple of (float, float)
        ``(x, y)`` of each beacon [m], finite.
    ids : tuple of int
        A distinct integer name per beacon (default ``0 .. n-1``). The filters use the
        beacon's index in this map; the ids are for people and files.
    """

    positions: tuple[tuple[float, float], ...]
    ids: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        try:
            pos = tuple((float(p[0]), float(p[1])) for p in self.positions)
            if any(len(p) != 2 for p in self.positions):
                raise ValueError
        except (TypeError, ValueError, IndexError):
            raise ParameterError(
                f"beacon positions must be a list of [x, y] pairs, got {self.positions!r}"
            ) from None
        if not pos:
            raise ParameterError("a beacon map needs at least one beacon")
        if len(pos) > MAX_BEACONS:
            raise ParameterError(f"at most {MAX_BEACONS} beacons, got {len(pos)}")
        if not all(math.isfinite(c) for p in pos for c in p):
            raise ParameterError(f"beacon positions must be finite, got {pos!r}")
        ids = tuple(self.ids) if self.ids else tuple(range(len(pos)))
        if len(ids) != len(pos):
            raise ParameterError(f"{len(pos)} beacons but {len(ids)} ids")
        if any(isinstance(i, bool) or not isinstance(i, int) for i in ids):
            raise ParameterError(f"beacon ids must be integers, got {ids!r}")
        if len(set(ids)) != len(ids):
            raise ParameterError(f"beacon ids must be distinct, got {ids!r}")
        object.__setattr__(self, "positions", pos)
        object.__setattr__(self, "ids", ids)

    @classmethod
    def from_spec(cls, spec: Any) -> BeaconMap:
        """Build from a scenario's ``beacons:`` list.

        Each item is ``[x, y]`` or a mapping ``{id: 3, position: [x, y]}`` (or ``{id, x, y}``).
        """
        if not isinstance(spec, list | tuple) or not spec:
            raise ParameterError(f"beacons must be a non-empty list, got {spec!r}")
        pos: list[tuple[float, float]] = []
        ids: list[int] = []
        for i, item in enumerate(spec):
            if isinstance(item, Mapping):
                unknown = set(item) - {"id", "position", "x", "y"}
                if unknown:
                    bad = sorted(unknown)[0]
                    raise ParameterError(
                        f"beacons[{i}]: unknown key {bad!r}"
                        + did_you_mean(bad, ["id", "position", "x", "y"])
                    )
                if "position" in item:
                    p = item["position"]
                elif "x" in item and "y" in item:
                    p = (item["x"], item["y"])
                else:
                    raise ParameterError(f"beacons[{i}] needs position: [x, y]")
                if not isinstance(p, list | tuple) or len(p) != 2:
                    raise ParameterError(f"beacons[{i}].position must be [x, y], got {p!r}")
                pos.append((p[0], p[1]))
                ids.append(item.get("id", i))
            elif isinstance(item, list | tuple) and len(item) == 2:
                pos.append((item[0], item[1]))
                ids.append(i)
            else:
                raise ParameterError(f"beacons[{i}] must be [x, y] or {{id, position}}")
            if not all(isinstance(c, int | float) and not isinstance(c, bool) for c in pos[-1]):
                raise ParameterError(f"beacons[{i}] position must be numbers, got {pos[-1]!r}")
        return cls(tuple(pos), tuple(ids))

    @property
    def array(self) -> NDArray[np.float64]:
        """Positions as an ``(n, 2)`` array [m]."""
        return np.array(self.positions, dtype=float).reshape(-1, 2)

    def __len__(self) -> int:
        return len(self.positions)


@dataclass(frozen=True)
class BeaconSensor:
    """A sensor that measures the range and/or bearing of beacons.

    Attributes
    ----------
    kind : {"range_bearing", "range", "bearing"}
        What each reading holds.
    fov : float
        Full field of view [rad], in (0, 2 pi], centred on the heading; 2 pi sees all round.
    max_range : float
        Farthest beacon seen [m], > 0 (``inf``: no limit).
    range_std : float
        Standard deviation of the range noise [m], > 0 when ranges are measured.
    bearing_std : float
        Standard deviation of the bearing noise [rad], > 0 when bearings are measured.
    dropout : float
        Probability in [0, 1) that a beacon in view gives no reading in a sample.
    known_ids : bool
        Whether a reading says which beacon it is (false: the filter associates it).
    """

    kind: Literal["range_bearing", "range", "bearing"] = "range_bearing"
    fov: float = 2.0 * math.pi
    max_range: float = math.inf
    range_std: float = 0.02
    bearing_std: float = 0.02
    dropout: float = 0.0
    known_ids: bool = True

    def __post_init__(self) -> None:
        if self.kind not in SENSOR_KINDS:
            raise ParameterError(
                f"beacon sensor kind must be one of {sorted(SENSOR_KINDS)}, got {self.kind!r}"
                + did_you_mean(str(self.kind), list(SENSOR_KINDS))
            )
        check_positive(self, "fov")
        if not (isinstance(self.max_range, int | float) and self.max_range > 0):
            raise ParameterError(
                f"max_range must be a number > 0 (inf: no limit), got {self.max_range!r}"
            )
        check_nonnegative(self, "range_std", "bearing_std", "dropout")
        if self.fov > 2.0 * math.pi + 1e-12:
            raise ParameterError(f"fov must be at most 2 pi rad, got {self.fov}")
        if not self.dropout < 1.0:
            raise ParameterError(f"dropout must be a probability in [0, 1), got {self.dropout}")
        if self.kind != "bearing" and not self.range_std > 0:
            raise ParameterError("range_std must be > 0 when the sensor measures ranges")
        if self.kind != "range" and not self.bearing_std > 0:
            raise ParameterError("bearing_std must be > 0 when the sensor measures bearings")
        if not isinstance(self.known_ids, bool):
            raise ParameterError(f"known_ids must be true or false, got {self.known_ids!r}")

    def pack(self) -> NDArray[np.float64]:
        """The sensor as the compiled kernels read it (``SENSOR_PACK`` floats)."""
        return np.array(
            [
                float(SENSOR_KINDS[self.kind]),
                self.fov,
                self.max_range,
                self.range_std,
                self.bearing_std,
                self.dropout,
                1.0 if self.known_ids else 0.0,
            ]
        )

    @classmethod
    def from_mapping(cls, raw: Mapping[str, Any]) -> BeaconSensor:
        """Build from a scenario mapping, rejecting unknown keys with a suggestion."""
        names = ["kind", "fov", "max_range", "range_std", "bearing_std", "dropout", "known_ids"]
        for key in raw:
            if key not in names:
                raise ParameterError(
                    f"unknown beacon sensor key {key!r}" + did_you_mean(str(key), names)
                )
        return cls(**dict(raw))


@njit(cache=True, inline="always", error_model="numpy")
def gaussian(key: np.uint64, counter: int) -> float:  # pragma: no cover - compiled
    """A standard normal number from two counter-based uniforms (Box-Muller)."""
    u1 = 1.0 - uniform(key, counter)  # (0, 1]: log is finite
    u2 = uniform(key, counter + 1)
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


@njit(cache=True, error_model="numpy")
def measure_beacons(
    beacons: NDArray[np.float64],
    n: int,
    sensor: NDArray[np.float64],
    x: float,
    y: float,
    theta: float,
    key: np.uint64,
    k: int,
    z: NDArray[np.float64],
) -> int:  # pragma: no cover - compiled
    """Measure ``n`` beacons from the true pose ``(x, y, theta)`` into ``z``.

    ``beacons`` is flat ``[x0, y0, x1, y1, ...]``; ``z`` is flat, ``Z_FIELDS`` floats per
    beacon: ``[index or -1, range, bearing, valid]``. A beacon out of view or dropped has
    ``valid = 0``. ``k`` is the plant step of the sample (it names the random numbers).
    Returns how many readings are valid.
    """
    kind = int(sensor[0])
    half_fov = 0.5 * sensor[1]
    known = sensor[6] != 0.0
    n_valid = 0
    base = BEACON_COUNTER + k * 256
    for i in range(n):
        dx = beacons[2 * i] - x
        dy = beacons[2 * i + 1] - y
        r = math.sqrt(dx * dx + dy * dy)
        b = wrap_angle(math.atan2(dy, dx) - theta)
        j = Z_FIELDS * i
        z[j] = float(i) if known else -1.0
        z[j + 1] = math.nan
        z[j + 2] = math.nan
        z[j + 3] = 0.0
        if r > sensor[2] or abs(b) > half_fov or r == 0.0:
            continue
        c = base + 4 * i
        if sensor[5] > 0.0 and uniform(key, c + 2) < sensor[5]:
            continue
        # one Box-Muller pair gives both noises: its cosine and sine parts are independent
        u1 = 1.0 - uniform(key, c)
        u2 = uniform(key, c + 1)
        rad = math.sqrt(-2.0 * math.log(u1))
        if kind != 2:
            z[j + 1] = r + sensor[3] * rad * math.cos(2.0 * math.pi * u2)
        if kind != 1:
            z[j + 2] = wrap_angle(b + sensor[4] * rad * math.sin(2.0 * math.pi * u2))
        z[j + 3] = 1.0
        n_valid += 1
    return n_valid

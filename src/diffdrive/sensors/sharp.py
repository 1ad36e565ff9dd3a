"""The Sharp GP2Y0A02YK0F infrared range sensor (thesis section 2.7, Appendix B).

The sensor's analogue output voltage falls with distance over its rated range of
20–150 cm and, closer than about 15 cm, falls again towards 0 V: a reading there is
ambiguous, because a very near object gives the same voltage as one further away.

The characteristic
------------------
:data:`SHARP_TABLE_DISTANCE_M` and :data:`SHARP_TABLE_VOLTAGE_V` tabulate the typical
distance-to-voltage curve, interpolated linearly. Two points are the datasheet's typical
electrical characteristics: about 0.4 V at 150 cm, and an output difference of about 2.05 V
between 150 cm and 20 cm (so about 2.45 V at 20 cm). The points between them follow the
datasheet's typical curve for a white (90 % reflectance) target as read from its figure,
which near enough follows ``V = a / (d + b) + c`` with ``a = 0.972 V m``, ``b = 0.169 m``,
``c = -0.182 V``; the peak of about 2.75 V at 15 cm and the short-range branch are rougher
readings of the same figure. Beyond 150 cm the datasheet says nothing; the model lets the
voltage fall as ``1 / d`` from its 150 cm value, and a beam that hits nothing reads 0 V.

The analogue-to-digital converter is the ATmega328P's: ``count = floor(V 2^bits / V_ref)``,
clipped to ``[0, 2^bits - 1]`` (10 bits, 5 V reference by default).

The inverse, :func:`adc_to_distance`, is what controllers and the firmware use: it maps a
count to the distance on the 20–150 cm branch, and flags counts above the 20 cm voltage as
"too close" and counts below the 150 cm voltage as "out of range". The thesis firmware
(listing A.3) treats a count above 400 as an obstacle 20 cm ahead; on this curve 400
counts is about 29 cm.

Compiled path: :func:`sharp_voltage_kernel`, :func:`adc_count_kernel` and
:func:`sharp_adc_to_distance_kernel` are scalar kernels; with
:func:`~diffdrive.world.raycast_kernel` they make one reading inside a compiled loop. They
take a noise sample as an argument, so that the caller's generator stays the only source of
randomness.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from .._jit import NO_ALLOC
from ..params import ParameterError, check_nonnegative, check_positive
from ..world import World, raycast
from .base import check_mount, sensor_rays

__all__ = [
    "SHARP_MAX_RANGE",
    "SHARP_MAX_RANGE_VOLTAGE",
    "SHARP_MIN_RANGE",
    "SHARP_TABLE_DISTANCE_M",
    "SHARP_TABLE_VOLTAGE_V",
    "SharpGP2Y0A02",
    "SharpReading",
    "adc_count_kernel",
    "adc_to_distance",
    "distance_to_voltage",
    "sharp_adc_to_distance_kernel",
    "sharp_voltage_kernel",
    "voltage_to_count",
]

#: Rated minimum range [m].
SHARP_MIN_RANGE = 0.20
#: Rated maximum range [m].
SHARP_MAX_RANGE = 1.50

#: Distances [m] of the typical characteristic (see the module docstring for the source).
SHARP_TABLE_DISTANCE_M = np.array(
    [
        0.00, 0.03, 0.06, 0.09, 0.12, 0.15, 0.175,
        0.20, 0.25, 0.30, 0.35, 0.40, 0.45, 0.50, 0.60, 0.70,
        0.80, 0.90, 1.00, 1.10, 1.20, 1.30, 1.40, 1.50,
    ]
)  # fmt: skip
#: Output voltages [V] at :data:`SHARP_TABLE_DISTANCE_M`.
SHARP_TABLE_VOLTAGE_V = np.array(
    [
        0.00, 0.60, 1.45, 2.15, 2.55, 2.75, 2.62,
        2.45, 2.14, 1.89, 1.69, 1.53, 1.39, 1.27, 1.08, 0.94,
        0.82, 0.73, 0.65, 0.58, 0.53, 0.48, 0.44, 0.40,
    ]
)  # fmt: skip
SHARP_TABLE_DISTANCE_M.flags.writeable = False
SHARP_TABLE_VOLTAGE_V.flags.writeable = False

# the rated branch, 20-150 cm, reversed so that voltage increases (for the inverse)
_FAR = int(np.searchsorted(SHARP_TABLE_DISTANCE_M, SHARP_MIN_RANGE))
_INV_V = np.ascontiguousarray(SHARP_TABLE_VOLTAGE_V[_FAR:][::-1])
_INV_D = np.ascontiguousarray(SHARP_TABLE_DISTANCE_M[_FAR:][::-1])
_V_NEAR = float(SHARP_TABLE_VOLTAGE_V[_FAR])
_V_FAR = float(SHARP_TABLE_VOLTAGE_V[-1])
#: The voltage [V] at the rated maximum range: every farther object gives less.
SHARP_MAX_RANGE_VOLTAGE = _V_FAR


@njit(cache=True, **NO_ALLOC)
def _interp(xs: NDArray[np.float64], ys: NDArray[np.float64], x: float) -> float:
    # xs increasing; x inside [xs[0], xs[-1]]
    n = xs.shape[0]
    k = 1
    while k < n - 1 and xs[k] < x:
        k += 1
    f = (x - xs[k - 1]) / (xs[k] - xs[k - 1])
    return ys[k - 1] + f * (ys[k] - ys[k - 1])


@njit(cache=True, **NO_ALLOC)
def sharp_voltage_kernel(d: float) -> float:  # pragma: no cover - compiled
    """Return the noise-free output voltage [V] for an object at ``d`` [m] (``inf``: 0 V)."""
    if not d < math.inf:
        return 0.0
    if d <= 0.0:
        return SHARP_TABLE_VOLTAGE_V[0]
    if d > SHARP_MAX_RANGE:
        return _V_FAR * (SHARP_MAX_RANGE / d)
    return _interp(SHARP_TABLE_DISTANCE_M, SHARP_TABLE_VOLTAGE_V, d)


@njit(cache=True, **NO_ALLOC)
def adc_count_kernel(v: float, vref: float, bits: int) -> int:  # pragma: no cover - compiled
    """Return the ADC count of ``v`` [V]: ``floor(v 2^bits / vref)`` clipped to the range."""
    top = (1 << bits) - 1
    if not v > 0.0:
        return 0
    c = math.floor(v * (1 << bits) / vref)
    return int(min(c, top))


@njit(cache=True, **NO_ALLOC)
def sharp_adc_to_distance_kernel(
    count: int, vref: float, bits: int
) -> tuple[float, bool, bool]:  # pragma: no cover - compiled
    """Return ``(distance [m], too_close, out_of_range)`` for an ADC count.

    The count's voltage is taken at the middle of its step. Above the 20 cm voltage the
    distance is 0.20 m and ``too_close`` is set; below the 150 cm voltage it is 1.50 m and
    ``out_of_range`` is set.
    """
    v = (count + 0.5) * vref / (1 << bits)
    if v > _V_NEAR:
        return SHARP_MIN_RANGE, True, False
    if v < _V_FAR:
        return SHARP_MAX_RANGE, False, True
    return _interp(_INV_V, _INV_D, v), False, False


def distance_to_voltage(distance: ArrayLike) -> NDArray[np.float64]:
    """Noise-free output voltage [V] for objects at ``distance`` [m] (any shape).

    Examples
    --------
    >>> distance_to_voltage([0.2, 1.5]).tolist()
    [2.45, 0.4]
    """
    d = np.asarray(distance, dtype=np.float64)
    flat = d.reshape(-1)
    out = np.array([sharp_voltage_kernel(float(v)) for v in flat])
    return out.reshape(d.shape)


def voltage_to_count(voltage: ArrayLike, vref: float = 5.0, bits: int = 10) -> NDArray[np.int64]:
    """ADC counts of voltages [V] (any shape) for a ``bits``-bit converter at ``vref`` [V].

    Examples
    --------
    >>> voltage_to_count([0.0, 2.5, 5.0]).tolist()
    [0, 512, 1023]
    """
    v = np.asarray(voltage, dtype=np.float64)
    top = (1 << bits) - 1
    with np.errstate(invalid="ignore"):
        c = np.floor(np.nan_to_num(v, nan=0.0) * (1 << bits) / vref)
    return np.clip(c, 0, top).astype(np.int64)


def adc_to_distance(
    count: ArrayLike, vref: float = 5.0, bits: int = 10
) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_]]:
    """Invert the characteristic: ADC count -> distance on the rated 20–150 cm branch.

    Parameters
    ----------
    count : array_like of int
        ADC counts, any shape.
    vref : float
        ADC reference voltage [V].
    bits : int
        ADC resolution [bits].

    Returns
    -------
    distance : ndarray
        Estimated distance [m], within [0.20, 1.50].
    too_close : ndarray of bool
        The voltage is above the 20 cm value: the object is nearer than the rated range
        (readings from the short-range branch below that voltage cannot be told apart
        from farther objects).
    out_of_range : ndarray of bool
        The voltage is below the 150 cm value: nothing within the rated range.

    Examples
    --------
    >>> d, near, far = adc_to_distance([600, 400, 20])
    >>> d.round(3).tolist(), near.tolist(), far.tolist()
    ([0.2, 0.287, 1.5], [True, False, False], [False, False, True])
    """
    c = np.asarray(count)
    flat = c.reshape(-1)
    d = np.empty(flat.shape[0])
    near = np.empty(flat.shape[0], dtype=np.bool_)
    far = np.empty(flat.shape[0], dtype=np.bool_)
    for i in range(flat.shape[0]):
        d[i], near[i], far[i] = sharp_adc_to_distance_kernel(int(flat[i]), float(vref), int(bits))
    return d.reshape(c.shape), near.reshape(c.shape), far.reshape(c.shape)


class SharpReading(NamedTuple):
    """One Sharp reading (fields have the pose batch's shape).

    Attributes
    ----------
    true_distance : ndarray
        Exact distance [m] along the beam to the first obstacle (``inf`` if none).
    voltage : ndarray
        Output voltage [V], noise included.
    adc : ndarray of int
        ADC count.
    distance : ndarray
        The distance [m] the inverse characteristic gives for ``adc``.
    too_close, out_of_range : ndarray of bool
        The inverse's flags (see :func:`adc_to_distance`).
    """

    true_distance: NDArray[np.float64]
    voltage: NDArray[np.float64]
    adc: NDArray[np.int64]
    distance: NDArray[np.float64]
    too_close: NDArray[np.bool_]
    out_of_range: NDArray[np.bool_]


@dataclass(frozen=True)
class SharpGP2Y0A02:
    """Sharp GP2Y0A02YK0F infrared range sensor, read through an ADC.

    Attributes
    ----------
    mount : tuple of float
        ``[x, y, theta]`` on the robot [m, m, rad]; see :mod:`diffdrive.sensors.base`.
    noise_std : float
        Standard deviation [V] of Gaussian noise on the output voltage, >= 0. The datasheet
        gives no figure; 10 mV is a modest default. Too large and readings jump by many
        centimetres at long range, where the curve is flat.
    rays : int
        Rays over the beam (>= 1); the reading uses the nearest hit. One ray models the
        narrow beam.
    beam_half_angle : float
        Half-width [rad] of the beam, >= 0, used when ``rays > 1``.
    vref : float
        ADC reference [V], > 0 (5 V on the thesis's robot).
    adc_bits : int
        ADC resolution [bits], 1..16 (10 on the ATmega328P).

    Examples
    --------
    >>> from diffdrive.world import World
    >>> wall = World(segments=[[[0.5, -1.0], [0.5, 1.0]]])
    >>> r = SharpGP2Y0A02(noise_std=0.0).sense(wall, [0.0, 0.0, 0.0], np.random.default_rng(0))
    >>> float(r.true_distance), int(r.adc), round(float(r.distance), 3)
    (0.5, 260, 0.499)
    """

    mount: tuple[float, float, float] = (0.0, 0.0, 0.0)
    noise_std: float = 0.01
    rays: int = 1
    beam_half_angle: float = 0.02
    vref: float = 5.0
    adc_bits: int = 10

    def __post_init__(self) -> None:
        object.__setattr__(self, "mount", check_mount(self.mount))
        check_nonnegative(self, "noise_std", "beam_half_angle")
        check_positive(self, "vref")
        if isinstance(self.rays, bool) or not isinstance(self.rays, int) or self.rays < 1:
            raise ParameterError(f"rays must be an integer >= 1, got {self.rays!r}")
        bits = self.adc_bits
        if isinstance(bits, bool) or not isinstance(bits, int) or not 1 <= bits <= 16:
            raise ParameterError(f"adc_bits must be an integer in 1..16, got {bits!r}")

    def ray_offsets(self) -> NDArray[np.float64]:
        """Angles [rad] of the beam's rays relative to its axis."""
        if self.rays == 1:
            return np.zeros(1)
        return np.linspace(-self.beam_half_angle, self.beam_half_angle, self.rays)

    def sense(self, world: World, pose: ArrayLike, rng: np.random.Generator) -> SharpReading:
        """Read the sensor at ``pose`` ``(..., 3)`` in ``world``, drawing noise from ``rng``."""
        origin, angles = sensor_rays(pose, self.mount, self.ray_offsets())
        hits = raycast(world, origin[..., None, :], angles).min(axis=-1)
        v = distance_to_voltage(hits)
        if self.noise_std > 0.0:
            v = v + rng.normal(0.0, self.noise_std, size=v.shape)
        count = voltage_to_count(v, self.vref, self.adc_bits)
        d, near, far = adc_to_distance(count, self.vref, self.adc_bits)
        return SharpReading(hits[()], v[()], count[()], d[()], near[()], far[()])

    def adc_to_distance(
        self, count: ArrayLike
    ) -> tuple[NDArray[np.float64], NDArray[np.bool_], NDArray[np.bool_]]:
        """:func:`adc_to_distance` with this sensor's ADC settings."""
        return adc_to_distance(count, self.vref, self.adc_bits)

"""Angle wrapping.

All headings in diffdrive are radians. Wrapped angles lie in the half-open interval
(-pi, pi]: ``wrap_to_pi(pi) == pi`` and ``wrap_to_pi(-pi) == pi``.

The scalar kernels (``wrap_angle``) are compiled with numba so the simulator's hot loop
and the Python API share one implementation.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

__all__ = ["angle_diff", "wrap_angle", "wrap_to_pi"]

_TWO_PI = 2.0 * math.pi


@njit(cache=True)
def wrap_angle(a: float) -> float:  # pragma: no cover - compiled
    """Wrap one angle [rad] to (-pi, pi] (compiled scalar kernel)."""
    w = a - _TWO_PI * math.floor((a + math.pi) / _TWO_PI)
    if w <= -math.pi:
        w += _TWO_PI
    return w


def wrap_to_pi(angle: ArrayLike) -> NDArray[np.float64] | float:
    """Wrap angles to the interval (-pi, pi].

    Parameters
    ----------
    angle : float or array_like
        Angle(s) in radians, any shape.

    Returns
    -------
    float or ndarray
        The same angle(s) in (-pi, pi]; a float for scalar input.

    Examples
    --------
    >>> round(wrap_to_pi(3 * math.pi / 2), 6)
    -1.570796
    >>> wrap_to_pi(-math.pi) == math.pi
    True
    """
    a = np.asarray(angle, dtype=float)
    w = a - _TWO_PI * np.floor((a + math.pi) / _TWO_PI)
    w = np.where(w <= -math.pi, w + _TWO_PI, w)
    if w.ndim == 0:
        return float(w)
    return w


def angle_diff(a: ArrayLike, b: ArrayLike) -> NDArray[np.float64] | float:
    """Return the wrapped difference ``a - b`` in (-pi, pi] [rad].

    Examples
    --------
    >>> round(angle_diff(0.1, 2 * math.pi - 0.1), 6)
    0.2
    """
    return wrap_to_pi(np.asarray(a, dtype=float) - np.asarray(b, dtype=float))

"""Frequency and step responses as plain arrays, for figures and checks.

Thin wrappers over python-control that return numpy arrays, so that plotting code needs
nothing of python-control's plotting layer.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["bode_arrays", "step_arrays"]


def bode_arrays(sys: Any, omega: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return magnitude [dB] and unwrapped phase [deg] of a SISO system at ``omega`` [rad/s].

    Examples
    --------
    >>> import control
    >>> mag, phase = bode_arrays(control.tf([1.0], [1.0, 1.0]), [1.0])
    >>> round(float(mag[0]), 3), round(float(phase[0]), 1)
    (-3.01, -45.0)
    """
    w = np.asarray(omega, dtype=float)
    h = np.asarray(sys(1j * w), dtype=complex).reshape(w.shape)
    mag_db = 20.0 * np.log10(np.abs(h))
    phase_deg = np.degrees(np.unwrap(np.angle(h)))
    return mag_db, phase_deg


def step_arrays(sys: Any, t: ArrayLike) -> NDArray[np.float64]:
    """Return the unit-step response of a SISO system at times ``t`` [s] (from rest at 0)."""
    import control

    tt = np.asarray(t, dtype=float)
    resp = control.step_response(sys, T=tt)
    return np.asarray(np.squeeze(resp.outputs), dtype=float)

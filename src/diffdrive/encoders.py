"""Wheel encoders: wheel angle to ticks.

An encoder with ``N`` ticks per wheel revolution puts a tick boundary every ``2 pi / N`` rad.
The encoder position is kept as a real number of ticks (``angle * N / (2 pi)``) and a step
emits ``floor(new) - floor(old)`` ticks, so fractions carry over: over any run the ticks
emitted add up to exactly ``floor(final) - floor(initial)`` and none is lost or invented.

Two modes:

* ``"quadrature"``: signed counts (the direction is known);
* ``"single"``: the thesis robot's single-channel optical encoder, which sees edges but not
  their direction, so it reports ``abs(count)``.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "ENCODER_MODES",
    "EncoderMode",
    "angle_to_ticks",
    "carry_ticks",
    "tick_delta",
    "ticks_between",
]

EncoderMode = Literal["single", "quadrature"]
#: Mode names and the integer codes the compiled kernels use.
ENCODER_MODES: dict[str, int] = {"single": 0, "quadrature": 1}


@njit(cache=True, inline="always", error_model="numpy")
def carry_ticks(frac: float, dticks: float) -> tuple[float, int]:  # pragma: no cover - compiled
    """Advance an encoder by ``dticks`` [ticks, real]: ``(new fraction, whole ticks emitted)``.

    The position is kept as its fraction of a tick in ``[0, 1)``; whole ticks leave as edges
    (negative when turning backwards), so fractions carry over and none is lost or invented.
    This is the simulator's encoder (``sim/kernel.py``).
    """
    pos = frac + dticks
    if 0.0 <= pos < 1.0:
        return pos, 0
    whole = math.floor(pos)
    return pos - whole, int(whole)


@njit(cache=True)
def ticks_between(pos_old: float, pos_new: float) -> int:  # pragma: no cover - compiled
    """Signed tick boundaries crossed moving from ``pos_old`` to ``pos_new`` [ticks]."""
    return int(math.floor(pos_new) - math.floor(pos_old))


def angle_to_ticks(angle: ArrayLike, ticks_per_rev: int) -> NDArray[np.float64]:
    """Convert wheel angle [rad] to encoder position [ticks, real-valued]."""
    return np.asarray(angle, dtype=float) * (ticks_per_rev / (2.0 * math.pi))


def tick_delta(
    angle_old: ArrayLike,
    angle_new: ArrayLike,
    ticks_per_rev: int = 20,
    mode: EncoderMode = "single",
) -> NDArray[np.int64]:
    """Ticks an encoder reports when its wheel turns from ``angle_old`` to ``angle_new`` [rad].

    Examples
    --------
    >>> import math
    >>> int(tick_delta(0.0, 2 * math.pi, 20, "quadrature"))
    20
    >>> int(tick_delta(0.0, -math.pi, 20, "single"))
    10
    """
    if ticks_per_rev <= 0:
        raise ValueError(f"ticks_per_rev must be a positive integer, got {ticks_per_rev}")
    if mode not in ENCODER_MODES:
        raise ValueError(f"mode must be one of {sorted(ENCODER_MODES)}, got {mode!r}")
    d = np.floor(angle_to_ticks(angle_new, ticks_per_rev)) - np.floor(
        angle_to_ticks(angle_old, ticks_per_rev)
    )
    out = d.astype(np.int64)
    return np.abs(out) if mode == "single" else out

"""Open-loop constant command: ``v`` and ``omega`` held for the whole run (for tests)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..params import ParameterError

__all__ = ["CONSTANT_KIND", "ConstantConfig"]

CONSTANT_KIND = 0


@dataclass(frozen=True)
class ConstantConfig:
    """A constant twist.

    Attributes
    ----------
    v : float
        Forward speed [m/s], finite.
    omega : float
        Turn rate [rad/s], finite; ``v / omega`` is the radius of the circle driven.
    """

    v: float = 0.0
    omega: float = 0.0

    def __post_init__(self) -> None:
        for name in ("v", "omega"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ParameterError(f"{name} must be a number, got {value!r}")
            if not math.isfinite(value):
                raise ParameterError(f"{name} must be finite, got {value!r}")

    def pack(self) -> NDArray[np.float64]:
        """Parameters in kernel order."""
        return np.array([self.v, self.omega])

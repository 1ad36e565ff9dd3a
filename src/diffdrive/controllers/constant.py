"""Open-loop constant command: ``v`` and ``omega`` held for the whole run (for tests)."""

from __future__ import annotations

from ..law import declare, param

__all__ = ["ConstantConfig"]


@declare
class ConstantConfig:
    """A constant twist."""

    v: float = param(0.0, unit="m/s", doc="Forward speed")
    omega: float = param(
        0.0, unit="rad/s", doc="Turn rate; v / omega is the radius of the circle driven"
    )

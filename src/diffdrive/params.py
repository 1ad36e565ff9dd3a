"""The bottom layer: parameter errors, checks, "did you mean" and the mapping -> config builder.

Everything else in the package may import this module; it imports nothing of the package.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from dataclasses import MISSING, fields
from typing import Any

__all__ = [
    "LimitsMixin",
    "ParameterError",
    "check_nonnegative",
    "check_positive",
    "config_from_mapping",
    "did_you_mean",
]


class ParameterError(ValueError):
    """A parameter is unknown, missing or outside what it allows.

    ``field`` names the parameter when one is to blame (``None`` otherwise), so a caller can
    point at it without parsing the message.
    """

    def __init__(self, message: str, field: str | None = None) -> None:
        super().__init__(message)
        self.field = field


def did_you_mean(word: str, choices: list[str] | tuple[str, ...]) -> str:
    """Return ``" (did you mean 'x'?)"`` for the closest choice, or ``""``."""
    best = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean {best[0]!r}?)" if best else ""


def _number(obj: object, name: str) -> float:
    value = getattr(obj, name)
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ParameterError(f"{name} must be a number, got {value!r}")
    if math.isnan(value):
        raise ParameterError(f"{name} must be a number, got NaN")
    return float(value)


def check_positive(obj: object, *names: str) -> None:
    """Require finite ``> 0`` for each named attribute."""
    for name in names:
        value = _number(obj, name)
        if not (math.isfinite(value) and value > 0):
            raise ParameterError(f"{name} must be a finite number > 0, got {value!r}")


def check_nonnegative(obj: object, *names: str) -> None:
    """Require finite ``>= 0`` for each named attribute."""
    for name in names:
        value = _number(obj, name)
        if not (math.isfinite(value) and value >= 0):
            raise ParameterError(f"{name} must be a finite number >= 0, got {value!r}")


class LimitsMixin:
    """The optional limits every controller takes: ``v_max``, ``omega_max``, ``stop_radius``."""

    def check_limits(self) -> None:
        """Validate ``v_max``, ``omega_max`` (> 0, may be inf) and ``stop_radius`` (>= 0)."""
        for name in ("v_max", "omega_max"):
            value = _number(self, name)
            if not value > 0:
                raise ParameterError(f"{name} must be > 0 (or omitted for no limit), got {value}")
        check_nonnegative(self, "stop_radius")
        if hasattr(self, "singular_radius"):
            check_nonnegative(self, "singular_radius")


def config_from_mapping(config_cls: type, params: Mapping[str, Any]) -> Any:
    """Build ``config_cls`` from a mapping, rejecting unknown keys with a "did you mean"."""
    known = [f.name for f in fields(config_cls) if f.init]
    for key in params:
        if key not in known:
            raise ParameterError(
                f"unknown parameter {key!r}{did_you_mean(key, known)}; allowed: {', '.join(known)}"
            )
    missing = [
        f.name
        for f in fields(config_cls)
        if f.init and f.default is MISSING and f.default_factory is MISSING and f.name not in params
    ]
    if missing:
        raise ParameterError(f"missing parameter(s): {', '.join(missing)}")
    try:
        return config_cls(**params)
    except ParameterError:
        raise
    except (TypeError, ValueError) as exc:
        raise ParameterError(str(exc)) from None

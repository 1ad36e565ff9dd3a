"""What every controller shares: parameter checks, the registry and the wrapper object.

A built-in controller is three parts (DESIGN.md): a frozen ``Config`` (validated in
``__post_init__``), a state (a small float array the compiled kernel owns) and a compiled
step. :class:`Controller` wraps them with ``reset()`` and ``__call__``; the simulator runs
the same compiled step inside its loop.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable, Mapping
from dataclasses import MISSING, dataclass, fields
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CONTROLLER_STATE_SIZE",
    "Controller",
    "ControllerSpec",
    "LimitsMixin",
    "ParameterError",
    "build_controller",
    "check_nonnegative",
    "check_positive",
    "config_from_mapping",
    "did_you_mean",
    "get_controller",
    "make_controller",
    "register",
    "registered",
]

#: Floats of per-robot controller state the compiled kernels may use.
CONTROLLER_STATE_SIZE = 16


class ParameterError(ValueError):
    """A parameter is unknown, missing or outside what it allows."""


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


class ConfigLike(Protocol):
    """A frozen controller configuration with ``pack()``."""

    def pack(self) -> NDArray[np.float64]: ...


@dataclass(frozen=True)
class ControllerSpec:
    """A registered controller: its name, config class and compiled-kernel id.

    A controller written in Python (or calling C through ctypes) has ``kind = -1`` and a
    ``factory(config)`` that returns a callable ``f(t, pose, goal) -> (v, omega)`` with a
    ``reset()``; the simulator runs it through its Python path.
    """

    name: str
    config_cls: type
    kind: int
    summary: str
    factory: Callable[[Any], Any] | None = None
    modes: tuple[str, ...] = ()


_REGISTRY: dict[str, ControllerSpec] = {}


def register(
    name: str,
    config_cls: type,
    kind: int,
    summary: str,
    factory: Callable[[Any], Any] | None = None,
    modes: tuple[str, ...] = (),
) -> ControllerSpec:
    """Register a controller under ``name``; a second registration of a name is an error.

    Compiled controllers give their kernel id ``kind >= 0``; Python-side ones give
    ``kind = -1`` and a ``factory``. ``modes`` names the mode codes the controller writes
    to the last float of its state (code ``i`` is ``modes[i]``).
    """
    if name in _REGISTRY:
        raise ValueError(f"controller {name!r} is already registered")
    if kind >= 0 and any(s.kind == kind for s in _REGISTRY.values()):
        raise ValueError(f"kernel id {kind} is already used")
    if (kind < 0) != (factory is not None):
        raise ValueError("a Python-side controller (kind -1) needs a factory, and only it")
    spec = ControllerSpec(name, config_cls, kind, summary, factory, tuple(modes))
    _REGISTRY[name] = spec
    return spec


def registered() -> dict[str, ControllerSpec]:
    """All registered controllers by name (a copy)."""
    return dict(_REGISTRY)


def get_controller(name: str) -> ControllerSpec:
    """Look up a registered controller, with a "did you mean" for a misspelt name."""
    try:
        return _REGISTRY[name]
    except KeyError:
        names = sorted(_REGISTRY)
        raise ParameterError(
            f"unknown controller type {name!r}{did_you_mean(name, names)}; "
            f"known: {', '.join(names)}"
        ) from None


def config_from_mapping(config_cls: type, params: Mapping[str, Any]) -> Any:
    """Build ``config_cls`` from a mapping, rejecting unknown keys with a "did you mean"."""
    known = [f.name for f in fields(config_cls)]
    for key in params:
        if key not in known:
            raise ParameterError(
                f"unknown parameter {key!r}{did_you_mean(key, known)}; allowed: {', '.join(known)}"
            )
    missing = [
        f.name
        for f in fields(config_cls)
        if f.default is MISSING and f.default_factory is MISSING and f.name not in params
    ]
    if missing:
        raise ParameterError(f"missing parameter(s): {', '.join(missing)}")
    try:
        return config_cls(**params)
    except ParameterError:
        raise
    except (TypeError, ValueError) as exc:
        raise ParameterError(str(exc)) from None


class Controller:
    """A built-in controller: a config, its compiled step, and its state.

    Calling it as ``controller(t, pose, goal, dt)`` returns ``(v, omega)`` and advances its
    state; ``reset()`` clears the state (never the gains).

    Examples
    --------
    >>> c = make_controller("cartesian", k_s=0.4, k_theta=0.5)
    >>> v, omega = c(0.0, [0.0, 0.0, 0.0], [1.0, 0.0], 0.01)
    >>> round(v, 3), omega
    (0.4, 0.0)
    """

    def __init__(self, spec: ControllerSpec, config: ConfigLike) -> None:
        self.spec = spec
        self.config = config
        self.params = np.ascontiguousarray(config.pack(), dtype=np.float64)
        self.state = np.zeros(CONTROLLER_STATE_SIZE)

    @property
    def name(self) -> str:
        """The registered name."""
        return self.spec.name

    def reset(self) -> None:
        """Clear the controller's state; the configuration is kept."""
        self.state[:] = 0.0

    def __call__(
        self,
        t: float,
        pose: ArrayLike,
        goal: ArrayLike,
        dt: float,
        obs: ArrayLike | None = None,
    ) -> tuple[float, float]:
        """Return the command ``(v [m/s], omega [rad/s])`` for ``pose`` and ``goal``.

        ``obs`` is an observation array (:mod:`diffdrive.observation`); none by default.
        """
        from ..observation import OBS_SIZE
        from .dispatch import control_step, goal_vector

        p = np.asarray(pose, dtype=float)
        o = np.zeros(OBS_SIZE) if obs is None else np.asarray(obs, dtype=float)
        return control_step(
            self.spec.kind, self.params, self.state, p[0], p[1], p[2], goal_vector(goal), t, dt, o
        )

    def __repr__(self) -> str:
        return f"Controller({self.spec.name!r}, {self.config!r})"


def make_controller(name: str, **params: Any) -> Any:
    """Build a registered controller by name with keyword parameters.

    Returns a :class:`Controller` for a compiled controller, or what the spec's factory
    builds (a callable with ``reset()``) for a Python-side one.
    """
    from . import dispatch  # noqa: F401  (registers the built-ins)

    return build_controller(get_controller(name), params)


def build_controller(spec: ControllerSpec, params: Mapping[str, Any] | Any) -> Any:
    """Build the controller of ``spec`` from a mapping of parameters or a config object."""
    config: Any
    if isinstance(params, spec.config_cls):
        config = params
    else:
        config = config_from_mapping(spec.config_cls, params)
    if spec.factory is not None:
        return spec.factory(config)
    return Controller(spec, config)

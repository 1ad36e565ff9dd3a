"""The registry of laws: name -> spec, open to users; built-ins registered on first lookup.

No law module imports this one at import time of a lower layer (sensors, world, kinematics).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from .params import ParameterError, config_from_mapping, did_you_mean

__all__ = [
    "ControllerSpec",
    "build_controller",
    "get_controller",
    "load_builtins",
    "make_controller",
    "register",
    "registered",
]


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
_BUILTINS_LOADED = False


def load_builtins() -> None:
    """Register the package's own laws (once): the compiled ones and the firmware's C twins."""
    global _BUILTINS_LOADED
    if _BUILTINS_LOADED:
        return
    _BUILTINS_LOADED = True
    from .controllers.dispatch import register_builtins
    from .embedded.sil import register_sil

    register_builtins()
    register_sil()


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
    """All registered controllers by name (a copy), the built-ins included."""
    load_builtins()
    return dict(_REGISTRY)


def get_controller(name: str) -> ControllerSpec:
    """Look up a registered controller, with a "did you mean" for a misspelt name."""
    load_builtins()
    try:
        return _REGISTRY[name]
    except KeyError:
        names = sorted(_REGISTRY)
        raise ParameterError(
            f"unknown controller type {name!r}{did_you_mean(name, names)}; "
            f"known: {', '.join(names)}"
        ) from None


def make_controller(name: str, **params: Any) -> Any:
    """Build a registered controller by name with keyword parameters.

    Returns a :class:`Controller` for a compiled controller, or what the spec's factory
    builds (a callable with ``reset()``) for a Python-side one.
    """
    load_builtins()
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
    from .controllers.base import Controller

    return Controller(spec, config)

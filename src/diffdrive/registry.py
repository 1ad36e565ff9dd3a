"""The registry of laws: name -> spec, open to users; built-ins registered on first lookup.

No law module imports this one at import time of a lower layer (sensors, world, kinematics).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from .law import Law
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


#: A registered law (the name the registry has always used for it).
ControllerSpec = Law


_REGISTRY: dict[str, ControllerSpec] = {}
_BUILTINS_LOADED = False
_BUILTIN_NAMES: set[str] = set()


def load_builtins() -> None:
    """Register the package's own laws (once): the compiled ones and the firmware's C twins."""
    global _BUILTINS_LOADED
    if _BUILTINS_LOADED:
        return
    _BUILTINS_LOADED = True
    from .behaviours.listings import register_listings
    from .controllers.dispatch import register_builtins
    from .embedded.sil import register_sil

    register_builtins()
    register_listings()
    register_sil()
    _BUILTIN_NAMES.update(_REGISTRY)


def register(law: Law, *, replace: bool = False) -> Law:
    """Register ``law`` under its name and return it.

    A second registration of a name is an error unless ``replace`` is true (for a user
    re-running a notebook cell); a built-in law is never replaced. The law's step must be
    compiled (``numba.njit``) with the one signature ``step(params, state, obs, dt) ->
    (v, omega, mode)``, or the law gives a ``factory`` that builds a Python-side controller.

    Examples
    --------
    See ``docs/examples/unicycle_pd.py`` for a law defined outside the package.
    """
    load_builtins()
    if not isinstance(law, Law):
        raise ParameterError(
            f"register() takes a diffdrive.law.Law, got {type(law).__name__}; "
            "declare the law with Law(name, config_cls, summary, step, state=..., modes=...)"
        )
    old = _REGISTRY.get(law.name)
    if old is not None and not (replace and law.name not in _BUILTIN_NAMES):
        raise ParameterError(f"a law named {law.name!r} is already registered")
    if not hasattr(law.config_cls, "__dataclass_fields__"):
        raise ParameterError(f"law {law.name!r}: config_cls must be a dataclass (use @declare)")
    _REGISTRY[law.name] = law
    return law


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
    """Build a registered law's controller by name with keyword parameters.

    Returns a :class:`~diffdrive.controllers.base.CompiledController` for a compiled law, or
    what the law's factory builds (a controller with ``reset()``) for a Python-side one.
    Every parameter is checked against the law's declaration; a wrong name or value is a
    :class:`~diffdrive.params.ParameterError` that says what is allowed.

    Examples
    --------
    >>> c = make_controller("cartesian", k_s=0.4, k_theta=0.5)
    >>> c.spec.name, c.config.k_s, c.config.k_theta
    ('cartesian', 0.4, 0.5)
    >>> from diffdrive.params import ParameterError
    >>> for bad in ({"name": "cartesain"}, {"name": "cartesian", "ks": 0.4},
    ...             {"name": "cartesian", "k_s": -1.0}):
    ...     try:
    ...         make_controller(**bad)
    ...     except ParameterError as e:
    ...         print(str(e).split(";")[0])
    unknown controller type 'cartesain' (did you mean 'cartesian'?)
    unknown parameter 'ks' (did you mean 'k_s'?)
    k_s must be > 0 [1/s], got -1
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
    from .controllers.base import CompiledController

    return CompiledController(spec, config)

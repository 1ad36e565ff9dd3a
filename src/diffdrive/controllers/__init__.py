"""Controllers: each a frozen config, a compiled step and a registry entry."""

from . import dispatch as _dispatch  # noqa: F401  (registers the built-ins)
from .base import (
    Controller,
    ParameterError,
    get_controller,
    make_controller,
    registered,
)
from .cartesian import CartesianConfig
from .constant import ConstantConfig

__all__ = [
    "CartesianConfig",
    "ConstantConfig",
    "Controller",
    "ParameterError",
    "get_controller",
    "make_controller",
    "registered",
]

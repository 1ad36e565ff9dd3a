"""Controllers: each a frozen config, a compiled step and a registry entry."""

from ..params import ParameterError
from ..registry import get_controller, make_controller, registered
from .base import CompiledController
from .cartesian import CartesianConfig
from .constant import ConstantConfig

__all__ = [
    "CartesianConfig",
    "CompiledController",
    "ConstantConfig",
    "ParameterError",
    "get_controller",
    "make_controller",
    "registered",
]

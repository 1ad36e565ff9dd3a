"""Obstacle-avoidance behaviours (thesis chapter 5 and beyond).

Go to goal, avoid, switching, blending, boundary following, VFH and Bug2: each a frozen
config, a compiled step and a registry entry, usable as ``controller.type`` in a scenario.
"""

from .boundary import BOUNDARY_MODES, BoundaryFollowingConfig, Bug2Config
from .dispatch import BEHAVIOUR_MODES, BEHAVIOURS, SAFE_BEHAVIOURS
from .laws import AvoidConfig, BlendingConfig, GoToGoalConfig, blending_sigma
from .switching import SWITCHING_MODES, SwitchingConfig
from .vfh import VFH_MODES, VFHConfig

__all__ = [
    "BEHAVIOURS",
    "BEHAVIOUR_MODES",
    "BOUNDARY_MODES",
    "SAFE_BEHAVIOURS",
    "SWITCHING_MODES",
    "VFH_MODES",
    "AvoidConfig",
    "BlendingConfig",
    "BoundaryFollowingConfig",
    "Bug2Config",
    "GoToGoalConfig",
    "SwitchingConfig",
    "VFHConfig",
    "blending_sigma",
]

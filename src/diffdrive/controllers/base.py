"""The wrapper object of a compiled controller: its config, compiled step and state.

A built-in controller is three parts (DESIGN.md): a frozen ``Config`` (validated in
``__post_init__``), a state (a small float array the compiled kernel owns) and a compiled
step. :class:`CompiledController` wraps them with ``reset()`` and ``__call__``; the simulator runs
the same compiled step inside its loop.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from ..law import Command, Law, Observation, state_size

__all__ = ["CONTROLLER_STATE_SIZE", "CompiledController", "ConfigLike"]

#: Floats of per-robot controller state the firmware's C twins keep (their Python side).
CONTROLLER_STATE_SIZE = 16


class ConfigLike(Protocol):
    """A frozen controller configuration with ``pack()``."""

    def pack(self) -> NDArray[np.float64]:
        """The parameters as the compiled step reads them."""
        ...


class CompiledController:
    """A compiled law with its configuration and state, in the one call convention.

    ``controller(obs) -> Command`` runs the law's compiled step once on an
    :class:`~diffdrive.law.Observation` and advances its state; ``reset()`` clears the state
    (never the gains). The simulator runs the same step inside its compiled loop.

    Examples
    --------
    >>> import numpy as np
    >>> from diffdrive.law import Observation
    >>> from diffdrive.registry import make_controller
    >>> c = make_controller("cartesian", k_s=0.4, k_theta=0.5)
    >>> cmd = c(Observation(0.0, 0.01, np.zeros(3), np.array([1.0, 0.0]), None))
    >>> round(cmd.v, 3), cmd.omega, cmd.mode
    (0.4, 0.0, 0)
    """

    observes = True

    def __init__(self, law: Law, config: ConfigLike) -> None:
        self.law = law
        self.config = config
        self.params = np.ascontiguousarray(config.pack(), dtype=np.float64)
        self.state = np.zeros(state_size(law))

    @property
    def spec(self) -> Law:
        """The law (its registry entry)."""
        return self.law

    @property
    def name(self) -> str:
        """The registered name."""
        return self.law.name

    @property
    def modes(self) -> tuple[str, ...]:
        """The law's mode names."""
        return self.law.modes

    def reset(self) -> None:
        """Clear the controller's state; the configuration is kept."""
        self.state[:] = 0.0

    def __call__(self, obs: Observation) -> Command:
        """The command for ``obs`` (one sample of the law's compiled step)."""
        if not isinstance(obs, Observation):
            raise TypeError(
                "a controller takes one Observation(t, dt, pose, goal, readings); "
                f"got {type(obs).__name__}"
            )
        v, w, mode = self.law.step(self.params, self.state, obs.array(), float(obs.dt))
        return Command(float(v), float(w), int(mode))

    def __repr__(self) -> str:
        return f"CompiledController({self.law.name!r}, {self.config!r})"

"""The wrapper object of a compiled controller: its config, compiled step and state.

A built-in controller is three parts (DESIGN.md): a frozen ``Config`` (validated in
``__post_init__``), a state (a small float array the compiled kernel owns) and a compiled
step. :class:`Controller` wraps them with ``reset()`` and ``__call__``; the simulator runs
the same compiled step inside its loop.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

if TYPE_CHECKING:
    from ..registry import ControllerSpec

__all__ = ["CONTROLLER_STATE_SIZE", "ConfigLike", "Controller"]

#: Floats of per-robot controller state the compiled kernels may use.
CONTROLLER_STATE_SIZE = 16


class ConfigLike(Protocol):
    """A frozen controller configuration with ``pack()``."""

    def pack(self) -> NDArray[np.float64]:
        """The parameters as the compiled step reads them."""
        ...


class Controller:
    """A built-in controller: a config, its compiled step, and its state.

    Calling it as ``controller(t, pose, goal, dt)`` returns ``(v, omega)`` and advances its
    state; ``reset()`` clears the state (never the gains).

    Examples
    --------
    >>> from diffdrive.registry import make_controller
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
        from ..observation import obs_size
        from .dispatch import control_step, goal_vector

        p = np.asarray(pose, dtype=float)
        o = np.zeros(obs_size(0)) if obs is None else np.asarray(obs, dtype=float)
        return control_step(
            self.spec.kind, self.params, self.state, p[0], p[1], p[2], goal_vector(goal), t, dt, o
        )

    def __repr__(self) -> str:
        return f"Controller({self.spec.name!r}, {self.config!r})"

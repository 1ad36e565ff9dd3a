"""A vector environment: N robots stepped by one compiled, parallel call.

:class:`DiffDriveVectorEnv` is a :class:`gymnasium.vector.VectorEnv` whose sub-environments
are rows of one state array, not Python objects. It autoresets as Gymnasium 1.x's
``AutoresetMode.NEXT_STEP`` defines it: the step after a sub-environment terminates or
truncates ignores its action, starts its next episode and returns that episode's first
observation with reward 0 and neither flag set. Sub-environment ``i`` after
``reset(seed=s)`` runs exactly the episodes of a single environment reset with seed
``s + i`` (as :class:`gymnasium.vector.SyncVectorEnv` seeds them), bit for bit.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from numpy.typing import NDArray

from .env import draw_base_key
from .task import Batch, RewardWeights, Task, build_task, check_actions

__all__ = ["DiffDriveVectorEnv", "GoToPoseVectorEnv", "NavigateVectorEnv"]


class DiffDriveVectorEnv(VectorEnv[NDArray[np.float32], NDArray[np.float32], NDArray[Any]]):
    """``num_envs`` robots of one task (see :class:`~diffdrive.gym.env.DiffDriveEnv`).

    Parameters
    ----------
    num_envs : int
        Number of robots, >= 1.
    kind, scenario, action_type, reward, render_mode, **options :
        As :class:`~diffdrive.gym.env.DiffDriveEnv`; ``render`` draws robot 0.
    """

    metadata: dict[str, Any] = {  # noqa: RUF012
        "render_modes": ["rgb_array"],
        "render_fps": 10,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }

    def __init__(
        self,
        num_envs: int = 1,
        kind: str = "gotopose",
        scenario: Any = None,
        action_type: str = "twist",
        reward: RewardWeights | dict[str, float] | None = None,
        render_mode: str | None = None,
        **options: Any,
    ) -> None:
        if isinstance(num_envs, bool) or not isinstance(num_envs, int | np.integer) or num_envs < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        if render_mode is not None and render_mode != "rgb_array":
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.task: Task = build_task(kind, scenario, action_type, reward, **options)
        self.num_envs = int(num_envs)
        self.render_mode = render_mode
        self._batch = Batch(self.task, self.num_envs)
        high = self.task.high
        self.single_observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.single_action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self.observation_space = gym.vector.utils.batch_space(
            self.single_observation_space, self.num_envs
        )
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.task.control_period)}
        self._autoreset = np.zeros(self.num_envs, dtype=np.bool_)
        self._all = np.ones(self.num_envs, dtype=np.bool_)
        self._started = False

    def reset(
        self,
        *,
        seed: int | list[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Start an episode of every robot (or of those in ``options["reset_mask"]``).

        ``seed``: an int ``s`` seeds robot ``i`` with ``s + i``; a list gives each robot's
        seed (``None`` for "next episode"); ``None`` starts every robot's next episode.
        """
        n = self.num_envs
        mask = self._all
        if options is not None and "reset_mask" in options:
            mask = np.asarray(options["reset_mask"])
            if mask.dtype != np.bool_ or mask.shape != (n,):
                raise ValueError(f"reset_mask must be a bool array of shape ({n},)")
            mask = mask.copy()
        if isinstance(seed, int | np.integer) and not isinstance(seed, bool):
            super().reset(seed=int(seed))
            seeds: list[int | None] = [int(seed) + i for i in range(n)]
        elif seed is None:
            seeds = [None] * n
        elif isinstance(seed, list | tuple):
            seeds = list(seed)
        else:
            raise ValueError(f"seed must be an int, a list of {n} seeds or None, got {seed!r}")
        if len(seeds) != n:
            raise ValueError(f"seed must be an int or a list of {n} seeds, got {len(seeds)}")
        b = self._batch
        for i in np.flatnonzero(mask):
            s = seeds[i]
            if s is not None or not self._started:
                rng, _ = seeding.np_random(s)
                b.bases[i] = draw_base_key(rng)
                b.episodes[i] = 0
            else:
                b.episodes[i] += 1
        self._started = True
        b.reset(mask)
        self._autoreset[mask] = False
        return b.obs.copy(), {}

    def step(
        self, actions: Any
    ) -> tuple[
        NDArray[np.float32],
        NDArray[np.float64],
        NDArray[np.bool_],
        NDArray[np.bool_],
        dict[str, Any],
    ]:
        """Step every robot one control period (next-step autoreset)."""
        if not self._started:
            raise gym.error.ResetNeeded("call reset() before step()")
        b = self._batch
        reset_now = self._autoreset
        b.step(check_actions(actions, (self.num_envs, 2)), reset_now)
        stepped = ~reset_now
        terms = {k: v for k, v in b.term_columns().items()}
        infos: dict[str, Any] = {
            "is_success": b.success.copy(),
            "_is_success": stepped,
            "collided": b.collided.copy(),
            "_collided": stepped,
            "reward_terms": {**terms, **{f"_{k}": stepped for k in terms}},
            "_reward_terms": stepped,
        }
        self._autoreset = b.terminated | b.truncated
        return b.obs.copy(), b.reward.copy(), b.terminated.copy(), b.truncated.copy(), infos

    def render(self) -> NDArray[np.uint8] | None:  # type: ignore[override]
        """Robot 0's frame (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            return None
        from ..plotting.env_frame import draw_env_frame

        return draw_env_frame(self._batch, 0)


class GoToPoseVectorEnv(DiffDriveVectorEnv):
    """``num_envs`` robots of ``diffdrive/GoToPose-v0``."""

    def __init__(self, num_envs: int = 1, **kwargs: Any) -> None:
        super().__init__(num_envs, "gotopose", **kwargs)


class NavigateVectorEnv(DiffDriveVectorEnv):
    """``num_envs`` robots of ``diffdrive/Navigate-v0``."""

    def __init__(self, num_envs: int = 1, **kwargs: Any) -> None:
        super().__init__(num_envs, "navigate", **kwargs)

"""Gymnasium environments on the compiled simulator (``pip install 'diffdrive[gym]'``).

Importing this package registers, with Gymnasium:

``diffdrive/GoToPose-v0``
    Drive to a pose in free space (:class:`~diffdrive.gym.env.GoToPoseEnv`).
``diffdrive/Navigate-v0``
    Reach a point through a random cluttered world per episode, with range readings in
    the observation (:class:`~diffdrive.gym.env.NavigateEnv`).

Both take ``scenario="worlds/maze"`` (any packaged name or scenario file) to run that
scenario instead of random episodes, and have a vector entry point that steps all robots
in one compiled call (:class:`~diffdrive.gym.vector.DiffDriveVectorEnv`)::

    import gymnasium as gym
    import diffdrive.gym  # registers the environments

    env = gym.make("diffdrive/Navigate-v0", scenario="worlds/maze")
    envs = gym.make_vec("diffdrive/GoToPose-v0", num_envs=1024)

``gym.make("diffdrive.gym:diffdrive/GoToPose-v0")`` imports this package itself. Nothing
is registered by ``import diffdrive``.
"""

from __future__ import annotations

try:
    import gymnasium
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise ImportError("diffdrive.gym needs Gymnasium: pip install 'diffdrive[gym]'") from exc

from .env import DiffDriveEnv, GoToPoseEnv, NavigateEnv
from .task import RewardWeights
from .vector import DiffDriveVectorEnv, GoToPoseVectorEnv, NavigateVectorEnv

__all__ = [
    "ENV_IDS",
    "DiffDriveEnv",
    "DiffDriveVectorEnv",
    "GoToPoseEnv",
    "GoToPoseVectorEnv",
    "NavigateEnv",
    "NavigateVectorEnv",
    "RewardWeights",
    "register_envs",
]

#: The environments this package registers.
ENV_IDS = ("diffdrive/GoToPose-v0", "diffdrive/Navigate-v0")


def register_envs() -> None:
    """Register the environments with Gymnasium (done on import; repeating it is harmless)."""
    entries = {
        "diffdrive/GoToPose-v0": ("GoToPoseEnv", "GoToPoseVectorEnv"),
        "diffdrive/Navigate-v0": ("NavigateEnv", "NavigateVectorEnv"),
    }
    for env_id, (single, vector) in entries.items():
        if env_id in gymnasium.registry:
            continue
        gymnasium.register(
            id=env_id,
            entry_point=f"diffdrive.gym.env:{single}",
            vector_entry_point=f"diffdrive.gym.vector:{vector}",
            nondeterministic=False,
        )


register_envs()

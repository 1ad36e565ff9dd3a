"""Gymnasium environments of one differential-drive robot: GoToPose and Navigate.

Both run the simulator's compiled plant through :mod:`diffdrive.gym.kernel` (a batch of
one robot), so an environment and the vector environment of the same options give the
same episodes bit for bit.

Actions
-------
``Box([-1, -1], [1, 1])``, float32. With ``action_type="twist"`` (default) an action is
``(v / v_max, omega / omega_max)``; with ``"wheels"`` it is the wheel speeds
``(left, right) / wheel_max``. The limits are the robot's: ``wheel_max`` is the steady wheel
speed at full supply (motor DC gain times supply voltage, 5.94 rad/s for the thesis robot),
``v_max = R wheel_max`` (0.113 m/s), ``omega_max = 2 R wheel_max / L`` (2.28 rad/s). Values
outside [-1, 1] are clipped; a twist that would ask a wheel for more than ``wheel_max`` is
scaled down as a whole, keeping its turn radius. An action is held for one control period
(the scenario's ``control_period``; 0.1 s by default), over ``control_period / dt`` plant steps.

Observations
------------
``Box``, float32, in this order (the pose is the true one, or the odometry estimate when
the scenario's ``simulation.feedback`` is ``odometry``):

0. ``distance`` to the goal [m];
1. ``cos``, 2. ``sin`` of the goal's bearing in the robot's frame;
3. ``cos``, 4. ``sin`` of the heading error ``theta_goal - theta`` (1, 0 when the goal has no
   heading);
5. ``v`` [m/s], 6. ``omega`` [rad/s]: the command being held (after the limits);
7. onwards, one column per range reading in sensor order: the range [m], capped at the
   sensor's maximum (the cap also stands for "nothing seen"); an ideal nearest-point sensor
   adds the ``cos`` and ``sin`` of the direction it points to.

Rewards
-------
The sum of named terms (:class:`~diffdrive.gym.task.RewardWeights`, each reported in
``info["reward_terms"]``): ``progress`` (potential-based: weight times the decrease of
distance plus weighted heading error), ``time`` (a constant cost per step), ``goal`` (on
reaching the goal) and ``collision`` (on touching an obstacle).

Episodes
--------
Terminated when the goal is reached (within ``goal_tolerance``, and ``heading_tolerance``
when the goal has a heading) or the robot's footprint touches an obstacle (``collided``);
truncated when the scenario's ``duration`` has passed. ``info`` holds ``is_success``,
``collided`` and ``reward_terms``. ``reset(seed=s)`` draws the robot's base key from the
environment's generator; episode ``e`` after it is fully determined by that key and ``e``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.error import ResetNeeded
from numpy.typing import NDArray

from .task import Batch, RewardWeights, Task, build_task, check_actions

__all__ = ["DiffDriveEnv", "GoToPoseEnv", "NavigateEnv", "draw_base_key"]


def draw_base_key(rng: np.random.Generator) -> np.uint64:
    """A robot's 64-bit base key, drawn from its environment's generator."""
    return np.uint64(rng.integers(0, 2**63 - 1, dtype=np.int64))


class DiffDriveEnv(gym.Env[NDArray[np.float32], NDArray[np.float32]]):
    """One robot on the compiled plant; see the module docstring for the spaces and rewards.

    Parameters
    ----------
    kind : {"gotopose", "navigate"}
        Free space to a pose, or a cluttered world to a point with range readings.
    scenario : Scenario or str, optional
        Take the robot, simulation settings, start, goal, obstacles and sensors from this
        scenario (a packaged name such as ``"worlds/maze"`` or a file path); without one,
        each episode is drawn at random.
    action_type : {"twist", "wheels"}
        What an action is.
    reward : mapping or RewardWeights, optional
        Reward weights (``progress``, ``heading``, ``time``, ``goal``, ``collision``).
    render_mode : {"rgb_array"} or None
        ``rgb_array``: :meth:`render` returns the frame as an ``(H, W, 3)`` uint8 array.
    **options
        Settings of the random episodes (see :class:`GoToPoseEnv`, :class:`NavigateEnv`).
    """

    metadata: dict[str, Any] = {"render_modes": ["rgb_array"], "render_fps": 10}  # noqa: RUF012

    def __init__(
        self,
        kind: str = "gotopose",
        scenario: Any = None,
        action_type: str = "twist",
        reward: RewardWeights | dict[str, float] | None = None,
        render_mode: str | None = None,
        **options: Any,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.task: Task = build_task(kind, scenario, action_type, reward, **options)
        self.render_mode = render_mode
        self.metadata = {**self.metadata, "render_fps": round(1.0 / self.task.control_period)}
        self._batch = Batch(self.task, 1)
        high = self.task.high
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self._no_reset = np.zeros(1, dtype=np.bool_)
        self._all = np.ones(1, dtype=np.bool_)
        self._started = False
        self._done = False

    @property
    def limits(self) -> tuple[float, float, float]:
        """``(v_max [m/s], omega_max [rad/s], wheel_max [rad/s])``: what action 1 means."""
        v, om, w = self.task.lim.tolist()
        return float(v), float(om), float(w)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Start an episode: the first after ``seed``, or the next one."""
        super().reset(seed=seed)
        b = self._batch
        if seed is not None or not self._started:
            b.bases[0] = draw_base_key(self.np_random)
            b.episodes[0] = 0
        else:
            b.episodes[0] += 1
        self._started = True
        self._done = False
        b.reset(self._all)
        return b.obs[0].copy(), {}

    def step(self, action: Any) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """Hold ``action`` for one control period."""
        if not self._started or self._done:
            raise ResetNeeded("the episode has ended (or not begun); call reset() first")
        b = self._batch
        b.step(check_actions(action, (1, 2)), self._no_reset)
        term, trunc = bool(b.terminated[0]), bool(b.truncated[0])
        self._done = term or trunc
        info = {
            "is_success": bool(b.success[0]),
            "collided": bool(b.collided[0]),
            "reward_terms": {k: float(v[0]) for k, v in b.term_columns().items()},
        }
        return b.obs[0].copy(), float(b.reward[0]), term, trunc, info

    @property
    def pose(self) -> NDArray[np.float64]:
        """The robot's true pose ``[x, y, theta]`` [m, m, rad]."""
        return self._batch.st[0, :3].copy()

    @property
    def goal(self) -> NDArray[np.float64]:
        """The episode's goal ``[x, y, theta, has_theta]``."""
        return self._batch.goals[0].copy()

    def render(self) -> NDArray[np.uint8] | None:
        """The current frame as an ``(H, W, 3)`` uint8 array (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode='rgb_array'")
            return None
        from ..plotting.env_frame import draw_env_frame

        return draw_env_frame(self._batch, 0)


class GoToPoseEnv(DiffDriveEnv):
    """``diffdrive/GoToPose-v0``: drive to a pose in free space.

    Each episode starts at the origin with a random heading; the goal is at a random
    distance in ``goal_distance`` [m] and bearing, with a random heading (``goal_heading``).
    Other options: ``goal_tolerance`` [m] (0.05), ``heading_tolerance`` [rad] (0.3),
    ``duration`` [s] (30), ``dt`` [s] plant step (0.1; exact arc integration, collisions
    checked after each step),
    ``control_period`` [s] (0.1). With ``scenario=...`` the episode is that scenario's
    (without obstacles).
    """

    def __init__(
        self,
        scenario: Any = None,
        action_type: str = "twist",
        reward: RewardWeights | dict[str, float] | None = None,
        render_mode: str | None = None,
        **options: Any,
    ) -> None:
        super().__init__("gotopose", scenario, action_type, reward, render_mode, **options)


class NavigateEnv(DiffDriveEnv):
    """``diffdrive/Navigate-v0``: reach a point through clutter, seeing it with range readings.

    Each episode draws its own world: an ``arena`` [m] (2 m square) walled in, with
    ``n_obstacles`` (8) discs of radius in ``obstacle_radius`` [m] (0.05-0.15), the start and
    the goal at least ``min_goal_distance`` [m] (1.0) apart, and a way between them kept
    ``clearance`` [m] (0.05) wider than the robot. The robot carries ``n_readings`` (16)
    single-ray range sensors in a ring, reading up to ``range_max`` [m] (1.0) with 3 mm
    noise. Other options as :class:`GoToPoseEnv` (``duration`` 60 s). With ``scenario=...``
    (``"worlds/maze"``), the scenario's world, start, goal and sensors (a 16-beam ring if it
    has none).
    """

    def __init__(
        self,
        scenario: Any = None,
        action_type: str = "twist",
        reward: RewardWeights | dict[str, float] | None = None,
        render_mode: str | None = None,
        **options: Any,
    ) -> None:
        super().__init__("navigate", scenario, action_type, reward, render_mode, **options)

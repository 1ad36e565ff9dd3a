"""Step the simulated robot from outside: PWM in, encoder edges and pose out.

For hardware-in-the-loop runs an emulated microcontroller (or anything else) drives the
motors: each call to :meth:`PlantStepper.step` applies the given PWM duties for one plant
step ``dt`` through the same compiled dynamic plant the simulator uses, and returns the
encoder edges that step produced. One model, whoever closes the loop.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ..law import goal_vector
from ..observation import obs_size
from ..params import ParameterError
from ..robot import Robot
from ..world.world import WorldArrays
from . import kernel as K
from .config import Faults, SimConfig
from .scenario import Scenario
from .simulate import pack_params, run_key, trajectory_from_state
from .trajectory import Trajectory

__all__ = ["PlantStepper"]


class PlantStepper:
    """The dynamic plant of one robot, advanced one step at a time by external PWM.

    Parameters
    ----------
    robot : Robot
        Must use the dynamic model.
    start : sequence of float
        ``[x, y, theta]`` [m, m, rad].
    dt : float
        Plant step [s].
    faults : Faults, optional
        Injected faults (seeded by ``seed``).
    seed : int
        Seed of the noise.

    Examples
    --------
    >>> st = PlantStepper(Robot(model="dynamic"), (0.0, 0.0, 0.0), dt=0.001)
    >>> edges = [st.step(255, 255) for _ in range(2000)]
    >>> bool(st.pose[0] > 0.0), sum(e[0] for e in edges) > 0
    (True, True)
    """

    def __init__(
        self,
        robot: Robot,
        start: tuple[float, float, float] | list[float] = (0.0, 0.0, 0.0),
        *,
        dt: float = 0.001,
        faults: Faults | None = None,
        seed: int = 0,
        goal_tolerance: float = 0.01,
        heading_tolerance: float | None = None,
    ) -> None:
        if robot.model != "dynamic":
            raise ParameterError("PlantStepper needs robot.model = 'dynamic' (PWM drives it)")
        from ..controllers.wheel_pi import FirmwarePIConfig

        # the firmware wheel-loop mode makes the plant apply the held PWM as it is
        robot = Robot(**{**robot.__dict__, "wheel_loop": FirmwarePIConfig()})
        sc = Scenario(
            lambda t, p, g: (0.0, 0.0),
            start=tuple(start),
            goal=(0.0, 0.0),
            robot=robot,
            sim=SimConfig(
                dt=dt,
                seed=seed,
                goal_tolerance=goal_tolerance,
                heading_tolerance=heading_tolerance,
            ),
            faults=faults or Faults(),
        )
        self.dt = dt
        self._p = pack_params(sc)
        self._st = np.zeros(K.STATE_SIZE)
        K.init_state(self._st, np.asarray(sc.start, dtype=float))
        self._key = run_key(seed)
        self._k = 0
        self._events = np.zeros((K.MAX_EVENTS, 3))
        self._obs = np.zeros(obs_size(0))

    def step(self, pwm_left: float, pwm_right: float) -> tuple[int, int]:
        """Apply signed PWM duties (-255..255) for one step; return the encoder edges.

        The edges are as the encoders report them: unsigned on single-channel encoders.
        """
        st = self._st
        st[K.S_PWL] = max(-255.0, min(255.0, float(pwm_left)))
        st[K.S_PWR] = max(-255.0, min(255.0, float(pwm_right)))
        nl, nr = st[K.S_NL], st[K.S_NR]
        K.plant_step(st, self._p, self._k, self._key)
        self._k += 1
        return int(st[K.S_NL] - nl), int(st[K.S_NR] - nr)

    def hold_wheel(self, side: int) -> None:
        """Stop wheel ``side`` (0 left, 1 right) dead, as a blocked wheel: call after a step."""
        if side not in (0, 1):
            raise ParameterError(f"side must be 0 (left) or 1 (right), got {side!r}")
        self._st[K.S_WL + side] = 0.0

    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return float(self._st[K.S_T])

    @property
    def pose(self) -> NDArray[np.float64]:
        """True pose ``[x, y, theta]``."""
        return self._st[K.S_X : K.S_TH + 1].copy()

    @property
    def wheel_speed(self) -> NDArray[np.float64]:
        """Wheel speeds ``(left, right)`` [rad/s]."""
        return self._st[K.S_WL : K.S_WR + 1].copy()

    @property
    def path_length(self) -> float:
        """Distance driven [m]."""
        return float(self._st[K.S_PATH])

    # ---- what the simulator's loop does around the plant step, for an outside controller
    def observe(
        self,
        odometry: tuple[float, ...],
        command: tuple[float, ...],
        mode: int,
        pwm: tuple[int, int] | None = None,
    ) -> None:
        """Note what the controller holds: its odometry pose (world frame), command, mode.

        A change of mode is an event ``(t, from, to)`` as in the simulator's runs; ``pwm``
        (the duties the controller set, before any roughness of the plant) replaces the
        applied duties in the record.
        """
        st = self._st
        st[K.S_XO], st[K.S_YO], st[K.S_THO] = (float(v) for v in odometry[:3])
        st[K.S_V], st[K.S_OM] = float(command[0]), float(command[1])
        K.note_mode(st, self._events, float(st[K.S_T]), float(mode))
        if pwm is not None:
            st[K.S_PWL], st[K.S_PWR] = float(pwm[0]), float(pwm[1])

    def check(self, world: WorldArrays | None, goal: tuple[float, ...]) -> str:
        """The simulator's collision and goal tests after a step; returns the run's status.

        ``world``: the obstacles' arrays (``None``: free space). The footprint touching an
        obstacle ends the run ``"collided"``; the goal test is the simulator's (position
        within the goal tolerance, heading within the heading tolerance for a pose goal)
        and records the first time it holds. Returns ``"collided"`` or ``"running"``.
        """
        st, p = self._st, self._p
        if world is not None:
            clearance = K.world_clearance(world, st[K.S_X], st[K.S_Y]) - p[K.P_RADIUS]
            st[K.S_MINCLR] = min(st[K.S_MINCLR], clearance)
            if clearance <= 0.0:
                st[K.S_STATUS] = K.STATUS_COLLIDED
                return "collided"
        K.check_goal(st, p, goal_vector(goal))
        return "running"

    def record(self, rec: np.ndarray, row: int) -> int:
        """Write the state as the simulator records it into ``rec[row]``; the next row."""
        if row < rec.shape[0]:
            K.record_row(self._st, rec, row, self._obs)
            row += 1
        return row

    def trajectory(
        self,
        rec: np.ndarray,
        row: int,
        *,
        goal: tuple[float, ...],
        seed: int,
        name: str,
        mode_names: tuple[str, ...],
    ) -> Trajectory:
        """End the run here as the simulator ends a run and return its trajectory.

        The status is ``"collided"`` after a contact, else ``"goal"`` if the goal test held at
        some step, else ``"timeout"``; a last row is recorded if the last step was not.
        """
        rows = int(K.finish(self._st, self._k, self._k, rec, row, self._obs))
        return trajectory_from_state(
            self._st, rec, rows, self._events, goal=goal, seed=seed, name=name,
            mode_names=mode_names,
        )  # fmt: skip

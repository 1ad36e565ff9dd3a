"""The result of a run: a frozen record of what happened, with export and a lazy plot."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..angles import wrap_to_pi
from ..files import atomic_target, atomic_write_text
from .kernel import REC_COLUMNS

__all__ = ["Trajectory", "atomic_write_text"]


def _frozen(a: NDArray[Any]) -> NDArray[Any]:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Trajectory:
    """What one run recorded.

    Arrays have one row per recorded sample (``time`` [s]); poses are ``(n, 3)``
    ``x`` [m], ``y`` [m], ``theta`` [rad] (unwrapped); ``command`` is ``(n, 2)`` ``v`` [m/s],
    ``omega`` [rad/s]; ``wheel_speed`` ``(n, 2)`` ``(left, right)`` [rad/s]; ``pwm``
    ``(n, 2)`` signed duty; ``mode`` ``(n,)`` the controller's mode code; ``ranges``
    ``(n, k)`` the range readings [m] of the k sensors (``inf``: nothing seen).

    ``status`` is ``"goal"``, ``"collided"``, ``"timeout"`` or ``"invalid"`` (the controller
    returned a non-finite command). Goal reached, collision and timeout are fields, never
    exceptions.
    """

    time: NDArray[np.float64]
    pose: NDArray[np.float64]
    pose_odom: NDArray[np.float64]
    command: NDArray[np.float64]
    wheel_speed: NDArray[np.float64]
    pwm: NDArray[np.float64]
    mode: NDArray[np.float64]
    events: tuple[tuple[float, int, int], ...]
    status: str
    time_to_goal: float | None
    path_length: float
    min_clearance: float | None
    final_pose: tuple[float, float, float]
    final_pose_odom: tuple[float, float, float]
    goal: tuple[float, ...]
    seed: int
    scenario: str
    mode_names: tuple[str, ...] = ()
    ranges: NDArray[np.float64] | None = None

    @classmethod
    def from_record(
        cls,
        rec: NDArray[np.float64],
        *,
        events: NDArray[np.float64],
        n_events: int,
        **fields: Any,
    ) -> Trajectory:
        """Build from the kernel's record array (columns ``REC_COLUMNS``)."""
        ev = tuple(
            (float(e[0]), int(e[1]), int(e[2])) for e in events[: min(n_events, len(events))]
        )
        return cls(
            time=_frozen(rec[:, 0]),
            pose=_frozen(rec[:, 1:4]),
            pose_odom=_frozen(rec[:, 4:7]),
            command=_frozen(rec[:, 7:9]),
            wheel_speed=_frozen(rec[:, 9:11]),
            pwm=_frozen(rec[:, 11:13]),
            mode=_frozen(rec[:, 13]),
            events=ev,
            ranges=_frozen(rec[:, len(REC_COLUMNS) :]),
            **fields,
        )

    # ---- derived ---------------------------------------------------------------------
    @property
    def reached_goal(self) -> bool:
        """Whether the goal was reached (within the tolerances) at some time."""
        return self.time_to_goal is not None

    @property
    def collided(self) -> bool:
        """Whether the footprint touched an obstacle."""
        return self.status == "collided"

    def mode_name(self, code: float) -> str:
        """The name of a mode code (``"mode N"`` when the controller names none)."""
        i = int(code)
        return self.mode_names[i] if 0 <= i < len(self.mode_names) else f"mode {i}"

    @property
    def mode_switches(self) -> int:
        """How many times the controller changed mode."""
        return len(self.events)

    @property
    def final_distance(self) -> float:
        """Distance from the final true position to the goal [m]."""
        return math.hypot(self.goal[0] - self.final_pose[0], self.goal[1] - self.final_pose[1])

    @property
    def odometry_error(self) -> float:
        """Distance between the final true and odometry positions [m]."""
        return math.hypot(
            self.final_pose[0] - self.final_pose_odom[0],
            self.final_pose[1] - self.final_pose_odom[1],
        )

    def summary(self) -> dict[str, Any]:
        """A JSON-ready summary (the keys of ``summary.json``)."""
        fp = self.final_pose
        return {
            "scenario": self.scenario,
            "status": self.status,
            "reached_goal": self.reached_goal,
            "time_to_goal": self.time_to_goal,
            "final_pose": [fp[0], fp[1], float(wrap_to_pi(fp[2]))],
            "final_pose_odom": [
                self.final_pose_odom[0],
                self.final_pose_odom[1],
                float(wrap_to_pi(self.final_pose_odom[2])),
            ],
            "final_distance": self.final_distance,
            "odometry_error": self.odometry_error,
            "path_length": self.path_length,
            "min_clearance": self.min_clearance,
            "collided": self.collided,
            "mode_switches": self.mode_switches,
            "events": [
                {"t": t, "from": self.mode_name(a), "to": self.mode_name(b)}
                for t, a, b in self.events
            ],
            "duration": float(self.time[-1]) if len(self.time) else 0.0,
            "goal": list(self.goal),
            "seed": self.seed,
        }

    # ---- export ----------------------------------------------------------------------
    @property
    def columns(self) -> tuple[str, ...]:
        """Names of the columns of :meth:`to_array` (and of the CSV)."""
        n = 0 if self.ranges is None else self.ranges.shape[1]
        return REC_COLUMNS + tuple(f"range_{i}" for i in range(n))

    def to_array(self) -> NDArray[np.float64]:
        """All recorded columns as one array (columns :attr:`columns`)."""
        parts = [
            self.time,
            self.pose,
            self.pose_odom,
            self.command,
            self.wheel_speed,
            self.pwm,
            self.mode,
        ]
        if self.ranges is not None and self.ranges.shape[1]:
            parts.append(self.ranges)
        return np.column_stack(parts)

    def to_csv(self, path: str | os.PathLike[str]) -> Path:
        """Write the recorded samples as CSV with a header row; returns the path."""
        lines = [",".join(self.columns)]
        lines.extend(",".join(f"{v:.9g}" for v in row) for row in self.to_array())
        return atomic_write_text(path, "\n".join(lines) + "\n")

    def to_npz(self, path: str | os.PathLike[str]) -> Path:
        """Write the arrays and the summary to a compressed ``.npz``; returns the path."""
        target = Path(path)
        with atomic_target(target) as tmp:
            np.savez_compressed(
                tmp,
                columns=np.array(self.columns),
                data=self.to_array(),
                events=np.array(self.events, dtype=float).reshape(-1, 3),
                summary=np.array(json.dumps(self.summary())),
            )
        return target

    def plot(self, ax: Any = None, **kwargs: Any) -> Any:
        """Draw the path (true and odometry) and the goal; returns the matplotlib Axes.

        Pass ``world=`` to draw the obstacles too.
        """
        from ..plotting.trajectory import plot_trajectory

        return plot_trajectory(self, ax=ax, **kwargs)

    def __repr__(self) -> str:
        ttg = "never" if self.time_to_goal is None else f"{self.time_to_goal:.3f} s"
        return (
            f"Trajectory({self.scenario!r}, {len(self.time)} samples, status={self.status}, "
            f"goal reached {ttg}, final pose {tuple(round(v, 4) for v in self.final_pose)})"
        )

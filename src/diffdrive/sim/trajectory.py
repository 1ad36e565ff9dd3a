"""The result of a run: a frozen record of what happened, with export and a lazy plot."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, overload

import numpy as np
from numpy.typing import NDArray

from ..angles import wrap_to_pi
from ..estimation.filters import COV_INDEX as _COV_INDEX
from ..estimation.filters import EST_COLUMNS as _EST_COLUMNS
from ..files import atomic_target, atomic_write_text
from .kernel import REC_COLUMNS

__all__ = ["Trajectory", "TrajectorySequence", "atomic_write_text"]


def _frozen(a: NDArray[Any]) -> NDArray[Any]:
    """``a`` read-only and owning its data.

    A view (a column of a record, even an empty one) is copied, so that a trajectory never
    keeps a whole record, or a whole batch's, alive.
    """
    if a.base is not None or not a.flags.c_contiguous:
        a = np.array(a, order="C")
    a.setflags(write=False)
    return a


#: The trajectory's fields in the kernel's record: the column (or columns) each one holds.
_RECORD_FIELDS: tuple[tuple[str, int | slice], ...] = (
    ("time", 0),
    ("pose", slice(1, 4)),
    ("pose_odom", slice(4, 7)),
    ("command", slice(7, 9)),
    ("wheel_speed", slice(9, 11)),
    ("pwm", slice(11, 13)),
    ("mode", 13),
    ("ranges", slice(len(REC_COLUMNS), None)),
)


def record_columns(rec: NDArray[np.float64]) -> dict[str, NDArray[np.float64]]:
    """The record ``(rows, w)``, or a stack of records ``(n, rows, w)``, split into fields.

    Each field is a read-only contiguous copy of its columns. Split once for a stack, run
    ``i``'s fields are the views ``[i]`` of those copies (a batch's unrecorded runs share them:
    two rows each).
    """
    return {name: _frozen(rec[..., cols]) for name, cols in _RECORD_FIELDS}


def _show_figures_inline() -> None:
    """In a running IPython kernel, display matplotlib Figures as PNG (once per session).

    Our figures are made without pyplot, so the inline backend never registers them; this
    registers a PNG formatter for :class:`matplotlib.figure.Figure` with the kernel itself,
    which needs no backend to be chosen. Outside IPython it does nothing.
    """
    import sys

    ipython_module = sys.modules.get("IPython")
    if ipython_module is None:
        return
    shell = ipython_module.get_ipython()
    if shell is None:
        return
    from matplotlib.figure import Figure

    formatter = shell.display_formatter.formatters["image/png"]
    if Figure in formatter.type_printers:  # already shown (pyplot's inline backend, or us)
        return

    def png(fig: Any) -> bytes:
        import io

        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=100, bbox_inches="tight")
        return buf.getvalue()

    formatter.for_type(Figure, png)


@dataclass(frozen=True, eq=False)
class Trajectory:
    """What one run recorded.

    Arrays have one row per recorded sample (``time`` [s]); poses are ``(n, 3)``
    ``x`` [m], ``y`` [m], ``theta`` [rad] (unwrapped); ``command`` is ``(n, 2)`` ``v`` [m/s],
    ``omega`` [rad/s]; ``wheel_speed`` ``(n, 2)`` ``(left, right)`` [rad/s]; ``pwm``
    ``(n, 2)`` signed duty; ``mode`` ``(n,)`` the controller's mode code; ``ranges``
    ``(n, k)`` the range readings [m] of the k sensors (``inf``: nothing seen). With a pose
    filter (:mod:`diffdrive.estimation`): ``estimate`` ``(n, 3)``, its ``covariance``
    ``(n, 3, 3)``, and the sample's normalised innovation squared ``nis`` with its degrees of
    freedom ``nis_dof`` ``(n,)``; all ``None`` without one.

    ``status`` is ``"goal"``, ``"collided"``, ``"timeout"`` or ``"invalid"`` (the controller
    returned a non-finite command). Goal reached, collision and timeout are fields, never
    exceptions.

    Examples
    --------
    Driving straight at ``v = 0.1`` m/s for 2 s, recorded every 0.5 s: five samples, both ends
    included, with ``x = v t``; the goal 5 m away is not reached, which is a status:

    >>> from diffdrive.controllers import make_controller
    >>> from diffdrive.sim import Scenario, SimConfig, simulate
    >>> sim = SimConfig(duration=2.0, record_dt=0.5)
    >>> traj = simulate(Scenario(make_controller("constant", v=0.1), goal=(5.0, 0.0), sim=sim))
    >>> traj.time.tolist()
    [0.0, 0.5, 1.0, 1.5, 2.0]
    >>> traj.pose[:, 0].round(3).tolist()
    [0.0, 0.05, 0.1, 0.15, 0.2]
    >>> traj.status, traj.reached_goal, round(traj.summary()["final_distance"], 3)
    ('timeout', False, 4.8)
    >>> traj.pose.flags.writeable
    False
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
    estimate: NDArray[np.float64] | None = None
    covariance: NDArray[np.float64] | None = None
    nis: NDArray[np.float64] | None = None
    nis_dof: NDArray[np.float64] | None = None

    @classmethod
    def from_record(
        cls,
        rec: NDArray[np.float64],
        *,
        events: NDArray[np.float64],
        n_events: int,
        estimate: NDArray[np.float64] | None = None,
        **fields: Any,
    ) -> Trajectory:
        """Build from the kernel's record array (columns ``REC_COLUMNS``).

        ``estimate``: the filter's record (columns ``estimation.filters.EST_COLUMNS``), if any.
        """
        return cls.from_columns(
            record_columns(rec), events=events, n_events=n_events, estimate=estimate, **fields
        )

    @classmethod
    def from_columns(
        cls,
        columns: dict[str, NDArray[np.float64]],
        *,
        events: NDArray[np.float64],
        n_events: int,
        estimate: NDArray[np.float64] | None = None,
        **fields: Any,
    ) -> Trajectory:
        """Build from a record already split into read-only fields (:func:`record_columns`)."""
        if estimate is not None:
            e = estimate
            cov = np.empty((len(e), 3, 3))
            for (i, j), col in zip(_COV_INDEX, range(3, 9), strict=True):
                cov[:, i, j] = e[:, col]
                cov[:, j, i] = e[:, col]
            fields.update(
                estimate=_frozen(e[:, 0:3]),
                covariance=_frozen(cov),
                nis=_frozen(e[:, 9]),
                nis_dof=_frozen(e[:, 10]),
            )
        ev = tuple(
            (float(e[0]), int(e[1]), int(e[2])) for e in events[: min(n_events, len(events))]
        )
        c = columns
        return cls(
            time=c["time"],
            pose=c["pose"],
            pose_odom=c["pose_odom"],
            command=c["command"],
            wheel_speed=c["wheel_speed"],
            pwm=c["pwm"],
            mode=c["mode"],
            events=ev,
            ranges=c["ranges"],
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
    def estimate_error(self) -> float | None:
        """Distance between the final true and estimated positions [m] (``None``: no filter)."""
        if self.estimate is None or not len(self.estimate):
            return None
        e = self.estimate[-1]
        return math.hypot(self.final_pose[0] - e[0], self.final_pose[1] - e[1])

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
            "estimate_error": self.estimate_error,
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
        est = _EST_COLUMNS if self.estimate is not None else ()
        return REC_COLUMNS + tuple(f"range_{i}" for i in range(n)) + est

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
        if self.estimate is not None:
            assert self.covariance is not None
            assert self.nis is not None
            assert self.nis_dof is not None
            cov = [self.covariance[:, i, j] for i, j in _COV_INDEX]
            parts += [self.estimate, *cov, self.nis, self.nis_dof]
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
        """Draw the path (true and odometry), the start and the goal.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Where to draw; a new Figure (not attached to pyplot) when omitted.
        **kwargs
            Passed to :func:`diffdrive.plotting.trajectory.plot_trajectory`: ``world=`` draws
            the obstacles too, ``odometry=False`` leaves out the estimate.

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn on (its first Axes is the path), so that a notebook shows it
            inline as the value of a cell.
        """
        from ..plotting.trajectory import plot_trajectory

        fig = plot_trajectory(self, ax=ax, **kwargs).figure
        _show_figures_inline()
        return fig

    def animate(self, scenario: Any = None, **kwargs: Any) -> Any:
        """An animation of the run that plays inline in Jupyter.

        Parameters
        ----------
        scenario : Scenario, optional
            The scenario this trajectory was run from, so that its obstacles, sensor beams
            and robot are drawn; without it the default robot moves in an empty world.
        **kwargs
            ``kind`` (``"video"`` or ``"jshtml"``), ``fps``, ``max_frames``, ``size`` [in],
            ``dpi``: see :func:`diffdrive.plotting.animate.inline`.

        Returns
        -------
        diffdrive.plotting.animate.InlineAnimation
            An HTML5 video when ffmpeg is installed, else matplotlib's JavaScript player;
            the notebook shows it as the value of a cell, with no backend to choose.

        Examples
        --------
        >>> from diffdrive.controllers import make_controller
        >>> from diffdrive.sim import Scenario, simulate
        >>> sc = Scenario(make_controller("cartesian", k_s=0.4, k_theta=0.5), goal=(0.5, 0.2))
        >>> simulate(sc).animate(sc, kind="jshtml", max_frames=3, size=1.0, dpi=40).frames
        3
        """
        from ..plotting.animate import inline

        return inline(self, scenario, **kwargs)

    def _repr_html_(self) -> str:
        """A compact summary table for Jupyter."""
        import html

        def num(v: float | None, unit: str, digits: int = 4) -> str:
            return "—" if v is None else f"{v:.{digits}g} {unit}".strip()

        fp = self.final_pose
        duration = float(self.time[-1]) if len(self.time) else 0.0
        rows = [
            ("status", self.status),
            ("time to goal", "never" if self.time_to_goal is None else num(self.time_to_goal, "s")),
            ("final pose", f"({fp[0]:.4g} m, {fp[1]:.4g} m, {float(wrap_to_pi(fp[2])):.4g} rad)"),
            ("distance to goal", num(self.final_distance, "m")),
            ("path length", num(self.path_length, "m")),
            ("least clearance", num(self.min_clearance, "m")),
            ("odometry error", num(self.odometry_error, "m")),
            ("mode switches", str(self.mode_switches)),
            ("samples", f"{len(self.time)} over {num(duration, 's')}"),
        ]
        body = "".join(
            f"<tr><th style='text-align:left'>{html.escape(k)}</th>"
            f"<td style='text-align:left'>{html.escape(v)}</td></tr>"
            for k, v in rows
        )
        return (
            f"<table class='diffdrive-trajectory'><caption style='text-align:left'>"
            f"<b>Trajectory</b> {html.escape(self.scenario)}</caption>{body}</table>"
        )

    def __repr__(self) -> str:
        ttg = "never" if self.time_to_goal is None else f"{self.time_to_goal:.3f} s"
        return (
            f"Trajectory({self.scenario!r}, {len(self.time)} samples, status={self.status}, "
            f"goal reached {ttg}, final pose {tuple(round(v, 4) for v in self.final_pose)})"
        )


class TrajectorySequence(Sequence[Trajectory]):
    """A sequence of runs whose trajectories are made when asked for (a batch's results).

    ``seq[i]`` (negative ``i`` counts from the end) and iteration give
    :class:`Trajectory` objects; a slice gives a list of them. A subclass says how many runs
    there are (``__len__``) and how run ``i`` in ``0 .. len - 1`` is made (``_trajectory``).
    """

    def __len__(self) -> int:
        raise NotImplementedError

    def _trajectory(self, i: int) -> Trajectory:
        raise NotImplementedError

    @overload
    def __getitem__(self, i: int) -> Trajectory: ...
    @overload
    def __getitem__(self, i: slice) -> list[Trajectory]: ...
    def __getitem__(self, i: int | slice) -> Trajectory | list[Trajectory]:
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
            raise TypeError(f"run indices are integers or slices, not {type(i).__name__}")
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"run {i} of a batch of {n}")
        return self._trajectory(int(i) % n)

    def __iter__(self) -> Iterator[Trajectory]:
        for i in range(len(self)):
            yield self._trajectory(i)

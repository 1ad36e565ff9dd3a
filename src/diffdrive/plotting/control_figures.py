"""Figures of the Chapter 4 simulations: Figs 4.16-4.20, 4.24-4.29.

Figs 4.16-4.19 are one sweep of the cartesian law drawn four ways (the path in the plane,
``x(t)``, ``y(t)``, ``theta(t)``), Figs 4.24-4.27 the same for the posture law, Fig 4.29 the
square path, and Figs 4.20 and 4.28 the simulated hardware runs (true path, odometry path and
the ideal kinematic path together). Positions are drawn in centimetres, as in the thesis.

Every function takes finished :class:`~diffdrive.sim.Trajectory` objects and returns a
:class:`matplotlib.figure.Figure` built without pyplot, so it works headless; matplotlib is
imported only when a figure is drawn. The analysis figures (4.3-4.6, 4.9-4.12) live in
:mod:`diffdrive.plotting.analysis_figures`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from ..sim.trajectory import Trajectory

__all__ = [
    "FIGURES",
    "fig_4_16",
    "fig_4_17",
    "fig_4_18",
    "fig_4_19",
    "fig_4_20",
    "fig_4_24",
    "fig_4_25",
    "fig_4_26",
    "fig_4_27",
    "fig_4_28",
    "fig_4_29",
    "hardware_run_figure",
    "sweep_path_figure",
    "sweep_time_figure",
]

_CM = 100.0  # centimetres per metre
_COMPONENTS = {"x": (0, "x [cm]", _CM), "y": (1, "y [cm]", _CM), "theta": (2, "theta [rad]", 1.0)}


def _figure(width: float = 6.4, height: float = 4.8) -> tuple[Any, Any]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    ax = fig.add_subplot()
    ax.grid(True, alpha=0.3)
    return fig, ax


def _check_labels(trajectories: Sequence[Trajectory], labels: Sequence[str]) -> None:
    if len(trajectories) != len(labels):
        raise ValueError(f"got {len(trajectories)} trajectories but {len(labels)} labels")
    if not trajectories:
        raise ValueError("at least one trajectory is needed")


def _goal_marker(ax: Any, goal: Sequence[float]) -> None:
    gx, gy = goal[0] * _CM, goal[1] * _CM
    ax.plot(gx, gy, "*", color="k", ms=12, label="goal", zorder=5)
    if len(goal) > 2:  # an arrow for the goal heading
        ax.annotate(
            "",
            xy=(gx + 8.0 * math.cos(goal[2]), gy + 8.0 * math.sin(goal[2])),
            xytext=(gx, gy),
            arrowprops={"arrowstyle": "->", "color": "k"},
        )


def sweep_path_figure(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    title: str,
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Paths in the plane of a gain sweep, one curve per run, positions in cm.

    Parameters
    ----------
    trajectories : sequence of Trajectory
        The runs (same start and goal).
    labels : sequence of str
        Legend entry of each run, e.g. ``"k_s = 0.1"``.
    title : str
        Figure title.
    listing : sequence of Trajectory, optional
        The thesis listing's own runs of the same gains, drawn dashed in each run's colour.

    Returns
    -------
    matplotlib.figure.Figure
    """
    _check_labels(trajectories, labels)
    if listing is not None and len(listing) != len(trajectories):
        raise ValueError("listing: one run per trajectory")
    fig, ax = _figure()
    for i, (traj, label) in enumerate(zip(trajectories, labels, strict=True)):
        (line,) = ax.plot(traj.pose[:, 0] * _CM, traj.pose[:, 1] * _CM, label=label)
        if listing is not None:
            ref = listing[i]
            ax.plot(
                ref.pose[:, 0] * _CM,
                ref.pose[:, 1] * _CM,
                ls="--",
                lw=1.0,
                color=line.get_color(),
                label="listing" if i == 0 else None,
            )
    ax.plot(trajectories[0].pose[0, 0] * _CM, trajectories[0].pose[0, 1] * _CM, "o", color="k")
    _goal_marker(ax, trajectories[0].goal)
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("y [cm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title)
    ax.legend(loc="best", fontsize="small")
    return fig


def sweep_time_figure(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    component: str,
    title: str,
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """One pose component against time for each run of a sweep.

    Parameters
    ----------
    trajectories : sequence of Trajectory
        The runs.
    labels : sequence of str
        Legend entry of each run.
    component : {"x", "y", "theta"}
        What to draw: ``x`` and ``y`` in cm, ``theta`` (unwrapped) in rad.
    title : str
        Figure title.
    listing : sequence of Trajectory, optional
        The thesis listing's own runs of the same gains, drawn dashed in each run's colour.

    Returns
    -------
    matplotlib.figure.Figure
    """
    _check_labels(trajectories, labels)
    if component not in _COMPONENTS:
        raise ValueError(f"component must be one of {sorted(_COMPONENTS)}, got {component!r}")
    if listing is not None and len(listing) != len(trajectories):
        raise ValueError("listing: one run per trajectory")
    col, ylabel, scale = _COMPONENTS[component]
    fig, ax = _figure(6.4, 4.0)
    for i, (traj, label) in enumerate(zip(trajectories, labels, strict=True)):
        (line,) = ax.plot(traj.time, traj.pose[:, col] * scale, label=label)
        if listing is not None:
            ref = listing[i]
            ax.plot(
                ref.time,
                ref.pose[:, col] * scale,
                ls="--",
                lw=1.0,
                color=line.get_color(),
                label="listing" if i == 0 else None,
            )
    goal = trajectories[0].goal
    if col < len(goal):
        ax.axhline(goal[col] * scale, color="k", ls=":", lw=1, label="goal")
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="best", fontsize="small")
    return fig


def fig_4_16(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Fig 4.16: cartesian stabilisation, paths for the four distance gains (and listing A.4's)."""
    return sweep_path_figure(trajectories, labels, "Cartesian stabilisation: path", listing)


def fig_4_17(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Fig 4.17: cartesian stabilisation, ``x(t)``."""
    return sweep_time_figure(trajectories, labels, "x", "Cartesian stabilisation: x(t)", listing)


def fig_4_18(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Fig 4.18: cartesian stabilisation, ``y(t)``."""
    return sweep_time_figure(trajectories, labels, "y", "Cartesian stabilisation: y(t)", listing)


def fig_4_19(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Fig 4.19: cartesian stabilisation, ``theta(t)``."""
    return sweep_time_figure(
        trajectories, labels, "theta", "Cartesian stabilisation: theta(t)", listing
    )


def fig_4_24(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Fig 4.24: posture stabilisation, paths for the four distance gains (and listing A.5's)."""
    return sweep_path_figure(trajectories, labels, "Posture stabilisation: path", listing)


def fig_4_25(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Fig 4.25: posture stabilisation, ``x(t)``."""
    return sweep_time_figure(trajectories, labels, "x", "Posture stabilisation: x(t)", listing)


def fig_4_26(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Fig 4.26: posture stabilisation, ``y(t)`` (the thesis captions it "y vs x")."""
    return sweep_time_figure(trajectories, labels, "y", "Posture stabilisation: y(t)", listing)


def fig_4_27(
    trajectories: Sequence[Trajectory],
    labels: Sequence[str],
    listing: Sequence[Trajectory] | None = None,
) -> Any:
    """Fig 4.27: posture stabilisation, ``theta(t)``."""
    return sweep_time_figure(
        trajectories, labels, "theta", "Posture stabilisation: theta(t)", listing
    )


def fig_4_29(trajectory: Trajectory, waypoints: Sequence[Sequence[float]], lookahead: float) -> Any:
    """Fig 4.29: the square path, its waypoints and their look-ahead circles.

    Parameters
    ----------
    trajectory : Trajectory
        The path-tracking run.
    waypoints : sequence of [x, y]
        The waypoints [m], in order.
    lookahead : float
        Look-ahead distance [m]; a circle of this radius is drawn round each waypoint.

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.patches import Circle

    pts = np.asarray(waypoints, dtype=float).reshape(-1, 2) * _CM
    start = trajectory.pose[0, :2] * _CM
    fig, ax = _figure(5.6, 5.6)
    ax.plot(
        np.r_[start[0], pts[:, 0]], np.r_[start[1], pts[:, 1]], color="0.6", ls="--", label="square"
    )
    ax.plot(trajectory.pose[:, 0] * _CM, trajectory.pose[:, 1] * _CM, color="C0", label="robot")
    for i, (wx, wy) in enumerate(pts):
        ax.add_patch(Circle((wx, wy), lookahead * _CM, fill=False, color="C1", lw=0.8))
        ax.annotate(str(i + 1), (wx, wy), textcoords="offset points", xytext=(6, 6))
    ax.plot(pts[:, 0], pts[:, 1], "s", color="C1", label=f"waypoints, look-ahead {lookahead:g} m")
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("y [cm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("Path tracking: the square")
    ax.legend(loc="center", fontsize="small")
    return fig


def hardware_run_figure(
    trajectory: Trajectory, ideal: Trajectory, *, stop_radius: float, title: str
) -> Any:
    """A simulated hardware run: true path, odometry path and the ideal kinematic path.

    Parameters
    ----------
    trajectory : Trajectory
        The run on the dynamic model with odometry feedback.
    ideal : Trajectory
        The same controller on the kinematic model with the true pose fed back.
    stop_radius : float
        The firmware's stop radius [m], drawn round the goal.
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
        With the final odometry error annotated.
    """
    from matplotlib.patches import Circle

    fig, ax = _figure()
    ax.plot(ideal.pose[:, 0] * _CM, ideal.pose[:, 1] * _CM, color="0.5", ls=":", label="ideal")
    ax.plot(trajectory.pose[:, 0] * _CM, trajectory.pose[:, 1] * _CM, color="C0", label="true")
    ax.plot(
        trajectory.pose_odom[:, 0] * _CM,
        trajectory.pose_odom[:, 1] * _CM,
        color="C1",
        ls="--",
        label="odometry",
    )
    _goal_marker(ax, trajectory.goal)
    ax.add_patch(
        Circle(
            (trajectory.goal[0] * _CM, trajectory.goal[1] * _CM),
            stop_radius * _CM,
            fill=False,
            color="k",
            lw=0.8,
            ls="--",
        )
    )
    true_end = np.asarray(trajectory.final_pose[:2]) * _CM
    odom_end = np.asarray(trajectory.final_pose_odom[:2]) * _CM
    ax.plot(*true_end, "o", color="C0")
    ax.plot(*odom_end, "o", color="C1")
    ax.annotate(
        f"final odometry error {trajectory.odometry_error * _CM:.1f} cm",
        xy=tuple(true_end),
        xytext=(-150, -40),
        textcoords="offset points",
        arrowprops={"arrowstyle": "->", "color": "0.3"},
        fontsize="small",
    )
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("y [cm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize="small")
    return fig


def fig_4_20(trajectory: Trajectory, ideal: Trajectory, *, stop_radius: float = 0.04) -> Any:
    """Fig 4.20: the cartesian hardware run, simulated."""
    return hardware_run_figure(
        trajectory, ideal, stop_radius=stop_radius, title="Cartesian run on the robot (simulated)"
    )


def fig_4_28(trajectory: Trajectory, ideal: Trajectory, *, stop_radius: float = 0.04) -> Any:
    """Fig 4.28: the posture hardware run, simulated."""
    return hardware_run_figure(
        trajectory, ideal, stop_radius=stop_radius, title="Posture run on the robot (simulated)"
    )


#: Thesis figure number -> function.
FIGURES: dict[str, Callable[..., Any]] = {
    "4.16": fig_4_16,
    "4.17": fig_4_17,
    "4.18": fig_4_18,
    "4.19": fig_4_19,
    "4.20": fig_4_20,
    "4.24": fig_4_24,
    "4.25": fig_4_25,
    "4.26": fig_4_26,
    "4.27": fig_4_27,
    "4.28": fig_4_28,
    "4.29": fig_4_29,
}

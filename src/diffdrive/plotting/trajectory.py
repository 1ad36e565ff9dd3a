"""Figures of one run: the path in the plane, true and odometry."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from ..sim.trajectory import Trajectory

__all__ = ["new_figure", "plot_trajectory", "save_figure"]


def new_figure(width: float = 6.0, height: float = 5.0) -> Any:
    """A matplotlib Figure not attached to any GUI (safe without a display)."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def save_figure(fig: Any, path: Any, **kwargs: Any) -> None:
    """Save ``fig`` to ``path`` (format from the suffix), 120 dpi by default."""
    kwargs.setdefault("dpi", 120)
    fig.savefig(path, **kwargs)


def plot_trajectory(traj: Trajectory, ax: Any = None, *, odometry: bool = True) -> Any:
    """Draw a run's true path, its odometry estimate, the start and the goal.

    Returns the Axes (a new Figure's when ``ax`` is None).
    """
    if ax is None:
        ax = new_figure().add_subplot()
    ax.plot(traj.pose[:, 0], traj.pose[:, 1], color="C0", label="true path")
    if odometry:
        ax.plot(traj.pose_odom[:, 0], traj.pose_odom[:, 1], color="C1", ls="--", label="odometry")
    ax.plot(traj.pose[0, 0], traj.pose[0, 1], "o", color="k", label="start")
    ax.plot(traj.goal[0], traj.goal[1], "*", color="C3", ms=12, label="goal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize="small")
    ax.set_title(f"{traj.scenario}: {traj.status}")
    return ax

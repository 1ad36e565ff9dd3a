"""Figures of one run: the path in the plane, true and odometry."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # pragma: no cover
    from ..sim.trajectory import Trajectory

__all__ = ["draw_world", "new_figure", "plot_trajectory", "save_figure"]


def new_figure(width: float = 6.0, height: float = 5.0) -> Any:
    """A matplotlib Figure not attached to any GUI (safe without a display)."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def save_figure(fig: Any, path: Any, **kwargs: Any) -> Path:
    """Save ``fig`` to ``path`` (format from the suffix), 120 dpi by default.

    The file is written under a temporary name and renamed, so it is never half-written.
    """
    from ..files import atomic_target

    target = Path(path)
    kwargs.setdefault("dpi", 120)
    kwargs.setdefault("format", target.suffix.lstrip(".") or "png")
    if kwargs["format"] in ("svg", "pdf", "png"):  # no date stamp: the same figure, same bytes
        kwargs.setdefault("metadata", {"Date": None} if kwargs["format"] != "png" else {})
    import matplotlib

    with atomic_target(target) as tmp, matplotlib.rc_context({"svg.hashsalt": "diffdrive"}):
        fig.savefig(tmp, **kwargs)  # fixed element ids above
    return target


def draw_world(ax: Any, world: Any, *, color: str = "0.25") -> None:
    """Draw a world's segments (polygon edges, walls) and discs on ``ax``."""
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle, Polygon

    arrays = world.arrays
    if arrays.segments.shape[0]:
        segs = arrays.segments.reshape(-1, 2, 2)
        ax.add_collection(LineCollection(segs, colors=color, linewidths=2.0, label="obstacles"))
    offsets = arrays.poly_offsets
    for k in range(len(offsets) - 1):
        pts = arrays.poly_vertices[offsets[k] : offsets[k + 1]]
        ax.add_patch(Polygon(pts, closed=True, facecolor=color, alpha=0.25, edgecolor="none"))
    for cx, cy, r in arrays.circles:
        ax.add_patch(Circle((cx, cy), r, facecolor=color, alpha=0.35, edgecolor=color))


def plot_trajectory(
    traj: Trajectory, ax: Any = None, *, odometry: bool = True, world: Any = None
) -> Any:
    """Draw a run's true path, its odometry estimate, the start, the goal and the obstacles.

    Returns the Axes (a new Figure's when ``ax`` is None).
    """
    if ax is None:
        ax = new_figure().add_subplot()
    if world is not None:
        draw_world(ax, world)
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

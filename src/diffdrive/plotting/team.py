"""Figures and animations of a team run: every robot in its own colour, with its trail.

The paths of all robots in one figure (:func:`plot_team`), and an animation
(:func:`animate_team`) whose frames show the world, each robot's trail so far, its body disc
(its footprint radius) and heading in its colour, and the time. Colours cycle through
matplotlib's ``tab10`` and, beyond ten robots, a ``turbo`` colour map.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from ..files import atomic_target
from .animate import _check_options, _freeze_background, _writer, frame_indices
from .trajectory import draw_world, new_figure

__all__ = ["animate_team", "plot_team", "robot_colours"]


def robot_colours(n: int) -> list[Any]:
    """``n`` distinct colours: ``tab10`` up to ten robots, ``turbo`` beyond."""
    from matplotlib import colormaps

    if n <= 10:
        return [colormaps["tab10"](i) for i in range(n)]
    cmap = colormaps["turbo"]
    return [cmap(0.05 + 0.9 * i / max(1, n - 1)) for i in range(n)]


def _limits(team: Any, result: Any) -> tuple[float, float, float, float]:
    xs = np.concatenate([tr.pose[:, 0] for tr in result.trajectories])
    ys = np.concatenate([tr.pose[:, 1] for tr in result.trajectories])
    r = max(sc.robot.footprint_radius for sc in team.members)
    lo_x, hi_x, lo_y, hi_y = xs.min() - r, xs.max() + r, ys.min() - r, ys.max() + r
    bounds = team.members[0].bounds
    if bounds is not None:
        lo_x, lo_y = min(lo_x, bounds[0]), min(lo_y, bounds[1])
        hi_x, hi_y = max(hi_x, bounds[2]), max(hi_y, bounds[3])
    pad = 0.05 * max(hi_x - lo_x, hi_y - lo_y, 0.1)
    return lo_x - pad, hi_x + pad, lo_y - pad, hi_y + pad


def plot_team(result: Any, ax: Any = None, *, legend: bool = True) -> Any:
    """Draw every robot's path, start and goal in its colour over the world; return the axes."""
    from matplotlib.patches import Circle

    team = result.team
    if ax is None:
        ax = new_figure().add_subplot()
    draw_world(ax, team.members[0].world)
    colours = robot_colours(team.size)
    for name, tr, sc, c in zip(team.names, result.trajectories, team.members, colours, strict=True):
        ax.plot(tr.pose[:, 0], tr.pose[:, 1], color=c, lw=1.2, label=name)
        x, y = tr.final_pose[:2]
        ax.add_patch(Circle((x, y), sc.robot.footprint_radius, facecolor=c, alpha=0.35))
        ax.plot(*sc.start[:2], "o", color=c, ms=4)
        ax.plot(*sc.goal[:2], "*", color=c, ms=9, mec="k", mew=0.4)
    x0, x1, y0, y1 = _limits(team, result)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(team.name)
    if legend and team.size <= 12:
        ax.legend(fontsize="x-small", loc="best")
    return ax


def animate_team(
    team: Any,
    out_path: str | os.PathLike[str],
    *,
    fps: int = 20,
    max_frames: int = 300,
    size: float = 4.0,
    dpi: int = 80,
    result: Any = None,
) -> Path:
    """Run a team (unless ``result`` is given) and write its animation (``.gif`` / ``.mp4``).

    Frames are evenly spaced samples of the recorded rows (every robot's rows share their
    times until it stops; a stopped robot stays at its last pose).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle

    from ..multi import simulate_team

    path = Path(out_path)
    _check_options(fps, max_frames, size, dpi)
    writer = _writer(path, fps)
    if result is None:
        result = simulate_team(team)
    trs = result.trajectories
    times = max((tr.time for tr in trs), key=len)
    idx = frame_indices(len(times), max_frames)
    fig = Figure(figsize=(size, size), dpi=dpi, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    draw_world(ax, team.members[0].world)
    colours = robot_colours(team.size)
    x0, x1, y0, y1 = _limits(team, result)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_title(team.name, fontsize="small")
    for sc, c in zip(team.members, colours, strict=True):
        ax.plot(*sc.goal[:2], "*", color=c, ms=7, mec="k", mew=0.3)
    trails, bodies, heads = [], [], []
    for sc, c in zip(team.members, colours, strict=True):
        (trail,) = ax.plot([], [], color=c, lw=1.0, alpha=0.8)
        body = Circle(sc.start[:2], sc.robot.footprint_radius, facecolor=c, edgecolor="k", lw=0.4)
        ax.add_patch(body)
        (head,) = ax.plot([], [], color="k", lw=0.8)
        trails.append(trail)
        bodies.append(body)
        heads.append(head)
    clock = ax.text(0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize="small")
    moving = [*trails, *bodies, *heads, clock]
    _freeze_background(fig, ax, moving)
    with atomic_target(path) as tmp, writer.saving(fig, str(tmp), dpi):
        for i in idx:
            t = times[i]
            for tr, sc, trail, body, head in zip(
                trs, team.members, trails, bodies, heads, strict=True
            ):
                k = min(int(np.searchsorted(tr.time, t, side="right")) - 1, len(tr.time) - 1)
                k = max(k, 0)
                x, y, th = tr.pose[k]
                trail.set_data(tr.pose[: k + 1, 0], tr.pose[: k + 1, 1])
                body.set_center((x, y))
                r = sc.robot.footprint_radius
                head.set_data([x, x + r * np.cos(th)], [y, y + r * np.sin(th)])
            clock.set_text(f"t = {t:.1f} s")
            writer.grab_frame()
    return path

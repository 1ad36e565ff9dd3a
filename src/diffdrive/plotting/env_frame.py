"""One frame of a Gymnasium environment's robot, as an RGB array (matplotlib Agg)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .trajectory import draw_world, new_figure

__all__ = ["draw_env_frame"]

#: Frame size [inches] and resolution [dpi]: 480 x 480 pixels.
_SIZE, _DPI = 4.0, 120


def draw_env_frame(batch: Any, i: int) -> NDArray[np.uint8]:
    """Draw robot ``i`` of an environment's batch: world, footprint, heading, goal, beams.

    Parameters
    ----------
    batch : diffdrive.gym.task.Batch
        The environment's robots.
    i : int
        Which robot.

    Returns
    -------
    ndarray of uint8, shape (480, 480, 3)
        The frame.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.patches import Circle

    task = batch.task
    x, y, th = (float(v) for v in batch.st[i, :3])
    goal = batch.goals[i]
    radius = float(task.scenario.robot.footprint_radius)
    fig = new_figure(_SIZE, _SIZE)
    canvas = FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    world = batch.world(i)
    if world is not None:
        draw_world(ax, world)
    ax.add_patch(Circle((x, y), radius, facecolor="tab:blue", alpha=0.4, edgecolor="tab:blue"))
    ax.plot([x, x + radius * math.cos(th)], [y, y + radius * math.sin(th)], color="tab:blue")
    ax.plot([goal[0]], [goal[1]], marker="*", markersize=12, color="tab:green")
    if goal[3] != 0.0:
        ax.annotate(
            "",
            xy=(goal[0] + 2 * radius * math.cos(goal[2]), goal[1] + 2 * radius * math.sin(goal[2])),
            xytext=(goal[0], goal[1]),
            arrowprops={"arrowstyle": "->", "color": "tab:green"},
        )
    c, s = math.cos(th), math.sin(th)
    for k, row in enumerate(task.sensors):
        r = float(batch.buf[i, 1 + 5 * k])
        angle = float(batch.buf[i, 2 + 5 * k])
        if not math.isfinite(r):
            continue
        ox, oy = x + c * row[1] - s * row[2], y + s * row[1] + c * row[2]
        ax.plot(
            [ox, ox + r * math.cos(th + angle)],
            [oy, oy + r * math.sin(th + angle)],
            color="tab:red",
            linewidth=0.6,
            alpha=0.7,
        )
    if world is not None and world.bounds is not None:
        b = world.bounds
        pad = 0.05 * max(b[2] - b[0], b[3] - b[1])
        ax.set_xlim(b[0] - pad, b[2] + pad)
        ax.set_ylim(b[1] - pad, b[3] + pad)
    else:
        span = max(abs(goal[0] - x), abs(goal[1] - y), 0.2) + 3 * radius
        cx, cy = 0.5 * (x + goal[0]), 0.5 * (y + goal[1])
        ax.set_xlim(cx - span, cx + span)
        ax.set_ylim(cy - span, cy + span)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.set_dpi(_DPI)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].copy()

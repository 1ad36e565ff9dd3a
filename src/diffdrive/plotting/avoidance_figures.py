"""Figures of the Chapter 5 runs: Figs 5.4, 5.6, 5.7, 5.9 and the comparison table.

Every function takes finished runs (or numbers) and returns a
:class:`matplotlib.figure.Figure` built without pyplot, so it works headless; matplotlib is
imported only when a figure is drawn. Positions are drawn in centimetres, as in the thesis.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .trajectory import new_figure

if TYPE_CHECKING:  # pragma: no cover
    from ..sim.trajectory import Trajectory

__all__ = ["compare_table_figure", "mode_path_figure", "sigma_figure"]

_MODE_COLOURS = ("C0", "C3", "C2", "C4")


def _draw_world_cm(ax: Any, world: Any) -> None:
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle

    arrays = world.arrays
    if arrays.segments.shape[0]:
        segs = arrays.segments.reshape(-1, 2, 2) * 100.0
        ax.add_collection(LineCollection(segs, colors="0.2", linewidths=2.5))
    for cx, cy, r in arrays.circles:
        ax.add_patch(Circle((cx * 100, cy * 100), r * 100, facecolor="0.6", edgecolor="0.2"))


def mode_path_figure(
    runs: Sequence[tuple[str, Trajectory]],
    world: Any,
    *,
    title: str,
    mode_names: Sequence[str] = (),
) -> Any:
    """The xy paths of ``runs`` (label, trajectory) over ``world``, in cm.

    With ``mode_names``, the first run is drawn coloured by its mode (one colour per mode).
    """
    fig = new_figure(6.0, 5.5)
    ax = fig.add_subplot()
    _draw_world_cm(ax, world)
    for k, (label, traj) in enumerate(runs):
        xy = traj.pose[:, :2] * 100.0
        if k == 0 and mode_names:
            mode = traj.mode.astype(int)
            for m, name in enumerate(mode_names):
                sel = np.where(mode == m, xy[:, 1], np.nan)
                if np.isfinite(sel).any():
                    ax.plot(
                        xy[:, 0], sel, color=_MODE_COLOURS[m % 4], lw=2.0, label=f"{label}: {name}"
                    )
        else:
            ax.plot(xy[:, 0], xy[:, 1], lw=1.3, ls="--" if k else "-", label=label)
    first = runs[0][1]
    ax.plot(first.pose[0, 0] * 100, first.pose[0, 1] * 100, "ko", label="start")
    ax.plot(first.goal[0] * 100, first.goal[1] * 100, "*", color="C3", ms=13, label="goal")
    ax.set_xlabel("x [cm]")
    ax.set_ylabel("y [cm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right", fontsize="small")
    ax.set_title(title)
    return fig


def sigma_figure(gamma_per_cm: float = 0.5, d_max_cm: float = 15.0) -> Any:
    """Fig 5.6: the blending function ``sigma(d_o) = 1 - exp(-gamma d_o)`` against ``d_o``."""
    fig = new_figure(6.0, 4.0)
    ax = fig.add_subplot()
    d = np.linspace(0.0, d_max_cm, 300)
    ax.plot(d, 1.0 - np.exp(-gamma_per_cm * d), lw=2.0, label=f"gamma = {gamma_per_cm} /cm")
    ax.axvline(1.0 / gamma_per_cm, color="0.5", ls=":", label="d_o = 1 / gamma")
    ax.axhline(1.0 - np.exp(-1.0), color="0.5", ls="--", lw=0.8)
    ax.set_xlabel("d_o [cm]")
    ax.set_ylabel("sigma(d_o)")
    ax.set_ylim(0.0, 1.05)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="lower right")
    ax.set_title("Blending function sigma(d_o) = 1 - exp(-gamma d_o)")
    return fig


def compare_table_figure(rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> Any:
    """The comparison table drawn as a figure, goal-reached rows tinted green, collisions red."""
    fig = new_figure(12.0, 0.32 * (len(rows) + 2))
    ax = fig.add_subplot()
    ax.axis("off")

    def cell(v: Any) -> str:
        if v is None:
            return ""
        if isinstance(v, bool):
            return "yes" if v else "no"
        return str(v)

    text = [[cell(r[c]) for c in columns] for r in rows]
    colours = [
        [
            "#f6c9c9" if r["collided"] else "#d4efd4" if r["reached_goal"] else "white"
            for _ in columns
        ]
        for r in rows
    ]
    table = ax.table(
        cellText=text,
        colLabels=[c.replace("_", " ") for c in columns],
        cellColours=colours,
        loc="center",
    )
    table.auto_set_font_size(False)
    table.set_fontsize(7)
    table.scale(1.0, 1.15)
    return fig

"""Writing a team run: one trajectory file per robot, the team's summary and figure.

One CSV per robot (``robots/<name>.csv``) rather than one file with a robot column: each
robot's record has its own columns (its number of range readings, its law's modes) and its
own length (a robot that stops early records no more rows), and every single-robot tool
(:meth:`~diffdrive.sim.Trajectory.to_csv`'s readers, ``diffdrive compare``) reads one robot
per file as it is.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from ..files import atomic_write_text
from ..scenarios.guard import safe_folder_name

__all__ = ["write_team_run"]


def _clean(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def write_team_run(result: Any, out: Path, *, plot: bool = True) -> list[Path]:
    """Write ``robots/<name>.csv`` per robot, ``summary.json`` and ``trajectory.png``."""
    written = []
    (out / "robots").mkdir(parents=True, exist_ok=True)
    for name, tr in zip(result.team.names, result.trajectories, strict=True):
        written.append(tr.to_csv(out / "robots" / f"{safe_folder_name(name)}.csv"))
    summary = result.summary()
    summary["contact_log"] = [
        {"t": float(t), "robots": [result.team.names[int(i)], result.team.names[int(j)]]}
        for t, i, j in result.contacts
    ]
    text = json.dumps(_clean(summary), indent=2, allow_nan=False) + "\n"
    written.append(atomic_write_text(out / "summary.json", text))
    if plot:
        from ..plotting.team import plot_team
        from ..plotting.trajectory import save_figure

        ax = plot_team(result)
        written.append(save_figure(ax.figure, out / "trajectory.png"))
    return written

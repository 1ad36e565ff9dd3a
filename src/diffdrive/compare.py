"""Every behaviour on every packaged world: the comparison table (``diffdrive compare``).

:func:`run_compare` runs each registered behaviour (:data:`~diffdrive.behaviours.BEHAVIOURS`,
default parameters) on each world of :data:`COMPARE_WORLDS` with the default robot
(footprint radius 0.06 m; the thesis scenarios' own 2 cm disc stands for the listings' point
robot) and the world's sensors and simulation settings, and writes ``compare.csv`` and
``compare.md``. The columns are :data:`COLUMNS`: whether the goal was reached, the time to
it, the path length, the smallest clearance between the footprint and an obstacle, whether
it collided, the mode switches and the heading reversals (sign changes of the commanded turn
rate, ignoring rates below :data:`REVERSAL_DEADBAND`; a measure of oscillation).

:func:`clutter_world` makes seeded random clutter that always leaves a free path, and
:func:`has_free_path` checks one on a grid.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "COLUMNS",
    "COMPARE_WORLDS",
    "REVERSAL_DEADBAND",
    "clutter_world",
    "compare_scenarios",
    "has_free_path",
    "heading_reversals",
    "run_compare",
    "trajectory_row",
]

#: Packaged worlds of the comparison.
COMPARE_WORLDS = (
    "thesis/fig5.4",
    "thesis/fig5.9",
    "worlds/u_trap",
    "worlds/corridor",
    "worlds/maze",
    "worlds/clutter",
)

#: Columns of ``compare.csv`` (and of the rows :func:`run_compare` returns).
COLUMNS = (
    "world",
    "behaviour",
    "reached_goal",
    "time_to_goal",
    "path_length",
    "min_clearance",
    "collided",
    "mode_switches",
    "heading_reversals",
    "status",
)

#: Turn rates [rad/s] smaller than this do not count towards a heading reversal.
REVERSAL_DEADBAND = 0.05


def heading_reversals(omega: NDArray[np.float64], deadband: float = REVERSAL_DEADBAND) -> int:
    """Sign changes of ``omega``, skipping samples with ``|omega| <= deadband``.

    Examples
    --------
    >>> heading_reversals(np.array([0.3, 0.01, -0.2, -0.4, 0.5, 0.0]))
    2
    """
    w = np.asarray(omega, dtype=float)
    s = np.sign(w[np.abs(w) > deadband])
    return int(np.count_nonzero(s[1:] != s[:-1]))


def _segment_distance(
    p: NDArray[np.float64], a: NDArray[np.float64], b: NDArray[np.float64]
) -> float:
    ab = b - a
    t = min(max(float((p - a) @ ab) / float(ab @ ab), 0.0), 1.0)
    q = p - (a + t * ab)
    return math.hypot(float(q[0]), float(q[1]))


def clutter_world(
    seed: int,
    *,
    length: float = 2.0,
    width: float = 1.2,
    count: int = 12,
    radius_range: tuple[float, float] = (0.05, 0.12),
    clearance: float = 0.1,
) -> dict[str, Any]:
    """Seeded random round clutter between a start and a goal, with a free path kept.

    A random path is drawn first: the start ``(0, 0)``, two waypoints at a third and two
    thirds of ``length`` with random ``y``, and the goal ``(length, 0)``. Discs of random
    radius are then placed uniformly in ``[0.25, length - 0.25] x [-width/2, width/2]``,
    rejecting any that come within ``clearance`` of the path (or overlap another disc), so a
    robot of footprint radius below ``clearance`` always has a way through. The world is
    bounded ``0.3`` m beyond the region.

    Returns
    -------
    dict
        ``obstacles`` (circle specs), ``bounds``, ``start`` ``[0, 0, 0]``, ``goal``
        ``[length, 0]`` and ``path`` (the kept path's vertices).

    Examples
    --------
    >>> w = clutter_world(3, count=5)
    >>> len(w["obstacles"]), w["goal"]
    (5, [2.0, 0.0])
    """
    rng = np.random.default_rng(seed)
    half = 0.5 * width
    path = np.array(
        [
            [0.0, 0.0],
            [length / 3.0, rng.uniform(-0.6, 0.6) * half],
            [2.0 * length / 3.0, rng.uniform(-0.6, 0.6) * half],
            [length, 0.0],
        ]
    )
    discs: list[tuple[float, float, float]] = []
    tries = 0
    while len(discs) < count and tries < 200 * count:
        tries += 1
        c = np.array([rng.uniform(0.25, length - 0.25), rng.uniform(-half, half)])
        r = float(rng.uniform(*radius_range))
        d_path = min(float(_segment_distance(c, path[i], path[i + 1])) for i in range(3))
        if d_path < r + clearance:
            continue
        if any(math.hypot(c[0] - x, c[1] - y) < r + q + 0.02 for x, y, q in discs):
            continue
        discs.append((round(float(c[0]), 4), round(float(c[1]), 4), round(r, 4)))
    return {
        "obstacles": [{"circle": {"center": [x, y], "radius": r}} for x, y, r in discs],
        "bounds": [round(v, 4) for v in (-0.3, -half - 0.3, length + 0.3, half + 0.3)],
        "start": [0.0, 0.0, 0.0],
        "goal": [length, 0.0],
        "path": path.round(4).tolist(),
    }


def has_free_path(
    world: Any,
    start: Sequence[float],
    goal: Sequence[float],
    radius: float,
    cell: float = 0.02,
) -> bool:
    """Whether a disc of ``radius`` can move from ``start`` to ``goal`` (a grid search).

    Cells of ``cell`` metres whose centre is more than ``radius`` from every obstacle are
    free; the search moves between 8-connected free cells inside the world's bounds (or a
    box round start and goal when it has none). A coarse, conservative check.
    """
    from collections import deque

    from .world import distance

    b = world.bounds
    if b is None:
        lo = np.minimum(start[:2], goal[:2]) - 1.0
        hi = np.maximum(start[:2], goal[:2]) + 1.0
        b = np.array([lo[0], lo[1], hi[0], hi[1]])
    xs = np.arange(b[0] + 0.5 * cell, b[2], cell)
    ys = np.arange(b[1] + 0.5 * cell, b[3], cell)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    free = np.asarray(distance(world, np.stack([gx, gy], -1))) > radius

    def index(p: Sequence[float]) -> tuple[int, int]:
        i = int(np.clip(round((p[0] - xs[0]) / cell), 0, len(xs) - 1))
        j = int(np.clip(round((p[1] - ys[0]) / cell), 0, len(ys) - 1))
        return i, j

    s, g = index(start), index(goal)
    free[s] = free[g] = True
    seen = np.zeros_like(free)
    seen[s] = True
    queue = deque([s])
    while queue:
        i, j = queue.popleft()
        if (i, j) == g:
            return True
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                a, c = i + di, j + dj
                if 0 <= a < len(xs) and 0 <= c < len(ys) and free[a, c] and not seen[a, c]:
                    seen[a, c] = True
                    queue.append((a, c))
    return False


def trajectory_row(world: str, behaviour: str, traj: Any) -> dict[str, Any]:
    """One row of the table (keys :data:`COLUMNS`) from a run's trajectory."""
    return {
        "world": world,
        "behaviour": behaviour,
        "reached_goal": bool(traj.reached_goal),
        "time_to_goal": None if traj.time_to_goal is None else round(traj.time_to_goal, 3),
        "path_length": round(float(traj.path_length), 4),
        "min_clearance": None if traj.min_clearance is None else round(traj.min_clearance, 4),
        "collided": bool(traj.collided),
        "mode_switches": int(traj.mode_switches),
        "heading_reversals": heading_reversals(traj.command[:, 1]),
        "status": traj.status,
    }


def _fmt(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    return str(value)


def _names(behaviours: Sequence[str] | None) -> tuple[str, ...]:
    from .behaviours import BEHAVIOURS

    return tuple(BEHAVIOURS if behaviours is None else behaviours)


def _runs(worlds: Sequence[str], behaviours: Sequence[str] | None) -> list[list[Any]]:
    from .registry import make_controller
    from .robot import Robot
    from .scenarios import load_scenario

    out = []
    for world in worlds:
        base = load_scenario(world)
        out.append(
            [
                base.replace(
                    controller=make_controller(b),
                    # Chapter 5's kinematic robot, no wheel-speed limit (as its figures)
                    robot=Robot(max_wheel_speed=math.inf),
                    name=f"{world}:{b}",
                    world=base.world,
                )
                for b in _names(behaviours)
            ]
        )
    return out


def compare_scenarios(
    worlds: Sequence[str] = COMPARE_WORLDS, behaviours: Sequence[str] | None = None
) -> list[Any]:
    """The scenarios :func:`run_compare` runs, world by world (one per behaviour)."""
    return [sc for runs in _runs(worlds, behaviours) for sc in runs]


def run_compare(
    out_dir: str | Path,
    quiet: bool = True,
    *,
    worlds: Sequence[str] = COMPARE_WORLDS,
    behaviours: Sequence[str] | None = None,
) -> list[dict[str, Any]]:
    """Run every behaviour on every world; write ``compare.csv`` and ``compare.md``.

    Parameters
    ----------
    out_dir : str or Path
        Folder for the two files (created).
    quiet : bool
        Print nothing; otherwise one line per world.
    worlds, behaviours : sequence of str
        Packaged world names and registered behaviour names (default: all of them).

    Returns
    -------
    list of dict
        One row per (world, behaviour), keys :data:`COLUMNS`.
    """
    from .sim import simulate_batch
    from .sim.trajectory import atomic_write_text

    names, runs_of = _names(behaviours), _runs(worlds, behaviours)
    rows: list[dict[str, Any]] = []
    for world, runs in zip(worlds, runs_of, strict=True):
        trajs = simulate_batch(runs)
        for b, traj in zip(names, trajs, strict=True):
            rows.append(trajectory_row(world, b, traj))
        if not quiet:
            reached = sum(t.reached_goal for t in trajs)
            print(f"{world}: {reached}/{len(trajs)} behaviours reached the goal")
    out = Path(out_dir)
    lines = [",".join(COLUMNS)]
    lines += [",".join("" if r[c] is None else str(r[c]) for c in COLUMNS) for r in rows]
    atomic_write_text(out / "compare.csv", "\n".join(lines) + "\n")
    md = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    md += ["| " + " | ".join(_fmt(r[c]) for c in COLUMNS) + " |" for r in rows]
    atomic_write_text(out / "compare.md", "\n".join(md) + "\n")
    return rows

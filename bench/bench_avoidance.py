"""Collisions and reach rates of the avoidance behaviours in seeded random cluttered worlds.

Each world is a 4 m walled box holding random circles, segments and convex polygons, with a
start and a goal at least 2 m apart, both clear of every obstacle. A world is kept only if a
free path exists for the robot's disc: a flood fill (connected components of the grid cells
whose centres lie farther than the robot's radius plus half a cell diagonal from every
obstacle) joins the start's cell to the goal's. Every behaviour runs with its defaults, the
ideal nearest-point sensor and the default robot on the kinematic model, 10 ms steps, for at
most 150 s.

    python bench/bench_avoidance.py                 # 1,000 worlds, print the table
    python bench/bench_avoidance.py --worlds 200    # fewer
    python bench/bench_avoidance.py --write         # also record it in bench/RESULTS.md
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time
from typing import Any

import numpy as np
from results import write_section
from scipy import ndimage

from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sensors import sensor_from_spec
from diffdrive.sim import Scenario, SimConfig, simulate_batch
from diffdrive.world import World, distance

BEHAVIOURS = ("go_to_goal", "switching", "blending", "boundary_following", "bug2", "vfh")
SIDE = 4.0  # m
CELL = 0.04  # m, flood-fill grid
DURATION = 150.0  # s


def _polygon(rng: np.random.Generator) -> list[list[float]]:
    cx, cy = rng.uniform(0.3, SIDE - 0.3, 2)
    k = int(rng.integers(3, 7))
    angles = np.sort(rng.uniform(0.0, 2.0 * math.pi, k))
    r = rng.uniform(0.12, 0.35)
    return [[float(cx + r * math.cos(a)), float(cy + r * math.sin(a))] for a in angles]


def random_world(
    rng: np.random.Generator, radius: float
) -> tuple[list[dict[str, Any]], tuple[float, float, float], tuple[float, float]] | None:
    """One candidate world (obstacles, start, goal), or ``None`` when it has no free path."""
    obstacles: list[dict[str, Any]] = []
    for _ in range(int(rng.integers(2, 6))):
        c = rng.uniform(0.3, SIDE - 0.3, 2)
        obstacles.append(
            {
                "circle": {
                    "center": [float(c[0]), float(c[1])],
                    "radius": float(rng.uniform(0.08, 0.3)),
                }
            }
        )
    for _ in range(int(rng.integers(2, 6))):
        c = rng.uniform(0.3, SIDE - 0.3, 2)
        a = rng.uniform(0.0, math.pi)
        h = 0.5 * rng.uniform(0.3, 1.2)
        d = h * np.array([math.cos(a), math.sin(a)])
        obstacles.append({"segment": [[float(v) for v in c - d], [float(v) for v in c + d]]})
    for _ in range(int(rng.integers(1, 4))):
        obstacles.append({"polygon": _polygon(rng)})
    bounds = (0.0, 0.0, SIDE, SIDE)
    world = World.from_spec(obstacles, bounds=bounds)
    margin = radius + 0.1
    for _ in range(50):
        s, g = rng.uniform(0.3, SIDE - 0.3, (2, 2))
        if np.hypot(*(g - s)) < 2.0:
            continue
        if min(distance(world, s), distance(world, g)) > margin:
            break
    else:
        return None
    n = round(SIDE / CELL)
    centres = (np.arange(n) + 0.5) * CELL
    gx, gy = np.meshgrid(centres, centres, indexing="ij")
    free = distance(world, np.stack([gx, gy], axis=-1)) > radius + CELL / math.sqrt(2.0)
    labels, _ = ndimage.label(free)
    si, sj = (np.clip((s / CELL).astype(int), 0, n - 1)).tolist()
    ti, tj = (np.clip((g / CELL).astype(int), 0, n - 1)).tolist()
    if labels[si, sj] == 0 or labels[si, sj] != labels[ti, tj]:
        return None
    heading = float(rng.uniform(-math.pi, math.pi))
    return obstacles, (float(s[0]), float(s[1]), heading), (float(g[0]), float(g[1]))


def worlds(count: int, seed: int, radius: float) -> list[Any]:
    """``count`` worlds with a free path, drawn in order from ``seed``."""
    rng = np.random.default_rng(seed)
    out: list[Any] = []
    while len(out) < count:
        w = random_world(rng, radius)
        if w is not None:
            out.append(w)
    return out


def run(count: int, seed: int, baseline: bool = False) -> tuple[str, dict[str, tuple[int, int]]]:
    robot = Robot()
    radius = robot.footprint_radius
    drawn = worlds(count, seed, radius)
    sim = SimConfig(dt=0.01, duration=DURATION, integrator="arc")
    sensors = (sensor_from_spec({"type": "nearest"}),)
    hits = dict.fromkeys(BEHAVIOURS, 0)
    reached = dict.fromkeys(BEHAVIOURS, 0)
    # --baseline: the defaults before the blend had its guard (guard_distance 0)
    controllers = [
        make_controller(name, guard_distance=0.0)
        if baseline and name == "blending"
        else make_controller(name)
        for name in BEHAVIOURS
    ]
    t0 = time.perf_counter()
    for i, (obstacles, start, goal) in enumerate(drawn):
        world = World.from_spec(obstacles, bounds=(0.0, 0.0, SIDE, SIDE))
        batch = [  # a batch shares its world: one per world, every behaviour in it
            Scenario(
                c,
                start=start,
                goal=goal,
                robot=robot,
                sim=sim,
                obstacles=tuple(obstacles),
                bounds=(0.0, 0.0, SIDE, SIDE),
                sensors=sensors,
                world=world,
                name=f"world {i}",
            )
            for c in controllers
        ]
        for name, r in zip(BEHAVIOURS, simulate_batch(batch, record=False), strict=True):
            hits[name] += r.status == "collided"
            reached[name] += r.reached_goal
    counts = {name: (hits[name], reached[name]) for name in BEHAVIOURS}
    elapsed = time.perf_counter() - t0
    lines = [
        f"{count:,} seeded random worlds (seed {seed}; 4 m box, 2-5 circles, 2-5 segments, "
        "1-3 convex polygons, start and goal >= 2 m apart, a free path by a flood fill over "
        f"the robot's disc), ideal nearest-point sensor, behaviour defaults, kinematic model, "
        f"10 ms steps, at most {DURATION:.0f} s"
        + (" (baseline: blending without its guard)" if baseline else "")
        + f"; {elapsed:.0f} s on {os.cpu_count()} CPUs "
        f"({platform.python_version()}).",
        "",
        "| behaviour | collided | reached the goal |",
        "|---|---:|---:|",
    ]
    for name, (hit, reached) in counts.items():
        lines.append(f"| `{name}` | {hit} | {reached} ({100.0 * reached / count:.1f} %) |")
    return "\n".join(lines), counts


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, default=1000, help="how many worlds (default 1000)")
    ap.add_argument("--seed", type=int, default=2026, help="seed of the world generator")
    ap.add_argument("--write", action="store_true", help="record the table in bench/RESULTS.md")
    ap.add_argument(
        "--baseline", action="store_true", help="blending without its guard (the old default)"
    )
    args = ap.parse_args()
    if args.worlds < 1 or args.seed < 0:
        ap.error("--worlds must be >= 1 and --seed >= 0")
    text, _ = run(args.worlds, args.seed, args.baseline)
    print(text)
    if args.write and not args.baseline:
        write_section(
            "bench_avoidance",
            "## Avoidance in random worlds (`bench/bench_avoidance.py`)\n\n" + text,
        )


if __name__ == "__main__":
    main()

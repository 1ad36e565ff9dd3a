"""Worlds, sensor tables and poses on which the compiled sensing is pinned bit for bit.

``sensing_expected.npz`` holds the readings of :func:`diffdrive.sim.sensing.sense_all` on
these cases, and the world queries' answers (``distance``, ``nearest_point``, ``raycast``)
at random points, as computed by the implementation that compiled them with reference
counting and tested for "inside an obstacle" once per ray (before the change that dropped
both); the test checks that the current one reproduces them exactly. Regenerate only on purpose:

    .venv/bin/python tests/sensors/sensing_cases.py
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from diffdrive.world import World

HERE = Path(__file__).resolve().parent
EXPECTED = HERE / "sensing_expected.npz"
KEY = np.uint64(0x1234_5678_9ABC_DEF0)
COUNTER = (1 << 40) + 77 * 128

# sensor rows: type, x, y, theta, min_range, max_range, noise_std, half_angle, rays, dropout,
# vref, bits (sim/sensing.py); noise only where a table has at most 32 rows
NEAREST, SHARP, ULTRA = 0.0, 1.0, 2.0


def ring(count: int, radius: float, row: list[float]) -> np.ndarray:
    """``count`` copies of ``row`` evenly spaced on a circle of ``radius``, pointing out."""
    out = np.tile(np.array(row, dtype=float), (count, 1))
    phi = 2.0 * math.pi * np.arange(count) / count
    out[:, 1] = radius * np.cos(phi)
    out[:, 2] = radius * np.sin(phi)
    out[:, 3] = phi
    return out


def sensor_tables() -> dict[str, np.ndarray]:
    mixed = np.array(
        [
            [NEAREST, 0.0, 0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 1.0, 0.0, 5.0, 10.0],
            [SHARP, 0.08, 0.0, 0.0, 0.2, 1.5, 0.02, 0.05, 3.0, 0.0, 5.0, 10.0],
            [SHARP, 0.05, 0.05, 0.7, 0.2, 1.5, 0.0, 0.0, 1.0, 0.0, 3.3, 12.0],
            [ULTRA, 0.0, -0.05, -1.2, 0.02, 4.0, 0.003, math.radians(15.0), 7.0, 0.2, 5.0, 10.0],
            [ULTRA, -0.1, 0.0, math.pi, 0.3, 2.0, 0.01, 0.1, 4.0, 0.0, 5.0, 10.0],
        ]
    )
    beam = [ULTRA, 0.0, 0.0, 0.0, 0.02, 4.0, 0.0, 0.0, 1.0, 0.0, 5.0, 10.0]
    noisy = [ULTRA, 0.0, 0.0, 0.0, 0.02, 4.0, 0.005, math.radians(15.0), 5.0, 0.1, 5.0, 10.0]
    return {
        "mixed": mixed,
        "ring16": ring(16, 0.1, noisy),
        "lidar100": ring(100, 0.0, beam),
        "lidar360": ring(360, 0.05, beam),
    }


def worlds() -> dict[str, World]:
    rng = np.random.default_rng(20261215)
    centres = rng.uniform(-4.0, 4.0, (10, 2))
    radii = rng.uniform(0.1, 0.6, 10)
    circles = [[c[0], c[1], r] for c, r in zip(centres, radii, strict=True)]
    starts = rng.uniform(-5.0, 5.0, (1000, 2))
    ang = rng.uniform(0.0, 2.0 * math.pi, 1000)
    length = rng.uniform(0.05, 0.5, 1000)
    ends = starts + length[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    segments = [np.stack([a, b]) for a, b in zip(starts, ends, strict=True)]
    square = [[1.0, 1.0], [2.0, 1.0], [2.0, 2.0], [1.0, 2.0]]
    return {
        "circles10": World(circles=circles),
        "segments1000": World(segments=segments),
        "mixed_bounded": World(
            segments=[[[-2.0, -1.0], [-2.0, 1.0]]],
            circles=[[0.0, 2.0, 0.5], [3.0, -1.0, 0.25]],
            polygons=[square],
            bounds=[-4.0, -4.0, 4.0, 4.0],
        ),
        "empty": World(),
    }


def poses() -> np.ndarray:
    rng = np.random.default_rng(7)
    free = np.column_stack(
        [rng.uniform(-4.5, 4.5, 24), rng.uniform(-4.5, 4.5, 24), rng.uniform(-4, 4, 24)]
    )
    special = np.array(
        [
            [0.0, 0.0, 0.0],
            [1.5, 1.5, 0.3],  # inside the square of mixed_bounded
            [5.0, 0.0, 1.0],  # outside its bounds
            [0.0, 2.0, -2.0],  # at a circle's centre
            [-2.0, 0.0, 0.0],  # on a segment
        ]
    )
    return np.vstack([special, free])


def readings(sense_all, world: World, table: np.ndarray, pose: np.ndarray, step: int):
    """The observation array of one call (sized for the table's rows)."""
    obs = np.full(1 + 5 * table.shape[0], -7.0)
    sense_all(world.arrays, table, pose[0], pose[1], pose[2], KEY, COUNTER + 128 * step, obs)
    return obs


def compute() -> dict[str, np.ndarray]:
    from diffdrive.sim.sensing import sense_all
    from diffdrive.world import distance, nearest_point, raycast

    out = {}
    tables = sensor_tables()
    ps = poses()
    for wname, world in worlds().items():
        for tname, table in tables.items():
            out[f"{wname}/{tname}"] = np.array(
                [readings(sense_all, world, table, p, k) for k, p in enumerate(ps)]
            )
    rng = np.random.default_rng(11)
    pts = rng.uniform(-6.0, 6.0, (2000, 2))
    ang = rng.uniform(-math.pi, math.pi, 2000)
    for wname, world in worlds().items():
        out[f"{wname}/distance"] = np.column_stack(
            [distance(world, pts), nearest_point(world, pts)]
        )
        out[f"{wname}/raycast"] = np.column_stack(
            [raycast(world, pts, ang), raycast(world, pts, ang, 3.0)]
        )
    return out


if __name__ == "__main__":
    np.savez_compressed(EXPECTED, **compute())
    print(f"wrote {EXPECTED}")

"""Time world queries in a world of 1 segment against one of 1,000 random segments.

The same query points and rays are used in both worlds. The spatial index should make the
1,000-segment world cost far less than 1,000 times the single segment (target: < 20x);
the same 1,000 segments in a single grid cell (no index) show what the index saves.

    python bench/bench_world.py            # print the table
    python bench/bench_world.py --write    # also record it in bench/RESULTS.md
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time

import numpy as np
from results import RESULTS, write_section

from diffdrive.world import World, distance, raycast

N_QUERIES = 200_000
SIDE = 10.0  # m, the square the segments and queries lie in


def best_time(fn, repeats: int = 7) -> float:
    fn()  # compile and warm up
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def make_worlds(rng: np.random.Generator) -> dict[str, World]:
    one = World(segments=[[[4.0, 5.0], [6.0, 5.0]]])
    starts = rng.uniform(0.0, SIDE, (1000, 2))
    ang = rng.uniform(0.0, 2 * np.pi, 1000)
    length = rng.uniform(0.05, 0.5, 1000)
    ends = starts + length[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    segs = [np.stack([a, b]) for a, b in zip(starts, ends, strict=True)]
    return {
        "1 segment": one,
        "1,000 segments": World(segments=segs),
        "1,000 segments, no index": World(segments=segs, cell_size=1e3),
    }


def run() -> tuple[str, float, float]:
    rng = np.random.default_rng(2024)
    worlds = make_worlds(rng)
    pts = rng.uniform(0.0, SIDE, (N_QUERIES, 2))
    ang = rng.uniform(-np.pi, np.pi, N_QUERIES)
    rows = []
    per_query: dict[str, tuple[float, float]] = {}
    for name, w in worlds.items():
        # the unindexed world is slow; a tenth of the queries is enough to time it
        n = N_QUERIES // 10 if "no index" in name else N_QUERIES
        p, a = pts[:n], ang[:n]
        td = best_time(lambda w=w, p=p: distance(w, p)) / n
        tr = best_time(lambda w=w, p=p, a=a: raycast(w, p, a, math.inf)) / n
        per_query[name] = (td, tr)
        d0, r0 = per_query["1 segment"]
        nx, ny = w.grid_shape
        rows.append(
            f"| {name} | {nx}x{ny} | {td * 1e9:.0f} | {td / d0:.1f}x "
            f"| {tr * 1e9:.0f} | {tr / r0:.1f}x |"
        )
    d_ratio = per_query["1,000 segments"][0] / per_query["1 segment"][0]
    r_ratio = per_query["1,000 segments"][1] / per_query["1 segment"][1]
    threads = os.environ.get("NUMBA_NUM_THREADS") or str(os.cpu_count())
    table = "\n".join(
        [
            "## World queries (bench/bench_world.py)",
            "",
            f"{N_QUERIES:,} query points and rays (uniform in a {SIDE:g} m square, random "
            "directions, unlimited range), the same in each world (a tenth of them without "
            "the index); best of 7 runs after warm-up; "
            f"{platform.machine()}, numba with up to {threads} threads. "
            "Times are per query (wall time / queries).",
            "",
            "| world | grid | distance [ns] | vs 1 segment | raycast [ns] | vs 1 segment |",
            "| --- | --- | ---: | ---: | ---: | ---: |",
            *rows,
            "",
            f"1,000 segments cost {d_ratio:.1f}x (distance) and {r_ratio:.1f}x (ray cast) one "
            "segment; the target is < 20x.",
        ]
    )
    return table, d_ratio, r_ratio


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="record the table in RESULTS.md")
    args = parser.parse_args()
    table, d_ratio, r_ratio = run()
    print(table)
    if args.write:
        write_section("bench_world", table)
        print(f"\nwrote {RESULTS}")

"""A uniform grid over the robots of one world, stored as a spatial hash.

Each robot falls in the square cell ``(floor(x / h), floor(y / h))`` of side ``h`` [m]; the
cells are hashed into a table of ``2^b >= 2 N`` buckets (a counting sort, so one build costs
``O(N)`` and needs no allocation), and a query for the robots within ``radius`` of a point
visits the cells that the query's square overlaps. With ``h`` at least the largest query
radius that is at most 3 x 3 cells, so a query costs the number of robots near the point,
not ``N``: a world whose robots keep a bounded density costs the same per robot at any
``N``. Two cells that share a bucket are told apart by the cell coordinates kept per robot,
so no robot is visited twice.

Arrays (allocated once per world by :func:`grid_arrays`):

``cells``   ``(N, 2)`` int64, each robot's cell coordinates;
``bucket``  ``(N,)`` int64, each robot's bucket;
``start``   ``(B + 1,)`` int64, bucket ``b``'s robots are ``items[start[b]:start[b + 1]]``;
``items``   ``(N,)`` int64, robot indices sorted by bucket.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from .._jit import NO_ALLOC

__all__ = ["grid_arrays", "grid_build", "grid_query", "n_buckets"]

_HX = 73856093
_HY = 19349663


def n_buckets(n_robots: int) -> int:
    """The table size for ``n_robots``: the least power of two >= ``2 n_robots`` (>= 2)."""
    return 1 << max(1, math.ceil(math.log2(max(2, 2 * int(n_robots)))))


def grid_arrays(n_robots: int) -> tuple[NDArray[np.int64], ...]:
    """Empty ``(cells, bucket, start, items)`` for ``n_robots`` robots."""
    n = int(n_robots)
    return (
        np.zeros((n, 2), dtype=np.int64),
        np.zeros(n, dtype=np.int64),
        np.zeros(n_buckets(n) + 1, dtype=np.int64),
        np.zeros(n, dtype=np.int64),
    )


@njit(cache=True, inline="always", **NO_ALLOC)
def _hash(ix: int, iy: int, mask: int) -> int:  # pragma: no cover - compiled
    return ((ix * _HX) ^ (iy * _HY)) & mask


@njit(cache=True, **NO_ALLOC)
def grid_build(
    xy: NDArray[np.float64],
    h: float,
    cells: NDArray[np.int64],
    bucket: NDArray[np.int64],
    start: NDArray[np.int64],
    items: NDArray[np.int64],
) -> None:  # pragma: no cover - compiled
    """Sort the robots at ``xy[i, 0:2]`` [m] into cells of side ``h`` [m]."""
    n = xy.shape[0]
    nb = start.shape[0] - 1
    mask = nb - 1
    inv = 1.0 / h
    start[:] = 0
    for i in range(n):
        ix = math.floor(xy[i, 0] * inv)
        iy = math.floor(xy[i, 1] * inv)
        cells[i, 0] = ix
        cells[i, 1] = iy
        b = _hash(ix, iy, mask)
        bucket[i] = b
        start[b + 1] += 1
    for b in range(nb):
        start[b + 1] += start[b]
    # fill from the back of each bucket (so each lists its robots in index order); then
    # start[b + 1] holds bucket b's first slot, and one shift makes start[b] hold it
    for i in range(n - 1, -1, -1):
        b = bucket[i]
        start[b + 1] -= 1
        items[start[b + 1]] = i
    for b in range(nb):
        start[b] = start[b + 1]
    start[nb] = n


@njit(cache=True, **NO_ALLOC)
def grid_query(
    xy: NDArray[np.float64],
    h: float,
    cells: NDArray[np.int64],
    start: NDArray[np.int64],
    items: NDArray[np.int64],
    x: float,
    y: float,
    radius: float,
    skip: int,
    out: NDArray[np.int64],
) -> int:  # pragma: no cover - compiled
    """Write into ``out`` the robots whose centres lie within ``radius`` [m] of ``(x, y)``.

    Robot ``skip`` is left out (``-1``: none). Returns how many were written (``out`` must
    hold ``N``). The robots come in a fixed order (cell by cell, by index within a bucket).
    """
    mask = start.shape[0] - 2
    inv = 1.0 / h
    x0 = math.floor((x - radius) * inv)
    x1 = math.floor((x + radius) * inv)
    y0 = math.floor((y - radius) * inv)
    y1 = math.floor((y + radius) * inv)
    r2 = radius * radius
    m = 0
    for ix in range(x0, x1 + 1):
        for iy in range(y0, y1 + 1):
            b = _hash(ix, iy, mask)
            for s in range(start[b], start[b + 1]):
                j = items[s]
                if j == skip or cells[j, 0] != ix or cells[j, 1] != iy:
                    continue
                dx = xy[j, 0] - x
                dy = xy[j, 1] - y
                if dx * dx + dy * dy <= r2:
                    out[m] = j
                    m += 1
    return m

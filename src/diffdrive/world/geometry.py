"""Exact scalar geometry: points, segments, rays, circles and polygons.

These are the compiled building blocks of the world queries. Every function works on plain
floats (metres, radians) so that a compiled loop can call it directly.

Conventions
-----------
* A ray starts at ``(ox, oy)`` and runs along the unit vector ``(cos a, sin a)``; a hit is
  reported as the ray parameter ``t >= 0`` [m], ``inf`` for a miss.
* A segment includes both end points. A circle is a solid disc.
* A ray that grazes a circle (discriminant exactly zero) hits it at the tangent point; a ray
  that runs along a segment (collinear) hits it at the segment's nearer end, or at ``t = 0``
  when it starts on the segment; a parallel ray off the segment's line misses.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from .._jit import NO_ALLOC

__all__ = [
    "point_in_polygon",
    "point_in_polygon_kernel",
    "point_segment_distance",
    "ray_circle",
    "ray_segment",
    "segment_box_overlap",
    "segments_intersect",
]

#: Relative tolerance under which a ray is treated as parallel to a segment.
_PARALLEL_TOL = 1e-12


@njit(cache=True, inline="always", **NO_ALLOC)
def point_segment_distance(
    x: float, y: float, x1: float, y1: float, x2: float, y2: float
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Return ``(d, px, py)``: distance [m] from a point to a segment and the nearest point."""
    ex = x2 - x1
    ey = y2 - y1
    ll = ex * ex + ey * ey
    s = 0.0
    if ll > 0.0:
        s = ((x - x1) * ex + (y - y1) * ey) / ll
        if s < 0.0:
            s = 0.0
        elif s > 1.0:
            s = 1.0
    px = x1 + s * ex
    py = y1 + s * ey
    return math.hypot(x - px, y - py), px, py


@njit(cache=True, inline="always", **NO_ALLOC)
def ray_segment(
    ox: float, oy: float, dx: float, dy: float, x1: float, y1: float, x2: float, y2: float
) -> float:  # pragma: no cover - compiled
    """Return the ray parameter ``t >= 0`` [m] where a ray meets a segment, ``inf`` if never.

    ``(dx, dy)`` must be a unit vector.
    """
    ex = x2 - x1
    ey = y2 - y1
    wx = x1 - ox
    wy = y1 - oy
    denom = dx * ey - dy * ex
    elen = math.hypot(ex, ey)
    if abs(denom) > _PARALLEL_TOL * elen:
        t = (wx * ey - wy * ex) / denom
        s = (wx * dy - wy * dx) / denom
        if t >= 0.0 and 0.0 <= s <= 1.0:
            return t
        return math.inf
    # parallel: only a collinear segment can be hit
    if abs(wx * dy - wy * dx) > _PARALLEL_TOL * max(elen, math.hypot(wx, wy)):
        return math.inf
    ta = wx * dx + wy * dy
    tb = (x2 - ox) * dx + (y2 - oy) * dy
    lo = min(ta, tb)
    hi = max(ta, tb)
    if hi < 0.0:
        return math.inf
    if lo <= 0.0:
        return 0.0
    return lo


@njit(cache=True, inline="always", **NO_ALLOC)
def ray_circle(
    ox: float, oy: float, dx: float, dy: float, cx: float, cy: float, r: float
) -> float:  # pragma: no cover - compiled
    """Return the ray parameter ``t >= 0`` [m] where a ray meets a solid disc, ``inf`` if never.

    A ray that starts inside the disc hits it at ``t = 0``.
    """
    qx = ox - cx
    qy = oy - cy
    c = qx * qx + qy * qy - r * r
    if c <= 0.0:
        return 0.0
    b = qx * dx + qy * dy
    if b >= 0.0:
        return math.inf  # outside and pointing away
    disc = b * b - c
    if disc < 0.0:
        return math.inf
    return -b - math.sqrt(disc)


@njit(cache=True, **NO_ALLOC)
def point_in_polygon_kernel(
    x: float, y: float, vertices: NDArray[np.float64], start: int, stop: int
) -> bool:  # pragma: no cover - compiled
    """Crossing-number test of ``(x, y)`` against the polygon ``vertices[start:stop]``.

    Points exactly on an edge may go either way; the world treats them as touching anyway.
    """
    inside = False
    j = stop - 1
    for i in range(start, stop):
        xi = vertices[i, 0]
        yi = vertices[i, 1]
        xj = vertices[j, 0]
        yj = vertices[j, 1]
        if (yi > y) != (yj > y):
            xc = xi + (y - yi) * (xj - xi) / (yj - yi)
            if x < xc:
                inside = not inside
        j = i
    return inside


@njit(cache=True)
def segment_box_overlap(
    x1: float, y1: float, x2: float, y2: float, bx0: float, by0: float, bx1: float, by1: float
) -> bool:  # pragma: no cover - compiled
    """Return whether a segment touches the closed box ``[bx0, bx1] x [by0, by1]``."""
    t0 = 0.0
    t1 = 1.0
    dx = x2 - x1
    dy = y2 - y1
    for k in range(4):
        if k == 0:
            p, q = -dx, x1 - bx0
        elif k == 1:
            p, q = dx, bx1 - x1
        elif k == 2:
            p, q = -dy, y1 - by0
        else:
            p, q = dy, by1 - y1
        if p == 0.0:
            if q < 0.0:
                return False
        else:
            r = q / p
            if p < 0.0:
                t0 = max(t0, r)
            else:
                t1 = min(t1, r)
            if t0 > t1:
                return False
    return True


def _orient(ax: float, ay: float, bx: float, by: float, cx: float, cy: float) -> float:
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def segments_intersect(
    a: tuple[float, float], b: tuple[float, float], c: tuple[float, float], d: tuple[float, float]
) -> bool:
    """Return whether the closed segments ``ab`` and ``cd`` share at least one point.

    Examples
    --------
    >>> segments_intersect((0, 0), (1, 1), (0, 1), (1, 0))
    True
    >>> segments_intersect((0, 0), (1, 0), (0, 1), (1, 1))
    False
    """
    o1 = _orient(*a, *b, *c)
    o2 = _orient(*a, *b, *d)
    o3 = _orient(*c, *d, *a)
    o4 = _orient(*c, *d, *b)
    if ((o1 > 0 and o2 < 0) or (o1 < 0 and o2 > 0)) and (
        (o3 > 0 and o4 < 0) or (o3 < 0 and o4 > 0)
    ):
        return True

    def on(p: tuple[float, float], q: tuple[float, float], r: tuple[float, float]) -> bool:
        # r on segment pq, given that p, q, r are collinear
        return min(p[0], q[0]) <= r[0] <= max(p[0], q[0]) and min(p[1], q[1]) <= r[1] <= max(
            p[1], q[1]
        )

    return (
        (o1 == 0 and on(a, b, c))
        or (o2 == 0 and on(a, b, d))
        or (o3 == 0 and on(c, d, a))
        or (o4 == 0 and on(c, d, b))
    )


def point_in_polygon(polygon: ArrayLike, points: ArrayLike) -> NDArray[np.bool_]:
    """Return whether points lie inside a simple polygon (crossing-number rule).

    Parameters
    ----------
    polygon : array_like, shape (n, 2)
        Vertices [m] in order (either winding); the last edge closes the polygon.
    points : array_like, shape (..., 2)
        Query points [m].

    Returns
    -------
    ndarray of bool, shape (...)
        True for points strictly inside; points exactly on an edge may go either way.

    Examples
    --------
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> point_in_polygon(square, [[0.5, 0.5], [1.5, 0.5]]).tolist()
    [True, False]
    """
    v = np.ascontiguousarray(polygon, dtype=np.float64)
    p = np.asarray(points, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
        raise ValueError(f"polygon must have shape (n >= 3, 2), got {v.shape}")
    if p.shape[-1:] != (2,):
        raise ValueError(f"points must have shape (..., 2), got {p.shape}")
    flat = p.reshape(-1, 2)
    out = np.empty(flat.shape[0], dtype=np.bool_)
    for i in range(flat.shape[0]):
        out[i] = point_in_polygon_kernel(flat[i, 0], flat[i, 1], v, 0, v.shape[0])
    return out.reshape(p.shape[:-1])

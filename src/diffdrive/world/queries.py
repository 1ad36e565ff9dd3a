"""Exact, compiled queries on a :class:`~diffdrive.world.World`.

Obstacles are solid: a point inside a circle or a polygon, or outside the world's bounds,
is at distance 0 from the obstacles, and a ray that starts there hits at once (``t = 0``).

The scalar kernels take the world's :class:`~diffdrive.world.WorldArrays` (a named tuple
numba passes through unchanged) and plain floats, so a compiled simulator loop calls them
once per step::

    w = world.arrays
    d, px, py = world_distance_kernel(w, x, y)       # nearest obstacle point
    r = raycast_kernel(w, x, y, angle, max_range)    # first hit [m], inf if none
    hit = collides_kernel(w, x, y, radius)           # disc footprint touches an obstacle

The Python functions (:func:`distance`, :func:`nearest_point`, :func:`raycast`,
:func:`collides`) broadcast over leading axes and run the same kernels in parallel.

How the index is used
---------------------
The nearest-point search visits grid cells in square rings around the query's cell and
stops once the best distance found is no larger than the distance from the query to the
cells not yet visited. The ray
cast walks the cells the ray crosses, in order, and stops at the first cell whose far edge
lies beyond the best hit found so far. Both therefore look at a handful of cells in a
cluttered world instead of at every obstacle.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange
from numpy.typing import ArrayLike, NDArray

from .._jit import NO_ALLOC
from .geometry import point_in_polygon_kernel, point_segment_distance, ray_circle, ray_segment
from .world import World, WorldArrays, WorldError

__all__ = [
    "check_free",
    "collides",
    "collides_kernel",
    "distance",
    "inside_kernel",
    "nearest_point",
    "ray_walk_dir_kernel",
    "ray_walk_kernel",
    "raycast",
    "raycast_kernel",
    "world_distance_kernel",
]


@njit(cache=True, inline="always", **NO_ALLOC)
def inside_kernel(w: WorldArrays, x: float, y: float) -> bool:  # pragma: no cover - compiled
    """Return whether ``(x, y)`` [m] is outside the bounds or inside a polygon."""
    b = w.bounds
    if x < b[0] or x > b[2] or y < b[1] or y > b[3]:
        return True
    for k in range(w.poly_bboxes.shape[0]):
        bb = w.poly_bboxes[k]
        if bb[0] <= x <= bb[2] and bb[1] <= y <= bb[3]:
            if point_in_polygon_kernel(
                x, y, w.poly_vertices, w.poly_offsets[k], w.poly_offsets[k + 1]
            ):
                return True
    return False


@njit(cache=True, inline="always", **NO_ALLOC)
def _item_distance(
    w: WorldArrays, k: int, x: float, y: float
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    n_seg = w.segments.shape[0]
    if k < n_seg:
        s = w.segments[k]
        return point_segment_distance(x, y, s[0], s[1], s[2], s[3])
    c = w.circles[k - n_seg]
    dx = x - c[0]
    dy = y - c[1]
    rho = math.hypot(dx, dy)
    if rho <= c[2]:
        return 0.0, x, y
    f = c[2] / rho
    return rho - c[2], c[0] + f * dx, c[1] + f * dy


@njit(cache=True, **NO_ALLOC)
def world_distance_kernel(
    w: WorldArrays, x: float, y: float
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Return ``(d, px, py)``: distance [m] to the nearest obstacle point ``(px, py)`` [m].

    Inside an obstacle (or outside the bounds) this is ``(0, x, y)``; an empty world gives
    ``(inf, nan, nan)``.
    """
    if inside_kernel(w, x, y):
        return 0.0, x, y
    best = math.inf
    bx = math.nan
    by = math.nan
    if w.cell_items.shape[0] == 0:
        return best, bx, by
    x0, y0, cell = w.grid[0], w.grid[1], w.grid[2]
    nx, ny = w.grid_shape[0], w.grid_shape[1]
    # project onto the grid box: distances from the projection bound those from (x, y)
    qx = min(max(x, x0), x0 + nx * cell)
    qy = min(max(y, y0), y0 + ny * cell)
    ci = min(max(int((qx - x0) / cell), 0), nx - 1)
    cj = min(max(int((qy - y0) / cell), 0), ny - 1)
    for ring in range(max(nx, ny) + 1):
        for j in range(cj - ring, cj + ring + 1):
            if j < 0 or j >= ny:
                continue
            edge_row = j == cj - ring or j == cj + ring
            step = 1 if edge_row else 2 * ring
            i = ci - ring
            while i <= ci + ring:
                if 0 <= i < nx:
                    c = j * nx + i
                    for m in range(w.cell_start[c], w.cell_start[c + 1]):
                        d, px, py = _item_distance(w, w.cell_items[m], x, y)
                        if d < best:
                            best, bx, by = d, px, py
                if step == 0:
                    break
                i += step
        # unvisited cells lie outside the block of rings 0..ring; the nearest side of that
        # block that has cells beyond it bounds their distance from (qx, qy), hence (x, y)
        gap = math.inf
        if ci - ring > 0:
            gap = min(gap, qx - (x0 + (ci - ring) * cell))
        if ci + ring < nx - 1:
            gap = min(gap, x0 + (ci + ring + 1) * cell - qx)
        if cj - ring > 0:
            gap = min(gap, qy - (y0 + (cj - ring) * cell))
        if cj + ring < ny - 1:
            gap = min(gap, y0 + (cj + ring + 1) * cell - qy)
        if best <= gap:
            break
    return best, bx, by


@njit(cache=True, inline="always", **NO_ALLOC)
def _item_ray(
    w: WorldArrays, k: int, ox: float, oy: float, dx: float, dy: float
) -> float:  # pragma: no cover - compiled
    n_seg = w.segments.shape[0]
    if k < n_seg:
        s = w.segments[k]
        return ray_segment(ox, oy, dx, dy, s[0], s[1], s[2], s[3])
    c = w.circles[k - n_seg]
    return ray_circle(ox, oy, dx, dy, c[0], c[1], c[2])


@njit(cache=True, inline="always", **NO_ALLOC)
def raycast_kernel(
    w: WorldArrays, x: float, y: float, angle: float, max_range: float
) -> float:  # pragma: no cover - compiled
    """Return the distance [m] along a ray from ``(x, y)`` at ``angle`` [rad] to its first hit.

    ``inf`` when nothing is hit within ``max_range`` [m] (which may be ``inf``); 0 when the
    ray starts inside an obstacle or outside the bounds.
    """
    if inside_kernel(w, x, y):
        return 0.0
    return ray_walk_kernel(w, x, y, angle, max_range)


@njit(cache=True, inline="always", **NO_ALLOC)
def ray_walk_kernel(
    w: WorldArrays, x: float, y: float, angle: float, max_range: float
) -> float:  # pragma: no cover - compiled
    """:func:`raycast_kernel` for a start ``(x, y)`` known to be in free space.

    Skips the inside test, so several rays from one origin (a beam's rays) pay for it once.
    """
    if w.cell_items.shape[0] == 0:
        return math.inf
    return ray_walk_dir_kernel(w, x, y, math.cos(angle), math.sin(angle), max_range)


@njit(cache=True, inline="always", **NO_ALLOC)
def ray_walk_dir_kernel(
    w: WorldArrays, x: float, y: float, dx: float, dy: float, max_range: float
) -> float:  # pragma: no cover - compiled
    """:func:`ray_walk_kernel` along the direction ``(dx, dy) = (cos, sin)`` of its angle.

    For a caller that needs the direction itself too (it then computes it once).
    """
    if w.cell_items.shape[0] == 0:
        return math.inf
    x0, y0, cell = w.grid[0], w.grid[1], w.grid[2]
    nx, ny = w.grid_shape[0], w.grid_shape[1]
    x1 = x0 + nx * cell
    y1 = y0 + ny * cell
    # clip the ray to the grid box (slab method)
    t_in = 0.0
    t_out = max_range
    if dx == 0.0:
        if x < x0 or x > x1:
            return math.inf
    else:
        ta = (x0 - x) / dx
        tb = (x1 - x) / dx
        t_in = max(t_in, min(ta, tb))
        t_out = min(t_out, max(ta, tb))
    if dy == 0.0:
        if y < y0 or y > y1:
            return math.inf
    else:
        ta = (y0 - y) / dy
        tb = (y1 - y) / dy
        t_in = max(t_in, min(ta, tb))
        t_out = min(t_out, max(ta, tb))
    if t_in > t_out:
        return math.inf
    sx = x + t_in * dx
    sy = y + t_in * dy
    i = min(max(math.floor((sx - x0) / cell), 0), nx - 1)
    j = min(max(math.floor((sy - y0) / cell), 0), ny - 1)
    step_i = 1 if dx > 0.0 else -1
    step_j = 1 if dy > 0.0 else -1
    # ray parameters at which the walk crosses the next vertical / horizontal cell line
    if dx > 0.0:
        t_x = (x0 + (i + 1) * cell - x) / dx
    elif dx < 0.0:
        t_x = (x0 + i * cell - x) / dx
    else:
        t_x = math.inf
    if dy > 0.0:
        t_y = (y0 + (j + 1) * cell - y) / dy
    elif dy < 0.0:
        t_y = (y0 + j * cell - y) / dy
    else:
        t_y = math.inf
    dt_x = cell / abs(dx) if dx != 0.0 else math.inf
    dt_y = cell / abs(dy) if dy != 0.0 else math.inf
    best = math.inf
    while True:
        c = j * nx + i
        for m in range(w.cell_start[c], w.cell_start[c + 1]):
            t = _item_ray(w, w.cell_items[m], x, y, dx, dy)
            if t < best:
                best = t
        t_exit = min(t_x, t_y)
        if best <= t_exit or t_exit > t_out:
            break
        if t_x < t_y:
            i += step_i
            t_x += dt_x
            if i < 0 or i >= nx:
                break
        else:
            j += step_j
            t_y += dt_y
            if j < 0 or j >= ny:
                break
    return best if best <= max_range else math.inf


@njit(cache=True, **NO_ALLOC)
def collides_kernel(
    w: WorldArrays, x: float, y: float, radius: float
) -> bool:  # pragma: no cover - compiled
    """Return whether a disc of ``radius`` [m] at ``(x, y)`` touches or overlaps an obstacle."""
    d, _, _ = world_distance_kernel(w, x, y)
    return d <= radius


@njit(cache=True, parallel=True, error_model="numpy")
def _distance_many(
    w: WorldArrays, pts: NDArray[np.float64]
) -> NDArray[np.float64]:  # pragma: no cover - compiled
    out = np.empty((pts.shape[0], 3))
    for n in prange(pts.shape[0]):
        d, px, py = world_distance_kernel(w, pts[n, 0], pts[n, 1])
        out[n, 0] = d
        out[n, 1] = px
        out[n, 2] = py
    return out


@njit(cache=True, parallel=True, error_model="numpy")
def _raycast_many(
    w: WorldArrays, rays: NDArray[np.float64], max_range: float
) -> NDArray[np.float64]:  # pragma: no cover - compiled
    out = np.empty(rays.shape[0])
    for n in prange(rays.shape[0]):
        out[n] = raycast_kernel(w, rays[n, 0], rays[n, 1], rays[n, 2], max_range)
    return out


def _points(points: ArrayLike, name: str = "points") -> tuple[NDArray[np.float64], tuple[int, ...]]:
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 0 or p.shape[-1] not in (2, 3):
        raise ValueError(f"{name} must have shape (..., 2) or (..., 3), got {p.shape}")
    return np.ascontiguousarray(p[..., :2].reshape(-1, 2)), p.shape[:-1]


def _query(world: World, points: ArrayLike) -> tuple[NDArray[np.float64], tuple[int, ...]]:
    flat, shape = _points(points)
    return _distance_many(world.arrays, flat), shape


def distance(world: World, points: ArrayLike) -> NDArray[np.float64]:
    """Distance from points to the nearest obstacle.

    Parameters
    ----------
    world : World
        The obstacles.
    points : array_like, shape (..., 2) or (..., 3)
        Query points [m]; a pose's heading, if given, is ignored.

    Returns
    -------
    ndarray, shape (...)
        Distance [m]; 0 inside an obstacle or outside the bounds, ``inf`` in an empty world.

    Examples
    --------
    >>> w = World(segments=[[[0.0, -1.0], [0.0, 1.0]]])
    >>> distance(w, [[3.0, 0.0], [0.0, 4.0]]).tolist()
    [3.0, 3.0]
    """
    out, shape = _query(world, points)
    return out[:, 0].reshape(shape)


def nearest_point(world: World, points: ArrayLike) -> NDArray[np.float64]:
    """The nearest obstacle point to each query point.

    Parameters
    ----------
    world : World
        The obstacles.
    points : array_like, shape (..., 2) or (..., 3)
        Query points [m].

    Returns
    -------
    ndarray, shape (..., 2)
        The nearest point [m] on any obstacle; the query point itself when it is inside one;
        NaN in an empty world.

    Examples
    --------
    >>> w = World(circles=[[0.0, 0.0, 1.0]])
    >>> nearest_point(w, [2.0, 0.0]).tolist()
    [1.0, 0.0]
    """
    out, shape = _query(world, points)
    return out[:, 1:].reshape(*shape, 2)


def raycast(
    world: World, origins: ArrayLike, angles: ArrayLike, max_range: float = math.inf
) -> NDArray[np.float64]:
    """Distance along rays to the first obstacle they meet.

    Parameters
    ----------
    world : World
        The obstacles.
    origins : array_like, shape (..., 2)
        Ray origins [m].
    angles : array_like, shape (...)
        Ray directions [rad] in the world frame; broadcast against ``origins``.
    max_range : float
        Hits further than this [m] are ignored; ``inf`` for none.

    Returns
    -------
    ndarray, shape (...)
        Distance [m] to the first hit; ``inf`` where there is none within ``max_range``;
        0 for a ray that starts inside an obstacle.

    Examples
    --------
    >>> w = World(segments=[[[1.0, -1.0], [1.0, 1.0]]])
    >>> raycast(w, [[0.0, 0.0], [0.0, 0.0]], [0.0, np.pi]).tolist()
    [1.0, inf]
    """
    o = np.asarray(origins, dtype=np.float64)
    a = np.asarray(angles, dtype=np.float64)
    if o.ndim == 0 or o.shape[-1] != 2:
        raise ValueError(f"origins must have shape (..., 2), got {o.shape}")
    mr = float(max_range)
    if math.isnan(mr) or mr < 0.0:
        raise ValueError(f"max_range must be >= 0 m (or inf), got {max_range!r}")
    shape = np.broadcast_shapes(o.shape[:-1], a.shape)
    rays = np.empty((*shape, 3))
    rays[..., :2] = o
    rays[..., 2] = a
    return _raycast_many(world.arrays, rays.reshape(-1, 3), mr).reshape(shape)


def collides(world: World, poses_or_points: ArrayLike, radius: float) -> NDArray[np.bool_]:
    """Whether a disc footprint at each pose touches or overlaps an obstacle.

    Parameters
    ----------
    world : World
        The obstacles.
    poses_or_points : array_like, shape (..., 2) or (..., 3)
        Disc centres [m] (a pose's heading is ignored).
    radius : float
        Footprint radius [m], >= 0; 0 tests the points themselves.

    Returns
    -------
    ndarray of bool, shape (...)
        True where the distance to the nearest obstacle is ``<= radius`` (contact counts).

    Examples
    --------
    >>> w = World(segments=[[[1.0, -1.0], [1.0, 1.0]]])
    >>> collides(w, [[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]], 0.5).tolist()
    [False, True]
    """
    r = float(radius)
    if not (math.isfinite(r) and r >= 0.0):
        raise ValueError(f"radius must be a finite number of metres >= 0, got {radius!r}")
    return distance(world, poses_or_points) <= r


def check_free(world: World, point: ArrayLike, radius: float = 0.0, what: str = "start") -> float:
    """Raise unless a disc of ``radius`` at ``point`` is clear of every obstacle.

    Parameters
    ----------
    world : World
        The obstacles.
    point : array_like, shape (2,) or (3,)
        A position [m] or pose (heading ignored).
    radius : float
        Robot radius [m], >= 0.
    what : str
        What the point is, for the message ("start", "goal", ...).

    Returns
    -------
    float
        The clearance [m]: distance to the nearest obstacle.

    Raises
    ------
    WorldError
        If the point is inside an obstacle or nearer to one than ``radius``.

    Examples
    --------
    >>> w = World(circles=[[1.0, 0.0, 0.5]])
    >>> check_free(w, [0.0, 0.0], 0.25, what="start")
    0.5
    """
    p = np.asarray(point, dtype=np.float64).reshape(-1)
    if p.shape not in ((2,), (3,)) or not np.all(np.isfinite(p)):
        raise WorldError(f"{what}: expected a finite [x, y] or [x, y, theta], got {point!r}")
    r = float(radius)
    d, px, py = world_distance_kernel(world.arrays, float(p[0]), float(p[1]))
    where = f"({p[0]:g}, {p[1]:g})"
    if d == 0.0:
        raise WorldError(
            f"{what} {where} is inside an obstacle (or outside the world's bounds); "
            f"move the {what} into free space"
        )
    if d <= r:
        raise WorldError(
            f"{what} {where} is {d:.4g} m from the obstacle point ({px:.4g}, {py:.4g}), "
            f"within the robot radius {r:.4g} m; move the {what} at least {r - d:.4g} m "
            "further away or use a smaller robot"
        )
    return float(d)

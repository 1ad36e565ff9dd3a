"""Immutable obstacle worlds: geometry as flat arrays with a uniform-grid index.

A :class:`World` holds segments, polylines, polygons, circles and optional rectangular
bounds. Polylines, polygon edges and the bounds' four walls are all stored as segments, so
the compiled queries deal with two primitives only: segments and (solid) circles. Polygons
are also kept whole so that a point inside one counts as being inside an obstacle; outside
the bounds counts as inside an obstacle as well.

Array layout (:class:`WorldArrays`, what the compiled kernels take)
-------------------------------------------------------------------
``segments`` : float64 ``(S, 4)``
    ``[x1, y1, x2, y2]`` [m] per segment: the plain segments first, then polyline pieces,
    then polygon edges, then the four bound walls.
``circles`` : float64 ``(C, 3)``
    ``[cx, cy, r]`` [m] per disc.
``poly_vertices`` : float64 ``(V, 2)``
    The vertices [m] of every polygon, one polygon after the other (not closed).
``poly_offsets`` : int64 ``(P + 1,)``
    Polygon ``k`` is ``poly_vertices[poly_offsets[k]:poly_offsets[k + 1]]``.
``poly_bboxes`` : float64 ``(P, 4)``
    ``[xmin, ymin, xmax, ymax]`` [m] per polygon (a cheap pre-check).
``bounds`` : float64 ``(4,)``
    ``[xmin, ymin, xmax, ymax]`` [m]; ``[-inf, -inf, inf, inf]`` when the world is unbounded.
``grid`` : float64 ``(3,)``
    ``[x0, y0, cell]``: the lower-left corner [m] and the side [m] of the square cells.
``grid_shape`` : int64 ``(2,)``
    ``[nx, ny]``; cell ``(i, j)`` covers ``[x0 + i cell, x0 + (i + 1) cell]`` and likewise in
    ``y``, and has the flat index ``j * nx + i``.
``cell_start``, ``cell_items`` : int64 ``(nx * ny + 1,)`` and ``(M,)``
    Compressed rows: cell ``c`` lists ``cell_items[cell_start[c]:cell_start[c + 1]]``. An
    item ``k < S`` is segment ``k``; ``k >= S`` is circle ``k - S``. Every item is listed in
    each cell it touches, so an item can appear in several cells.

The grid covers the bounding box of all segments and circles, with cells sized so that
there are roughly as many cells as items. All arrays are read-only.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from .geometry import segment_box_overlap, segments_intersect

__all__ = ["OBSTACLE_KINDS", "World", "WorldArrays", "WorldError"]

#: The obstacle kinds :meth:`World.from_spec` accepts.
OBSTACLE_KINDS = ("segment", "polyline", "polygon", "circle")

#: Most cells a grid may have, whatever the item count.
_MAX_CELLS = 1 << 20


class WorldError(ValueError):
    """An obstacle world, or a point placed in it, is malformed."""


class WorldArrays(NamedTuple):
    """The flat arrays of a :class:`World`, in the layout the compiled kernels take.

    See the module docstring for each field's shape and meaning.
    """

    segments: NDArray[np.float64]
    circles: NDArray[np.float64]
    poly_vertices: NDArray[np.float64]
    poly_offsets: NDArray[np.int64]
    poly_bboxes: NDArray[np.float64]
    bounds: NDArray[np.float64]
    grid: NDArray[np.float64]
    grid_shape: NDArray[np.int64]
    cell_start: NDArray[np.int64]
    cell_items: NDArray[np.int64]


def _fmt(p: Sequence[float]) -> str:
    return "(" + ", ".join(f"{v:g}" for v in p) + ")"


def _points(value: Any, where: str, min_count: int) -> NDArray[np.float64]:
    """Coerce a list of ``[x, y]`` points, with messages that name ``where``."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise WorldError(
            f"{where}: expected a list of [x, y] points in metres, got {value!r}"
        ) from None
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise WorldError(
            f"{where}: expected a list of [x, y] points in metres, got shape {arr.shape}; "
            "write each point as [x, y]"
        )
    if arr.shape[0] < min_count:
        raise WorldError(
            f"{where}: needs at least {min_count} points, got {arr.shape[0]}; add points"
        )
    if not np.all(np.isfinite(arr)):
        bad = int(np.argwhere(~np.isfinite(arr))[0, 0])
        raise WorldError(
            f"{where}: point {bad} is not finite ({arr[bad].tolist()}); use finite numbers"
        )
    return arr


def _check_edges(pts: NDArray[np.float64], where: str, closed: bool) -> None:
    n = pts.shape[0]
    count = n if closed else n - 1
    for i in range(count):
        a, b = pts[i], pts[(i + 1) % n]
        if a[0] == b[0] and a[1] == b[1]:
            raise WorldError(
                f"{where}: points {i} and {(i + 1) % n} are the same point {_fmt(a)}, which "
                "makes a zero-length edge; remove the repeated point"
            )


def _check_polygon(pts: NDArray[np.float64], where: str) -> None:
    n = pts.shape[0]
    _check_edges(pts, where, closed=True)
    rel = pts - pts[0]
    k = int(np.argmax(np.abs(rel).sum(axis=1)))  # a vertex away from vertex 0
    if np.all(rel[:, 0] * rel[k, 1] - rel[:, 1] * rel[k, 0] == 0.0):
        raise WorldError(
            f"{where}: the polygon's {n} vertices are collinear (zero area); "
            "use a polyline for a wall, or spread the vertices"
        )
    q = [(float(px), float(py)) for px, py in pts]
    edges = [(q[i], q[(i + 1) % n]) for i in range(n)]
    for k in range(n):
        a, b, c = pts[k - 1], pts[k], pts[(k + 1) % n]
        cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0])
        dot = (b[0] - a[0]) * (c[0] - b[0]) + (b[1] - a[1]) * (c[1] - b[1])
        if cross == 0.0 and dot < 0.0:
            raise WorldError(
                f"{where}: the edges either side of vertex {k} {_fmt(b)} fold back over each "
                "other, so the polygon is self-intersecting; remove that vertex"
            )
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue  # neighbours through vertex 0
            if segments_intersect(*edges[i], *edges[j]):
                raise WorldError(
                    f"{where}: edges {i} {_fmt(edges[i][0])}-{_fmt(edges[i][1])} and {j} "
                    f"{_fmt(edges[j][0])}-{_fmt(edges[j][1])} intersect, so the polygon is "
                    "self-intersecting; list the vertices in order around the boundary, or "
                    "split it into simple polygons"
                )


def _number(value: Any, where: str, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.floating | np.integer):
        raise WorldError(f"{where}: {name} must be a number in metres, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise WorldError(f"{where}: {name} must be finite, got {v!r}; use a finite number")
    return v


def _circle(value: Any, where: str) -> tuple[float, float, float]:
    if not isinstance(value, Mapping):
        raise WorldError(
            f"{where}: a circle is written {{center: [x, y], radius: r}}, got {value!r}"
        )
    known = ("center", "radius")
    for key in value:
        if key not in known:
            hint = difflib.get_close_matches(str(key), known, n=1, cutoff=0.5)
            did = f" (did you mean {hint[0]!r}?)" if hint else ""
            raise WorldError(
                f"{where}: unknown circle key {key!r}{did}; a circle takes 'center' and 'radius'"
            )
    for key in known:
        if key not in value:
            raise WorldError(f"{where}: the circle is missing {key!r}; add it")
    c = _points([value["center"]], f"{where} center", 1)[0]
    r = _number(value["radius"], where, "radius")
    if r <= 0.0:
        raise WorldError(f"{where}: radius must be > 0 m, got {r:g}; give a positive radius")
    return float(c[0]), float(c[1]), r


def _bounds(value: Any) -> NDArray[np.float64]:
    try:
        b = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        b = np.empty(0)
    if b.shape != (4,):
        raise WorldError(f"bounds: expected [xmin, ymin, xmax, ymax] in metres, got {value!r}")
    if not np.all(np.isfinite(b)):
        raise WorldError(f"bounds: every value must be finite, got {b.tolist()}")
    if not (b[0] < b[2] and b[1] < b[3]):
        raise WorldError(
            f"bounds: need xmin < xmax and ymin < ymax, got {b.tolist()}; "
            "write them as [xmin, ymin, xmax, ymax]"
        )
    return b


@njit(cache=True)
def _fill_grid(
    segments: NDArray[np.float64],
    circles: NDArray[np.float64],
    x0: float,
    y0: float,
    cell: float,
    nx: int,
    ny: int,
    counts_only: bool,
    cell_start: NDArray[np.int64],
    cell_items: NDArray[np.int64],
) -> NDArray[np.int64]:  # pragma: no cover - compiled
    """Count (first pass) or list (second pass) the items touching each cell."""
    counts = np.zeros(nx * ny, dtype=np.int64)
    pad = 1e-9 * cell
    n_seg = segments.shape[0]
    for k in range(n_seg + circles.shape[0]):
        if k < n_seg:
            ax, ay, bx, by = segments[k, 0], segments[k, 1], segments[k, 2], segments[k, 3]
            lox, hix = min(ax, bx), max(ax, bx)
            loy, hiy = min(ay, by), max(ay, by)
        else:
            cx, cy, r = circles[k - n_seg, 0], circles[k - n_seg, 1], circles[k - n_seg, 2]
            lox, hix, loy, hiy = cx - r, cx + r, cy - r, cy + r
        i0 = max(math.floor((lox - pad - x0) / cell), 0)
        i1 = min(math.floor((hix + pad - x0) / cell), nx - 1)
        j0 = max(math.floor((loy - pad - y0) / cell), 0)
        j1 = min(math.floor((hiy + pad - y0) / cell), ny - 1)
        for j in range(j0, j1 + 1):
            for i in range(i0, i1 + 1):
                bx0 = x0 + i * cell - pad
                by0 = y0 + j * cell - pad
                bx1 = x0 + (i + 1) * cell + pad
                by1 = y0 + (j + 1) * cell + pad
                if k < n_seg:
                    hit = segment_box_overlap(ax, ay, bx, by, bx0, by0, bx1, by1)
                else:
                    qx = min(max(cx, bx0), bx1)
                    qy = min(max(cy, by0), by1)
                    hit = math.hypot(cx - qx, cy - qy) <= r + pad
                if hit:
                    c = j * nx + i
                    if not counts_only:
                        cell_items[cell_start[c] + counts[c]] = k
                    counts[c] += 1
    return counts


def _build_grid(
    segments: NDArray[np.float64], circles: NDArray[np.float64], cell_size: float | None
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64], NDArray[np.int64]]:
    n = segments.shape[0] + circles.shape[0]
    if n == 0:
        return (
            np.array([0.0, 0.0, 1.0]),
            np.array([1, 1], dtype=np.int64),
            np.zeros(2, dtype=np.int64),
            np.zeros(0, dtype=np.int64),
        )
    lo = np.full(2, np.inf)
    hi = np.full(2, -np.inf)
    if segments.shape[0]:
        pts = segments.reshape(-1, 2)
        lo = np.minimum(lo, pts.min(axis=0))
        hi = np.maximum(hi, pts.max(axis=0))
    if circles.shape[0]:
        lo = np.minimum(lo, (circles[:, :2] - circles[:, 2:3]).min(axis=0))
        hi = np.maximum(hi, (circles[:, :2] + circles[:, 2:3]).max(axis=0))
    w, h = float(hi[0] - lo[0]), float(hi[1] - lo[1])
    longest = max(w, h)
    if cell_size is None:
        # about one item per cell, never thinner than the longest side / n or / 1024
        cell = max(math.sqrt(w * h / n), longest / n, longest / 1024.0)
    else:
        cell = float(cell_size)
        if not (math.isfinite(cell) and cell > 0.0):
            raise WorldError(f"cell_size must be a finite number of metres > 0, got {cell_size!r}")
    nx = max(1, math.ceil(w / cell))
    ny = max(1, math.ceil(h / cell))
    while nx * ny > _MAX_CELLS:
        cell *= 2.0
        nx = max(1, math.ceil(w / cell))
        ny = max(1, math.ceil(h / cell))
    x0, y0 = float(lo[0]), float(lo[1])
    empty = np.zeros(0, dtype=np.int64)
    counts = _fill_grid(segments, circles, x0, y0, cell, nx, ny, True, empty, empty)
    cell_start = np.zeros(nx * ny + 1, dtype=np.int64)
    np.cumsum(counts, out=cell_start[1:])
    cell_items = np.zeros(int(cell_start[-1]), dtype=np.int64)
    _fill_grid(segments, circles, x0, y0, cell, nx, ny, False, cell_start, cell_items)
    return (
        np.array([x0, y0, cell]),
        np.array([nx, ny], dtype=np.int64),
        cell_start,
        cell_items,
    )


def _readonly(a: NDArray[Any]) -> NDArray[Any]:
    a = np.ascontiguousarray(a)
    a.flags.writeable = False
    return a


class World:
    """An immutable set of obstacles with a spatial index.

    Parameters
    ----------
    segments : sequence of [[x1, y1], [x2, y2]], optional
        Wall segments [m]; both end points must differ.
    polylines : sequence of point lists, optional
        Open chains of walls [m], at least two points each.
    polygons : sequence of point lists, optional
        Simple (non-self-intersecting) filled polygons [m], at least three vertices; a
        repeated first vertex at the end is allowed and dropped.
    circles : sequence of (cx, cy, r), optional
        Filled discs: centre [m] and radius [m] > 0.
    bounds : [xmin, ymin, xmax, ymax], optional
        A rectangular arena [m]; its walls become segments and everything outside it counts
        as obstacle.
    cell_size : float, optional
        Side [m] of the index's grid cells; by default sized for about one item per cell.

    Raises
    ------
    WorldError
        With a message naming the obstacle and the problem, for degenerate segments,
        polygons with fewer than three vertices, self-intersecting polygons, non-positive
        radii or non-finite numbers.

    Examples
    --------
    >>> w = World.from_spec([{"segment": [[0.5, 0.3], [0.5, 0.7]]}], bounds=[-1, -1, 2, 2])
    >>> w.n_segments, w.n_circles
    (5, 0)
    """

    __slots__ = ("_arrays", "_polygons")

    def __init__(
        self,
        segments: Iterable[ArrayLike] = (),
        polylines: Iterable[ArrayLike] = (),
        polygons: Iterable[ArrayLike] = (),
        circles: Iterable[ArrayLike] = (),
        bounds: ArrayLike | None = None,
        cell_size: float | None = None,
    ) -> None:
        entries: list[tuple[str, str, Any]] = []
        entries += [(f"segments[{i}]", "segment", v) for i, v in enumerate(segments)]
        entries += [(f"polylines[{i}]", "polyline", v) for i, v in enumerate(polylines)]
        entries += [(f"polygons[{i}]", "polygon", v) for i, v in enumerate(polygons)]
        for i, v in enumerate(circles):
            where = f"circles[{i}]"
            c = np.asarray(v, dtype=np.float64).reshape(-1)
            if c.shape != (3,):
                raise WorldError(f"{where}: expected (cx, cy, r) in metres, got {v!r}")
            entries.append((where, "circle", {"center": c[:2].tolist(), "radius": float(c[2])}))
        self._init(entries, bounds, cell_size)

    @classmethod
    def from_spec(
        cls,
        obstacles: Sequence[Mapping[str, Any]] | None,
        bounds: ArrayLike | None = None,
        cell_size: float | None = None,
    ) -> World:
        """Build a world from plain data, as a scenario file writes it.

        Parameters
        ----------
        obstacles : sequence of dict or None
            Each one of ``{"segment": [[x1, y1], [x2, y2]]}``, ``{"polyline": [[x, y], ...]}``,
            ``{"polygon": [[x, y], ...]}`` or ``{"circle": {"center": [x, y], "radius": r}}``,
            in metres.
        bounds : [xmin, ymin, xmax, ymax], optional
            A rectangular arena [m].
        cell_size : float, optional
            Grid cell side [m]; see :class:`World`.

        Raises
        ------
        WorldError
            Naming the obstacle by its index, for an unknown kind (with a suggestion) or any
            of the problems :class:`World` rejects.
        """
        entries: list[tuple[str, str, Any]] = []
        if obstacles is None:
            obstacles = []
        if isinstance(obstacles, Mapping | str):
            raise WorldError(
                f"obstacles must be a list of obstacle entries, got {type(obstacles).__name__}"
            )
        for i, ob in enumerate(obstacles):
            where = f"obstacle {i}"
            if not isinstance(ob, Mapping) or len(ob) != 1:
                raise WorldError(
                    f"{where}: expected one key naming the kind ({', '.join(OBSTACLE_KINDS)}), "
                    f"got {ob!r}"
                )
            ((kind, value),) = ob.items()
            if kind not in OBSTACLE_KINDS:
                hint = difflib.get_close_matches(str(kind), OBSTACLE_KINDS, n=1, cutoff=0.5)
                did = f" (did you mean {hint[0]!r}?)" if hint else ""
                raise WorldError(
                    f"{where}: unknown obstacle kind {kind!r}{did}; "
                    f"known kinds: {', '.join(OBSTACLE_KINDS)}"
                )
            entries.append((f"{where} ({kind})", kind, value))
        world = cls.__new__(cls)
        world._init(entries, bounds, cell_size)
        return world

    def _init(
        self, entries: list[tuple[str, str, Any]], bounds: Any, cell_size: float | None
    ) -> None:
        segs: list[NDArray[np.float64]] = []
        circles: list[tuple[float, float, float]] = []
        polys: list[NDArray[np.float64]] = []
        for where, kind, value in entries:
            if kind == "segment":
                pts = _points(value, where, 2)
                if pts.shape[0] != 2:
                    raise WorldError(
                        f"{where}: a segment has exactly 2 end points, got {pts.shape[0]}; "
                        "use a polyline for a chain of walls"
                    )
                if np.array_equal(pts[0], pts[1]):
                    raise WorldError(
                        f"{where}: both end points are {_fmt(pts[0])}, a zero-length segment; "
                        "move one end or remove it (use a circle for a post)"
                    )
                segs.append(pts.reshape(1, 4))
            elif kind == "polyline":
                pts = _points(value, where, 2)
                _check_edges(pts, where, closed=False)
                segs.append(np.hstack([pts[:-1], pts[1:]]))
            elif kind == "polygon":
                pts = _points(value, where, 3)
                if np.array_equal(pts[0], pts[-1]):
                    pts = pts[:-1]
                if pts.shape[0] < 3:
                    raise WorldError(
                        f"{where}: a polygon needs at least 3 distinct vertices, got "
                        f"{pts.shape[0]}; add vertices"
                    )
                _check_polygon(pts, where)
                polys.append(pts)
                segs.append(np.hstack([pts, np.roll(pts, -1, axis=0)]))
            else:
                circles.append(_circle(value, where))
        bnd = np.array([-np.inf, -np.inf, np.inf, np.inf])
        if bounds is not None:
            bnd = _bounds(bounds)
            x0, y0, x1, y1 = bnd.tolist()
            segs.append(
                np.array([[x0, y0, x1, y0], [x1, y0, x1, y1], [x1, y1, x0, y1], [x0, y1, x0, y0]])
            )
        seg_arr = np.vstack(segs) if segs else np.zeros((0, 4))
        circ_arr = np.array(circles, dtype=np.float64).reshape(-1, 3)
        offsets = np.zeros(len(polys) + 1, dtype=np.int64)
        np.cumsum([p.shape[0] for p in polys], out=offsets[1:])
        verts = np.vstack(polys) if polys else np.zeros((0, 2))
        bboxes = (
            np.array([[*p.min(axis=0), *p.max(axis=0)] for p in polys])
            if polys
            else np.zeros((0, 4))
        )
        grid, shape, cell_start, cell_items = _build_grid(seg_arr, circ_arr, cell_size)
        self._arrays = WorldArrays(
            *(
                _readonly(a)
                for a in (
                    seg_arr,
                    circ_arr,
                    verts,
                    offsets,
                    bboxes,
                    bnd,
                    grid,
                    shape,
                    cell_start,
                    cell_items,
                )
            )
        )
        self._polygons = tuple(_readonly(p) for p in polys)

    @property
    def arrays(self) -> WorldArrays:
        """The flat, read-only arrays the compiled kernels take (see the module docstring)."""
        return self._arrays

    @property
    def segments(self) -> NDArray[np.float64]:
        """All segments ``(S, 4)`` ``[x1, y1, x2, y2]`` [m], bound walls included."""
        return self._arrays.segments

    @property
    def circles(self) -> NDArray[np.float64]:
        """All discs ``(C, 3)`` ``[cx, cy, r]`` [m]."""
        return self._arrays.circles

    @property
    def polygons(self) -> tuple[NDArray[np.float64], ...]:
        """The filled polygons, each ``(n, 2)`` [m]."""
        return self._polygons

    @property
    def bounds(self) -> NDArray[np.float64] | None:
        """``[xmin, ymin, xmax, ymax]`` [m], or None for an unbounded world."""
        b = self._arrays.bounds
        return None if math.isinf(b[0]) else b

    @property
    def n_segments(self) -> int:
        """Number of segments, polyline pieces, polygon edges and bound walls."""
        return int(self._arrays.segments.shape[0])

    @property
    def n_circles(self) -> int:
        """Number of discs."""
        return int(self._arrays.circles.shape[0])

    @property
    def grid_shape(self) -> tuple[int, int]:
        """``(nx, ny)``: cells of the spatial index along x and y."""
        nx, ny = self._arrays.grid_shape.tolist()
        return int(nx), int(ny)

    def __repr__(self) -> str:
        nx, ny = self.grid_shape
        b = None if self.bounds is None else self.bounds.tolist()
        return (
            f"World(segments={self.n_segments}, circles={self.n_circles}, "
            f"polygons={len(self._polygons)}, bounds={b}, grid={nx}x{ny})"
        )

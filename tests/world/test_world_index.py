"""The grid index gives the same answers as an independent brute-force numpy implementation."""

import math

import numpy as np
import pytest
from numba import njit

from diffdrive.world import (
    World,
    collides_kernel,
    distance,
    nearest_point,
    raycast,
    raycast_kernel,
    world_distance_kernel,
)

# ---- brute force, written independently of the package (plain numpy over all items) ----


def _inside_polygon(poly, pts):
    # even-odd rule by counting edge crossings of a ray towards -x
    x, y = pts[:, 0:1], pts[:, 1:2]
    a, b = poly, np.roll(poly, -1, axis=0)
    straddle = (a[:, 1] > y) != (b[:, 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xc = a[:, 0] + (y - a[:, 1]) * (b[:, 0] - a[:, 0]) / (b[:, 1] - a[:, 1])
    return (np.sum(straddle & (xc < x), axis=1) % 2) == 1


def brute_distance(segs, circs, polys, bounds, pts):
    a, b = segs[None, :, :2], segs[None, :, 2:]
    p = pts[:, None, :]
    e = b - a
    s = np.clip(np.sum((p - a) * e, -1) / np.sum(e * e, -1), 0.0, 1.0)
    d_seg = np.linalg.norm(p - (a + s[..., None] * e), axis=-1)
    d = d_seg.min(axis=1) if segs.size else np.full(len(pts), np.inf)
    if circs.size:
        d_c = np.linalg.norm(p - circs[None, :, :2], axis=-1) - circs[None, :, 2]
        d = np.minimum(d, np.maximum(d_c, 0.0).min(axis=1))
    inside = np.zeros(len(pts), dtype=bool)
    for poly in polys:
        inside |= _inside_polygon(poly, pts)
    if bounds is not None:
        x, y = pts[:, 0], pts[:, 1]
        inside |= (x < bounds[0]) | (x > bounds[2]) | (y < bounds[1]) | (y > bounds[3])
    return np.where(inside, 0.0, d), inside


def brute_raycast(segs, circs, polys, bounds, origins, angles):
    d = np.stack([np.cos(angles), np.sin(angles)], -1)[:, None, :]
    o = origins[:, None, :]
    a, e = segs[None, :, :2], segs[None, :, 2:] - segs[None, :, :2]
    w = a - o
    den = d[..., 0] * e[..., 1] - d[..., 1] * e[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[..., 0] * e[..., 1] - w[..., 1] * e[..., 0]) / den
        s = (w[..., 0] * d[..., 1] - w[..., 1] * d[..., 0]) / den
    t = np.where((t >= 0) & (s >= 0) & (s <= 1) & (den != 0), t, np.inf)
    best = t.min(axis=1) if segs.size else np.full(len(origins), np.inf)
    if circs.size:
        q = o - circs[None, :, :2]
        bq = np.sum(q * d, -1)
        cq = np.sum(q * q, -1) - circs[None, :, 2] ** 2
        disc = bq * bq - cq
        with np.errstate(invalid="ignore"):
            tc = -bq - np.sqrt(disc)
        tc = np.where((disc >= 0) & (tc >= 0), tc, np.inf)
        tc = np.where(cq <= 0, 0.0, tc)  # starting inside a (solid) disc
        best = np.minimum(best, tc.min(axis=1))
    _, inside = brute_distance(segs, circs, polys, bounds, origins)
    return np.where(inside, 0.0, best)


def random_world(rng, n_seg, n_circ, n_poly, bounded):
    starts = rng.uniform(-5, 5, (n_seg, 2))
    ends = starts + rng.normal(0, 1.0, (n_seg, 2))
    circs = np.column_stack([rng.uniform(-5, 5, (n_circ, 2)), rng.uniform(0.05, 0.6, n_circ)])
    polys = []
    for _ in range(n_poly):
        # a random convex polygon: vertices on a circle, which is always simple
        k = int(rng.integers(3, 8))
        ang = np.sort(rng.uniform(0, 2 * np.pi, k))
        c, r = rng.uniform(-4, 4, 2), rng.uniform(0.2, 1.0)
        polys.append(c + r * np.column_stack([np.cos(ang), np.sin(ang)]))
    bounds = np.array([-6.0, -6.0, 6.5, 6.0]) if bounded else None
    world = World(
        segments=[np.stack([s, e]) for s, e in zip(starts, ends, strict=True)],
        circles=circs,
        polygons=polys,
        bounds=bounds,
    )
    # the brute force gets the same geometry, built here from the inputs
    segs = np.hstack([starts, ends])
    for poly in polys:
        segs = np.vstack([segs, np.hstack([poly, np.roll(poly, -1, axis=0)])])
    if bounded:
        x0, y0, x1, y1 = bounds
        segs = np.vstack(
            [segs, [[x0, y0, x1, y0], [x1, y0, x1, y1], [x1, y1, x0, y1], [x0, y1, x0, y0]]]
        )
    return world, segs, circs, polys, bounds


@pytest.mark.parametrize("seed", range(12))
def test_grid_distance_equals_brute_force(seed):
    rng = np.random.default_rng(seed)
    n_seg = int(rng.integers(1, 200))
    world, segs, circs, polys, bounds = random_world(
        rng, n_seg, int(rng.integers(0, 20)), int(rng.integers(0, 4)), seed % 2 == 0
    )
    pts = rng.uniform(-8, 8, (500, 2))
    expected, _ = brute_distance(segs, circs, polys, bounds, pts)
    got = distance(world, pts)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)
    # the nearest point is at the reported distance from the query
    p = nearest_point(world, pts)
    np.testing.assert_allclose(np.linalg.norm(p - pts, axis=-1), got, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("seed", range(12))
def test_grid_raycast_equals_brute_force(seed):
    rng = np.random.default_rng(100 + seed)
    world, segs, circs, polys, bounds = random_world(
        rng,
        int(rng.integers(1, 200)),
        int(rng.integers(0, 20)),
        int(rng.integers(0, 4)),
        seed % 2 == 1,
    )
    origins = rng.uniform(-8, 8, (500, 2))
    angles = rng.uniform(-np.pi, np.pi, 500)
    expected = brute_raycast(segs, circs, polys, bounds, origins, angles)
    got = raycast(world, origins, angles)
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)
    # a finite max_range cuts off exactly the hits beyond it
    limited = raycast(world, origins, angles, max_range=2.0)
    np.testing.assert_array_equal(limited, np.where(expected <= 2.0, got, np.inf))


@pytest.mark.parametrize("cell_size", [0.05, 0.7, 50.0])
def test_results_do_not_depend_on_cell_size(cell_size):
    rng = np.random.default_rng(7)
    segs = [np.stack([s, s + rng.normal(0, 1, 2)]) for s in rng.uniform(-3, 3, (60, 2))]
    circs = np.column_stack([rng.uniform(-3, 3, (10, 2)), rng.uniform(0.1, 0.4, 10)])
    default = World(segments=segs, circles=circs)
    custom = World(segments=segs, circles=circs, cell_size=cell_size)
    pts = rng.uniform(-5, 5, (300, 2))
    ang = rng.uniform(-np.pi, np.pi, 300)
    np.testing.assert_allclose(distance(custom, pts), distance(default, pts), rtol=1e-13)
    np.testing.assert_allclose(raycast(custom, pts, ang), raycast(default, pts, ang), rtol=1e-12)


def test_large_world_is_indexed():
    rng = np.random.default_rng(3)
    s = rng.uniform(0, 10, (1000, 2))
    w = World(segments=[np.stack([a, a + rng.normal(0, 0.2, 2)]) for a in s])
    nx, ny = w.grid_shape
    assert nx * ny >= 100
    # each cell holds a small fraction of the segments
    per_cell = np.diff(w.arrays.cell_start)
    assert per_cell.max() < 100


def test_arrays_are_read_only():
    w = World(segments=[[[0, 0], [1, 0]]], circles=[[3, 3, 1]])
    for a in w.arrays:
        assert not a.flags.writeable
    with pytest.raises(ValueError, match="read-only"):
        w.segments[0, 0] = 5.0


@njit
def _loop(w, x, y, theta):
    # what a compiled simulator does each step: query the world with scalars
    d, px, py = world_distance_kernel(w, x, y)
    r = raycast_kernel(w, x, y, theta, math.inf)
    hit = collides_kernel(w, x, y, 0.1)
    return d, px, py, r, hit


def test_kernels_callable_from_compiled_code():
    w = World.from_spec([{"segment": [[0.5, 0.3], [0.5, 0.7]]}], bounds=[-1, -1, 2, 2])
    # from (0, 0.5): the wall is 0.5 ahead and the nearest point is (0.5, 0.5)
    d, px, py, r, hit = _loop(w.arrays, 0.0, 0.5, 0.0)
    assert (d, px, py) == pytest.approx((0.5, 0.5, 0.5))
    assert r == pytest.approx(0.5)
    assert not hit
    # heading down from there the ray meets the bottom bound at y = -1
    assert _loop(w.arrays, 0.0, 0.5, -math.pi / 2)[3] == pytest.approx(1.5)
    assert _loop(w.arrays, 0.45, 0.5, 0.0)[4]

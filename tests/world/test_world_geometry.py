"""Analytic cases for the world's queries: segments, rays, circles, polygons, bounds."""

import math

import numpy as np
import pytest

from diffdrive.world import (
    World,
    collides,
    distance,
    nearest_point,
    point_in_polygon,
    raycast,
)
from diffdrive.world.geometry import ray_circle, ray_segment, segments_intersect

SQRT2 = math.sqrt(2.0)


@pytest.fixture
def bar():
    # one segment from (0, 0) to (2, 0)
    return World(segments=[[[0.0, 0.0], [2.0, 0.0]]])


def test_distance_to_segment_interior(bar):
    # (1, 1) projects onto the interior at (1, 0): distance 1
    assert distance(bar, [1.0, 1.0]) == pytest.approx(1.0, abs=1e-15)
    np.testing.assert_allclose(nearest_point(bar, [1.0, 1.0]), [1.0, 0.0], atol=1e-15)
    # from below as well: (0.5, -0.25) -> (0.5, 0), distance 0.25
    assert distance(bar, [0.5, -0.25]) == pytest.approx(0.25, abs=1e-15)


def test_distance_to_segment_end_points(bar):
    # (3, 1) is past the (2, 0) end: sqrt(1 + 1)
    assert distance(bar, [3.0, 1.0]) == pytest.approx(SQRT2, rel=1e-15)
    np.testing.assert_allclose(nearest_point(bar, [3.0, 1.0]), [2.0, 0.0])
    # (-3, -4) is past the (0, 0) end: a 3-4-5 triangle
    assert distance(bar, [-3.0, -4.0]) == pytest.approx(5.0, rel=1e-15)
    np.testing.assert_allclose(nearest_point(bar, [-3.0, -4.0]), [0.0, 0.0])


def test_point_on_segment_is_at_zero(bar):
    assert distance(bar, [1.5, 0.0]) == 0.0


def test_distance_far_outside_the_grid(bar):
    # the index covers only [0, 2] x [0, 0]; a far point still finds the (2, 0) end
    assert distance(bar, [100.0, 50.0]) == pytest.approx(math.hypot(98.0, 50.0), rel=1e-14)


def test_batched_shapes_and_pose_input(bar):
    pts = np.zeros((4, 5, 3))
    pts[..., 1] = 1.0
    d = distance(bar, pts)
    assert d.shape == (4, 5)
    assert np.all(d == 1.0)
    assert nearest_point(bar, pts).shape == (4, 5, 2)


def test_ray_hits_segment_at_known_point():
    # wall x = 1, -1 <= y <= 2; a 45 degree ray from the origin meets it at (1, 1)
    w = World(segments=[[[1.0, -1.0], [1.0, 2.0]]])
    assert raycast(w, [0.0, 0.0], math.pi / 4) == pytest.approx(SQRT2, rel=1e-14)
    # straight ahead at (1, 0)
    assert raycast(w, [0.0, 0.0], 0.0) == pytest.approx(1.0, rel=1e-15)
    # at 70 degrees the ray reaches x = 1 at y = tan(70 deg) = 2.75 > 2: a miss
    assert raycast(w, [0.0, 0.0], math.radians(70.0)) == math.inf
    # pointing away: a miss
    assert raycast(w, [0.0, 0.0], math.pi) == math.inf


def test_ray_through_a_segment_end_point():
    # segment (1, 1)-(3, 1); the 45 degree ray from the origin grazes its left end
    w = World(segments=[[[1.0, 1.0], [3.0, 1.0]]])
    assert raycast(w, [0.0, 0.0], math.pi / 4) == pytest.approx(SQRT2, rel=1e-12)


def test_parallel_and_collinear_rays():
    w = World(segments=[[[1.0, 0.0], [2.0, 0.0]]])
    # parallel, one metre above the segment's line: never meets it
    assert raycast(w, [0.0, 1.0], 0.0) == math.inf
    # collinear, approaching: hits the near end at distance 2
    assert raycast(w, [-1.0, 0.0], 0.0) == pytest.approx(2.0)
    # collinear, from the far side: the near end is now (2, 0), distance 1
    assert raycast(w, [3.0, 0.0], math.pi) == pytest.approx(1.0)
    # collinear, pointing away: a miss
    assert raycast(w, [3.0, 0.0], 0.0) == math.inf
    # starting on the segment: hit at once
    assert raycast(w, [1.5, 0.0], 0.0) == 0.0


def test_scalar_ray_primitives_directly():
    # ray along +x from (0, 0.5) through the vertical segment x = 2, 0 <= y <= 1
    assert ray_segment(0.0, 0.5, 1.0, 0.0, 2.0, 0.0, 2.0, 1.0) == 2.0
    # same segment seen along +y: parallel and off its line
    assert ray_segment(0.0, 0.5, 0.0, 1.0, 2.0, 0.0, 2.0, 1.0) == math.inf
    # disc centre (3, 0) radius 1 along +x from the origin: enters at x = 2
    assert ray_circle(0.0, 0.0, 1.0, 0.0, 3.0, 0.0, 1.0) == 2.0


def test_tangent_ray_touches_circle():
    # disc centre (0, 1) radius 1; the x axis touches it at (0, 0). From (-5, 0):
    # |o - c|^2 - r^2 = 26 - 1 = 25, b = (o - c).d = -5, discriminant 25 - 25 = 0, t = 5
    w = World(circles=[[0.0, 1.0, 1.0]])
    assert raycast(w, [-5.0, 0.0], 0.0) == 5.0
    # a millimetre lower the ray passes under the disc
    assert raycast(w, [-5.0, -1e-3], 0.0) == math.inf
    # through the centre: enters at x = -1, distance 4
    assert raycast(w, [-5.0, 1.0], 0.0) == pytest.approx(4.0)
    # the disc is behind this ray
    assert raycast(w, [-5.0, 1.0], math.pi) == math.inf
    # starting inside the disc: hit at once
    assert raycast(w, [0.0, 1.5], 0.3) == 0.0


def test_circle_distance_and_nearest_point():
    # unit disc at the origin; from (3, 4) the nearest point is (0.6, 0.8), 5 - 1 = 4 away
    w = World(circles=[[0.0, 0.0, 1.0]])
    assert distance(w, [3.0, 4.0]) == pytest.approx(4.0)
    np.testing.assert_allclose(nearest_point(w, [3.0, 4.0]), [0.6, 0.8], rtol=1e-14)
    # inside the (solid) disc the distance is zero and the nearest point is the point itself
    assert distance(w, [0.2, -0.3]) == 0.0
    np.testing.assert_array_equal(nearest_point(w, [0.2, -0.3]), [0.2, -0.3])


def test_polygon_contains_points():
    square = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
    w = World(polygons=[square])
    # inside: zero distance, a collision for any radius
    assert distance(w, [1.0, 1.0]) == 0.0
    assert collides(w, [1.0, 1.0], 0.0)
    # outside: distance to the x = 2 edge
    assert distance(w, [3.0, 1.0]) == pytest.approx(1.0)
    assert not collides(w, [3.0, 1.0], 0.5)
    # a ray from inside starts in collision
    assert raycast(w, [1.0, 1.0], 0.0) == 0.0
    # from outside it stops at the edge
    assert raycast(w, [-1.0, 1.0], 0.0) == pytest.approx(1.0)


def test_point_in_concave_polygon():
    # an L: the square [0, 2]^2 without its top-right quarter [1, 2]^2
    ell = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]
    inside = point_in_polygon(ell, [[0.5, 0.5], [1.5, 0.5], [0.5, 1.5], [1.5, 1.5], [3, 0.5]])
    assert inside.tolist() == [True, True, True, False, False]
    w = World(polygons=[ell])
    # the notch is free space: from (1.5, 1.5) the nearest edges are 0.5 away
    assert distance(w, [1.5, 1.5]) == pytest.approx(0.5)


def test_closing_vertex_is_accepted():
    w = World.from_spec([{"polygon": [[0, 0], [1, 0], [1, 1], [0, 0]]}])
    assert w.polygons[0].shape == (3, 2)
    assert w.n_segments == 3


def test_bounds_are_walls_and_outside_is_obstacle():
    w = World(bounds=[0.0, 0.0, 4.0, 3.0])
    assert w.n_segments == 4
    # (1, 1) is 1 m from both the left and the bottom wall
    assert distance(w, [1.0, 1.0]) == pytest.approx(1.0)
    assert distance(w, [2.0, 2.5]) == pytest.approx(0.5)
    # outside the arena counts as inside an obstacle
    assert distance(w, [5.0, 1.0]) == 0.0
    assert collides(w, [5.0, 1.0], 0.0)
    # rays end on the walls
    assert raycast(w, [1.0, 1.0], 0.0) == pytest.approx(3.0)
    assert raycast(w, [1.0, 1.0], math.pi / 2) == pytest.approx(2.0)
    assert raycast(w, [1.0, 1.0], math.pi) == pytest.approx(1.0)


def test_collision_at_exact_radius():
    # wall x = 1; a disc at (0.5, 0) is exactly 0.5 m away (all numbers exact in binary)
    w = World(segments=[[[1.0, -1.0], [1.0, 1.0]]])
    assert distance(w, [0.5, 0.0]) == 0.5
    assert collides(w, [0.5, 0.0, 1.0], 0.5)  # contact counts as collision
    assert not collides(w, [0.5, 0.0, 1.0], 0.4999)
    assert not collides(w, [0.25, 0.0], 0.5)  # 0.75 m away
    # beyond the wall's end: (2, 2) is sqrt(2) from the end (1, 1)
    assert collides(w, [2.0, 2.0], 1.415)
    assert not collides(w, [2.0, 2.0], 1.414)


def test_max_range_limits_hits():
    w = World(segments=[[[1.0, -1.0], [1.0, 1.0]]])
    assert raycast(w, [0.0, 0.0], 0.0, max_range=0.5) == math.inf
    assert raycast(w, [0.0, 0.0], 0.0, max_range=1.0) == 1.0


def test_rays_entering_the_index_from_outside():
    w = World(segments=[[[0.0, 0.0], [0.0, 1.0]]])
    assert raycast(w, [-10.0, 0.5], 0.0) == pytest.approx(10.0)
    assert raycast(w, [-10.0, 5.0], 0.0) == math.inf
    assert raycast(w, [10.0, 0.25], math.pi) == pytest.approx(10.0)
    # vertical ray (cos(pi/2) is 6e-17, not zero) onto a horizontal segment
    h = World(segments=[[[0.0, 0.0], [1.0, 0.0]]])
    assert raycast(h, [0.5, -5.0], math.pi / 2) == pytest.approx(5.0)


def test_raycast_broadcasts_origins_against_angles():
    w = World(bounds=[-1.0, -1.0, 1.0, 1.0])
    angles = np.array([0.0, math.pi / 2, math.pi, -math.pi / 2])
    r = raycast(w, np.zeros((3, 1, 2)), angles)
    assert r.shape == (3, 4)
    np.testing.assert_allclose(r, 1.0, rtol=1e-14)


def test_empty_world():
    w = World()
    assert distance(w, [0.0, 0.0]) == math.inf
    assert np.all(np.isnan(nearest_point(w, [0.0, 0.0])))
    assert raycast(w, [0.0, 0.0], 1.0) == math.inf
    assert not collides(w, [0.0, 0.0], 10.0)


def test_segments_intersect_cases():
    assert segments_intersect((0, 0), (2, 0), (1, 0), (3, 0))  # collinear overlap
    assert segments_intersect((0, 0), (1, 0), (1, 0), (1, 1))  # shared end point
    assert not segments_intersect((0, 0), (1, 0), (2, 0), (3, 0))  # collinear, apart
    assert not segments_intersect((0, 0), (1, 1), (1, 0), (2, -1))


def test_bad_query_arguments():
    w = World(circles=[[0.0, 0.0, 1.0]])
    with pytest.raises(ValueError, match="shape"):
        distance(w, [1.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match="radius"):
        collides(w, [3.0, 0.0], -1.0)
    with pytest.raises(ValueError, match="max_range"):
        raycast(w, [3.0, 0.0], 0.0, max_range=-1.0)

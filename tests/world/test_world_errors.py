"""Bad worlds and badly placed starts and goals give WorldError with informative messages."""

import math

import pytest

from diffdrive.world import World, WorldError, check_free


def test_world_error_is_a_value_error():
    assert issubclass(WorldError, ValueError)


def test_degenerate_segment_names_the_obstacle():
    spec = [{"segment": [[0, 0], [1, 0]]}, {"segment": [[2, 3], [2, 3]]}]
    with pytest.raises(WorldError, match=r"obstacle 1 \(segment\).*zero-length.*move one end"):
        World.from_spec(spec)


def test_segment_with_three_points():
    with pytest.raises(WorldError, match=r"exactly 2 end points.*polyline"):
        World.from_spec([{"segment": [[0, 0], [1, 0], [2, 0]]}])


def test_polyline_with_repeated_point():
    with pytest.raises(WorldError, match=r"obstacle 0 \(polyline\): points 1 and 2.*repeated"):
        World.from_spec([{"polyline": [[0, 0], [1, 0], [1, 0], [2, 1]]}])


def test_polygon_needs_three_vertices():
    with pytest.raises(WorldError, match=r"obstacle 0 \(polygon\).*at least 3"):
        World.from_spec([{"polygon": [[0, 0], [1, 0]]}])
    # a triangle written closed still has three distinct vertices; two written closed do not
    with pytest.raises(WorldError, match="at least 3"):
        World.from_spec([{"polygon": [[0, 0], [1, 0], [0, 0]]}])


def test_self_intersecting_polygon_names_the_edges():
    # a bow tie: edge 0 (0,0)-(1,1) crosses edge 2 (1,0)-(0,1)
    bowtie = [[0, 0], [1, 1], [1, 0], [0, 1]]
    with pytest.raises(WorldError, match=r"obstacle 2 \(polygon\): edges 0 .* and 2 .*self-inter"):
        World.from_spec([{"circle": {"center": [5, 5], "radius": 1}}] * 2 + [{"polygon": bowtie}])


def test_folded_polygon_is_self_intersecting():
    with pytest.raises(WorldError, match="self-intersecting"):
        World(polygons=[[[0, 0], [2, 0], [1, 0], [1, 1]]])


def test_collinear_polygon_has_zero_area():
    with pytest.raises(WorldError, match=r"polygons\[0\].*zero area.*polyline"):
        World(polygons=[[[0, 0], [1, 0], [2, 0]]])


@pytest.mark.parametrize("radius", [0.0, -0.5])
def test_non_positive_radius(radius):
    with pytest.raises(WorldError, match=r"obstacle 0 \(circle\): radius must be > 0"):
        World.from_spec([{"circle": {"center": [0, 0], "radius": radius}}])


def test_circle_key_typo_suggests_the_key():
    with pytest.raises(WorldError, match="unknown circle key 'centre' \\(did you mean 'center'"):
        World.from_spec([{"circle": {"centre": [0, 0], "radius": 1}}])
    with pytest.raises(WorldError, match="missing 'radius'"):
        World.from_spec([{"circle": {"center": [0, 0]}}])


@pytest.mark.parametrize("bad", [math.nan, math.inf])
def test_non_finite_numbers(bad):
    with pytest.raises(WorldError, match=r"obstacle 0 \(polyline\): point 1 is not finite"):
        World.from_spec([{"polyline": [[0, 0], [bad, 1], [2, 2]]}])
    with pytest.raises(WorldError, match="radius must be finite"):
        World.from_spec([{"circle": {"center": [0, 0], "radius": bad}}])


def test_unknown_kind_suggests_the_closest():
    with pytest.raises(
        WorldError, match="unknown obstacle kind 'polygn' \\(did you mean 'polygon'"
    ):
        World.from_spec([{"segment": [[0, 0], [1, 0]]}, {"polygn": [[0, 0], [1, 0], [1, 1]]}])
    with pytest.raises(WorldError, match="obstacle 0: unknown obstacle kind 'blob'; known kinds"):
        World.from_spec([{"blob": 1}])


def test_entry_with_two_kinds():
    with pytest.raises(WorldError, match="obstacle 0: expected one key"):
        World.from_spec([{"segment": [[0, 0], [1, 0]], "circle": {}}])


def test_points_not_pairs():
    with pytest.raises(WorldError, match=r"\[x, y\]"):
        World.from_spec([{"polyline": [[0, 0, 0], [1, 0, 0]]}])
    with pytest.raises(WorldError, match=r"\[x, y\]"):
        World.from_spec([{"segment": "wall"}])


@pytest.mark.parametrize(
    ("bounds", "match"),
    [
        ([0, 0, 1], "xmin, ymin, xmax, ymax"),
        ([1, 0, 0, 1], "xmin < xmax"),
        ([0, 0, 1, math.nan], "finite"),
    ],
)
def test_bad_bounds(bounds, match):
    with pytest.raises(WorldError, match=match):
        World(bounds=bounds)


def test_check_free_inside_an_obstacle():
    w = World.from_spec([{"polygon": [[0, 0], [1, 0], [1, 1], [0, 1]]}])
    with pytest.raises(
        WorldError, match=r"start \(0.5, 0.5\) is inside an obstacle.*move the start"
    ):
        check_free(w, [0.5, 0.5, 0.0], 0.05)


def test_check_free_too_close():
    # the wall x = 0.5, 0.3 <= y <= 0.7 of thesis Fig 5.4; a goal at (0.45, 0.5) is 0.05 m away
    w = World.from_spec([{"segment": [[0.5, 0.3], [0.5, 0.7]]}])
    with pytest.raises(WorldError, match=r"goal \(0.45, 0.5\) is 0.05 m .*robot radius 0.06"):
        check_free(w, [0.45, 0.5], 0.06, what="goal")
    # the thesis's start and goal are clear; the clearance is returned
    assert check_free(w, [0.0, 0.0, 0.0], 0.06) == pytest.approx(math.hypot(0.5, 0.3))
    assert check_free(w, [1.0, 1.0], 0.06, what="goal") == pytest.approx(math.hypot(0.5, 0.3))


def test_check_free_outside_bounds():
    w = World(bounds=[0, 0, 1, 1])
    with pytest.raises(WorldError, match="outside the world's bounds"):
        check_free(w, [2.0, 0.5])
    with pytest.raises(WorldError, match="finite"):
        check_free(w, [math.nan, 0.5])

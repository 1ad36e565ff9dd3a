"""The robot grid against a brute-force search."""

import numpy as np
import pytest

from diffdrive.multi.grid import grid_arrays, grid_build, grid_query, n_buckets


def test_bucket_count_is_a_power_of_two_at_least_twice_the_robots():
    for n in (0, 1, 2, 3, 100, 1000, 1025):
        b = n_buckets(n)
        assert b & (b - 1) == 0
        assert b >= max(2, 2 * n)
        assert b < max(4, 4 * n)


@pytest.mark.parametrize("n", [1, 7, 300])
@pytest.mark.parametrize("h", [0.05, 0.4, 3.0])
def test_query_finds_exactly_the_robots_within_the_radius(n, h):
    rng = np.random.default_rng(n)
    xy = rng.uniform(-5.0, 5.0, size=(n, 2))
    cells, bucket, start, items = grid_arrays(n)
    grid_build(xy, h, cells, bucket, start, items)
    out = np.zeros(n, dtype=np.int64)
    for _ in range(40):
        x, y = rng.uniform(-6.0, 6.0, size=2)
        radius = rng.uniform(0.0, h)  # queries up to the cell size (3 x 3 cells at most)
        skip = int(rng.integers(-1, n))
        m = grid_query(xy, h, cells, start, items, x, y, radius, skip, out)
        found = sorted(out[:m].tolist())
        d2 = (xy[:, 0] - x) ** 2 + (xy[:, 1] - y) ** 2
        expected = sorted(int(j) for j in np.nonzero(d2 <= radius * radius)[0] if j != skip)
        assert found == expected
        assert len(set(found)) == len(found)  # no robot twice (buckets shared by cells)

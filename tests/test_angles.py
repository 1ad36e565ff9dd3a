import math

import numpy as np
import pytest

from diffdrive.angles import angle_diff, wrap_angle, wrap_to_pi


@pytest.mark.parametrize(
    ("angle", "expected"),
    [
        (0.0, 0.0),
        (math.pi, math.pi),  # the interval is (-pi, pi]: pi stays
        (-math.pi, math.pi),  # and -pi maps onto pi
        (3 * math.pi, math.pi),
        (1.5 * math.pi, -0.5 * math.pi),
        (-1.5 * math.pi, 0.5 * math.pi),
        (2 * math.pi + 0.1, 0.1),
        (-7.0, -7.0 + 2 * math.pi),
    ],
)
def test_wrap_known_values(angle, expected):
    assert wrap_to_pi(angle) == pytest.approx(expected, abs=1e-12)
    assert wrap_angle(angle) == pytest.approx(expected, abs=1e-12)


def test_wrap_array_in_interval_and_same_angle():
    a = np.linspace(-50, 50, 10001)
    w = wrap_to_pi(a)
    assert w.shape == a.shape
    assert np.all(w > -math.pi)
    assert np.all(w <= math.pi)
    # same direction: the difference is a whole number of turns
    turns = (a - w) / (2 * math.pi)
    assert np.allclose(turns, np.round(turns), atol=1e-9)


def test_compiled_and_numpy_wraps_agree_bit_for_bit():
    a = np.random.default_rng(0).uniform(-100, 100, 1000)
    assert all(wrap_angle(float(x)) == wrap_to_pi(float(x)) for x in a)


def test_angle_diff_takes_the_short_way():
    assert angle_diff(0.1, 2 * math.pi - 0.1) == pytest.approx(0.2)
    assert angle_diff(-3.0, 3.0) == pytest.approx(2 * math.pi - 6.0)

"""odometry_update's defaults and input checks (survivors of a mutation run, killed here)."""

import math

import pytest

from diffdrive.odometry import odometry_update


def test_defaults_are_the_thesis_robot():
    # R = 19 mm, 20 ticks per revolution: 20 ticks on both wheels are one revolution,
    # 2 pi * 0.019 m straight ahead; -10 / +10 ticks turn by 20 * (2 pi 0.019 / 20) / 0.099
    assert odometry_update([0, 0, 0], [20, 20]) == pytest.approx([2 * math.pi * 0.019, 0, 0])
    turn = 20 * (2 * math.pi * 0.019 / 20) / 0.099
    assert odometry_update([0, 0, 0], [-10, 10]) == pytest.approx([0, 0, turn])


@pytest.mark.parametrize(
    "kwargs",
    [
        {"ticks_per_rev": -20},
        {"ticks_per_rev": 0},
        {"wheel_radius": -0.019},
        {"wheel_separation": -0.099},
    ],
)
def test_geometry_must_be_positive(kwargs):
    with pytest.raises(ValueError, match="positive"):
        odometry_update([0, 0, 0], [1, 1], **kwargs)


@pytest.mark.parametrize(
    ("pose", "ticks"),
    [
        ([0, 0], [1, 1]),  # a pose without a heading
        ([0, 0, 0], [1, 1, 1]),  # three wheels
        ([0, 0, 0], [[1, 1, 1]] * 2),
        ([0, 0, 0], [[1]] * 2),
    ],
)
def test_shapes_are_checked(pose, ticks):
    with pytest.raises(ValueError, match=r"\(3,\)"):
        odometry_update(pose, ticks)

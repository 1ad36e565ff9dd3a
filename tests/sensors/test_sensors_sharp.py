"""The Sharp GP2Y0A02YK0F model: characteristic, ADC, inverse, beam and seeded noise."""

import math

import numpy as np
import pytest
from numba import njit

from diffdrive.params import ParameterError
from diffdrive.sensors import (
    SHARP_TABLE_DISTANCE_M,
    SHARP_TABLE_VOLTAGE_V,
    SharpGP2Y0A02,
    adc_count_kernel,
    adc_to_distance,
    distance_to_voltage,
    sharp_adc_to_distance_kernel,
    sharp_voltage_kernel,
    voltage_to_count,
)
from diffdrive.world import World, raycast_kernel

WALL_X = 0.5


@pytest.fixture
def wall():
    # a long wall x = 0.5
    return World(segments=[[[WALL_X, -5.0], [WALL_X, 5.0]]])


def test_characteristic_is_monotone_decreasing_over_rated_range():
    d = np.linspace(0.20, 1.50, 1301)
    v = distance_to_voltage(d)
    assert np.all(np.diff(v) < 0.0)
    # the datasheet's typical end values: about 2.45 V at 20 cm, 0.4 V at 150 cm
    assert v[0] == pytest.approx(2.45, abs=1e-12)
    assert v[-1] == pytest.approx(0.40, abs=1e-12)


def test_short_range_branch_rises_then_falls():
    # from 0 to the 15 cm peak the voltage rises; it is 0 V at contact
    d = np.linspace(0.0, 0.15, 151)
    v = distance_to_voltage(d)
    assert v[0] == 0.0
    assert np.all(np.diff(v) > 0.0)
    peak = float(distance_to_voltage(0.15))
    assert peak == pytest.approx(2.75)
    assert peak == distance_to_voltage(np.linspace(0, 1.5, 3001)).max()


def test_table_follows_the_documented_hyperbola():
    # the module docstring says the rated branch is near V = a/(d + b) + c
    d = SHARP_TABLE_DISTANCE_M[SHARP_TABLE_DISTANCE_M >= 0.2]
    v = SHARP_TABLE_VOLTAGE_V[SHARP_TABLE_DISTANCE_M >= 0.2]
    fit = 0.972 / (d + 0.169) - 0.182
    np.testing.assert_allclose(v, fit, atol=0.02)
    assert SHARP_TABLE_DISTANCE_M.shape == SHARP_TABLE_VOLTAGE_V.shape
    assert not SHARP_TABLE_VOLTAGE_V.flags.writeable


def test_beyond_rated_range_falls_as_one_over_d():
    assert float(distance_to_voltage(3.0)) == pytest.approx(0.2)
    assert float(distance_to_voltage(math.inf)) == 0.0


def test_adc_quantisation():
    # floor(V * 1024 / 5): 2.45 V -> 501.76 -> 501; the top clips at 1023, negatives at 0
    assert voltage_to_count([2.45, 5.0, 7.0, -0.1, 0.0]).tolist() == [501, 1023, 1023, 0, 0]
    assert adc_count_kernel(2.45, 5.0, 10) == 501
    assert adc_count_kernel(1.0, 5.0, 8) == 51  # 1 * 256 / 5 = 51.2
    # the compiled count clips too: at and above the reference the largest code, 2^bits - 1
    # (0x3FF for the ATmega328P's 10-bit ADC), never 2^bits
    assert adc_count_kernel(5.0, 5.0, 10) == 1023
    assert adc_count_kernel(7.0, 5.0, 10) == 1023
    assert adc_count_kernel(5.0, 5.0, 8) == 255


def test_inverse_round_trips_within_one_count():
    lo = int(voltage_to_count(0.40)) + 1
    hi = int(voltage_to_count(2.45)) - 1
    counts = np.arange(lo, hi + 1)
    assert counts.size > 350  # the rated branch spans about 420 counts
    d, near, far = adc_to_distance(counts)
    assert not near.any()
    assert not far.any()
    back = voltage_to_count(distance_to_voltage(d))
    assert np.max(np.abs(back - counts)) <= 1
    # and distances come back to within one count's worth of distance
    dist = np.linspace(0.21, 1.49, 500)
    c = voltage_to_count(distance_to_voltage(dist))
    d2, _, _ = adc_to_distance(c)
    assert np.all(np.abs(voltage_to_count(distance_to_voltage(d2)) - c) <= 1)


def test_inverse_flags():
    d, near, far = adc_to_distance([1023, 560, 0, 60])
    # 560 counts = 2.73 V: above the 20 cm voltage
    assert near.tolist() == [True, True, False, False]
    # 60 counts = 0.30 V: below the 150 cm voltage; so is 0
    assert far.tolist() == [False, False, True, True]
    assert d.tolist() == [0.2, 0.2, 1.5, 1.5]


def test_thesis_threshold_of_400_counts_is_about_29_cm():
    # listing A.3 takes "> 400" to mean "20 cm ahead"; on the typical curve it is nearer 29 cm
    d, near, far = adc_to_distance(400)
    assert 0.28 < float(d) < 0.30
    assert not near
    assert not far


def test_short_range_is_ambiguous():
    # an object at 8 cm reads like one beyond 20 cm: the inverse cannot tell them apart
    c = voltage_to_count(distance_to_voltage(0.08))
    d, near, far = adc_to_distance(c)
    assert float(d) > 0.2
    assert not near
    assert not far


def test_sense_wall_ahead(wall):
    s = SharpGP2Y0A02(noise_std=0.0)
    r = s.sense(wall, [0.0, 0.0, 0.0], np.random.default_rng(1))
    assert r.true_distance == 0.5
    assert r.voltage == pytest.approx(1.27)
    # 1.27 V * 1024 / 5 = 260.1
    assert r.adc == 260
    assert r.distance == pytest.approx(0.5, abs=0.002)
    assert not r.too_close
    assert not r.out_of_range


def test_sense_uses_the_mount(wall):
    # mounted 0.1 m ahead of the centre: the wall is 0.4 m from the sensor
    front = SharpGP2Y0A02(mount=(0.1, 0.0, 0.0), noise_std=0.0)
    assert front.sense(wall, [0.0, 0.0, 0.0], None).true_distance == pytest.approx(0.4)
    # mounted 5 cm to the left and looking left on a robot facing -y: the robot's left is
    # +x, so the sensor sits at (0.05, 0) and looks along +x, 0.45 m from the wall
    side = SharpGP2Y0A02(mount=(0.0, 0.05, math.pi / 2), noise_std=0.0)
    r = side.sense(wall, [0.0, 0.0, -math.pi / 2], None)
    assert r.true_distance == pytest.approx(0.45)


def test_too_close_and_nothing_in_view(wall):
    s = SharpGP2Y0A02(noise_std=0.0)
    r = s.sense(wall, [WALL_X - 0.17, 0.0, 0.0], None)  # 17 cm: above the 20 cm voltage
    assert r.too_close
    r = s.sense(wall, [0.0, 0.0, math.pi], None)  # facing away: nothing in view, 0 V
    assert r.true_distance == math.inf
    assert r.adc == 0
    assert r.out_of_range


def test_multi_ray_beam_takes_nearest_hit():
    # a 4 mm post 1 m ahead and 2.5 cm to the side: the single ray misses; of five rays over
    # +-0.05 rad, the one at +0.025 rad passes within 0.3 mm of the post's centre
    w = World(circles=[[1.0, 0.025, 0.004]])
    narrow = SharpGP2Y0A02(noise_std=0.0)
    wide = SharpGP2Y0A02(noise_std=0.0, rays=5, beam_half_angle=0.05)
    assert narrow.sense(w, [0, 0, 0], None).true_distance == math.inf
    assert wide.sense(w, [0, 0, 0], None).true_distance < 1.0


def test_noise_is_seeded(wall):
    s = SharpGP2Y0A02(noise_std=0.02)
    poses = np.zeros((50, 3))
    a = s.sense(wall, poses, np.random.default_rng(42))
    b = s.sense(wall, poses, np.random.default_rng(42))
    c = s.sense(wall, poses, np.random.default_rng(43))
    np.testing.assert_array_equal(a.voltage, b.voltage)
    np.testing.assert_array_equal(a.adc, b.adc)
    assert not np.array_equal(a.voltage, c.voltage)
    # the noise has the configured spread about the noise-free 1.27 V
    many = s.sense(wall, np.zeros((4000, 3)), np.random.default_rng(0)).voltage
    assert np.mean(many) == pytest.approx(1.27, abs=0.002)
    assert np.std(many) == pytest.approx(0.02, rel=0.05)


def test_batch_equals_single(wall):
    s = SharpGP2Y0A02(noise_std=0.0)
    poses = np.array([[0.0, 0.0, 0.0], [0.1, 1.0, 0.3], [-0.5, 0.0, -0.2]])
    batch = s.sense(wall, poses, None)
    assert batch.distance.shape == (3,)
    for i, p in enumerate(poses):
        assert s.sense(wall, p, None).adc == batch.adc[i]


def test_compiled_path_matches_python(wall):
    @njit
    def read(w, x, y, theta):
        d = raycast_kernel(w, x, y, theta, math.inf)
        c = adc_count_kernel(sharp_voltage_kernel(d), 5.0, 10)
        return sharp_adc_to_distance_kernel(c, 5.0, 10)

    s = SharpGP2Y0A02(noise_std=0.0)
    for pose in ([0.0, 0.0, 0.0], [-0.3, 0.2, 0.4], [0.4, 0.0, 0.0]):
        r = s.sense(wall, pose, None)
        assert read(wall.arrays, *pose) == (r.distance, r.too_close, r.out_of_range)


@pytest.mark.parametrize(
    "kwargs",
    [{"noise_std": -0.1}, {"rays": 0}, {"adc_bits": 0}, {"vref": 0.0}, {"mount": (0, 0)}],
)
def test_bad_config(kwargs):
    with pytest.raises(ParameterError):
        SharpGP2Y0A02(**kwargs)

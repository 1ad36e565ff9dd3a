"""Ultrasonic sonar, rings, the ideal nearest-point sensor, obstacle points and specs."""

import math

import numpy as np
import pytest

from diffdrive.params import ParameterError
from diffdrive.sensors import (
    Nearest,
    Ring,
    SharpGP2Y0A02,
    Ultrasonic,
    obstacle_point,
    sensor_from_spec,
)
from diffdrive.world import World, distance

DEG10 = math.radians(10.0)


def test_ultrasonic_hears_an_off_axis_post():
    # default cone: 7 rays over +-15 deg, one every 5 deg. A post of radius 1 cm centred 1 m
    # away at 10 deg lies on the 10 deg ray: first echo at 1 - 0.01 m. The axis misses it.
    w = World(circles=[[math.cos(DEG10), math.sin(DEG10), 0.01]])
    r = Ultrasonic(noise_std=0.0).sense(w, [0.0, 0.0, 0.0], None)
    assert r.true_distance == pytest.approx(0.99)
    assert r.echo
    axis_only = Ultrasonic(noise_std=0.0, rays=1).sense(w, [0.0, 0.0, 0.0], None)
    assert not axis_only.echo


def test_ultrasonic_first_echo_is_the_minimum_over_the_cone():
    # wall x = 1 straight ahead: the axis ray is the shortest, 1 m (the edge rays are longer)
    w = World(segments=[[[1.0, -2.0], [1.0, 2.0]]])
    r = Ultrasonic(noise_std=0.0).sense(w, [0.0, 0.0, 0.0], None)
    assert r.distance == pytest.approx(1.0)
    # turned by 12 deg the nearest ray is the one 2 deg off the wall's normal
    r = Ultrasonic(noise_std=0.0).sense(w, [0.0, 0.0, math.radians(12.0)], None)
    assert r.distance == pytest.approx(1.0 / math.cos(math.radians(2.0)))


def test_ultrasonic_range_limits():
    s = Ultrasonic(noise_std=0.0)
    near = World(segments=[[[0.01, -1.0], [0.01, 1.0]]])
    assert s.sense(near, [0.0, 0.0, 0.0], None).distance == 0.02  # clipped to min_range
    far = World(segments=[[[5.0, -1.0], [5.0, 1.0]]])
    r = s.sense(far, [0.0, 0.0, 0.0], None)
    assert not r.echo
    assert r.distance == 4.0
    assert r.true_distance == math.inf  # beyond max_range there is no echo to report
    nan = Ultrasonic(noise_std=0.0, no_echo="nan").sense(far, [0.0, 0.0, 0.0], None)
    assert math.isnan(nan.distance)


def test_ultrasonic_dropouts_are_seeded_and_at_the_configured_rate():
    w = World(segments=[[[1.0, -2.0], [1.0, 2.0]]])
    s = Ultrasonic(dropout=0.3, no_echo="nan")
    poses = np.zeros((20000, 3))
    a = s.sense(w, poses, np.random.default_rng(5))
    b = s.sense(w, poses, np.random.default_rng(5))
    c = s.sense(w, poses, np.random.default_rng(6))
    np.testing.assert_array_equal(a.distance, b.distance)
    assert not np.array_equal(a.echo, c.echo)
    assert np.mean(~a.echo) == pytest.approx(0.3, abs=0.015)
    assert np.all(np.isnan(a.distance[~a.echo]))
    # the echoes that came back carry the configured noise
    assert np.std(a.distance[a.echo]) == pytest.approx(0.003, rel=0.05)
    always = Ultrasonic(dropout=1.0).sense(w, poses[:10], np.random.default_rng(0))
    assert not always.echo.any()
    assert np.all(always.distance == 4.0)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"min_range": 5.0},
        {"dropout": 1.5},
        {"cone_half_angle": 2.0},
        {"no_echo": "zero"},
        {"rays": 2.5},
        {"noise_std": math.nan},
    ],
)
def test_ultrasonic_bad_config(kwargs):
    with pytest.raises(ParameterError):
        Ultrasonic(**kwargs)


def test_ring_mounts_and_readings_in_a_box():
    # box [-1, 1]^2, robot at (0.5, 0) facing +x, four sonars on a 0.1 m circle:
    # front sensor at (0.6, 0) -> 0.4; left (0.5, 0.1) looking +y -> 0.9;
    # back (0.4, 0) looking -x -> 1.4; right (0.5, -0.1) looking -y -> 0.9
    w = World(bounds=[-1.0, -1.0, 1.0, 1.0])
    ring = Ring(Ultrasonic(noise_std=0.0), count=4, radius=0.1)
    r = ring.sense(w, [0.5, 0.0, 0.0], None)
    np.testing.assert_allclose(r.distances, [0.4, 0.9, 1.4, 0.9], rtol=1e-12)
    np.testing.assert_allclose(r.mounts[1], [0.0, 0.1, math.pi / 2], atol=1e-15)
    assert len(r.readings) == 4
    # batched poses give (batch, count)
    rb = ring.sense(w, np.array([[0.5, 0.0, 0.0], [0.0, 0.0, 0.0]]), None)
    assert rb.distances.shape == (2, 4)
    np.testing.assert_allclose(rb.distances[1], 0.9, rtol=1e-12)


def test_ring_of_sharp_sensors_sees_the_box_and_draws_independent_noise():
    # box [-1, 1]^2, robot at the origin facing +x, six IR sensors on a 5 cm circle from
    # 0.1 rad: sensor k sits at 0.05 (cos phi_k, sin phi_k), phi_k = 0.1 + k pi / 3, looking
    # along phi_k, so its beam leaves the circle radially and meets the wall x = +-1 at
    # 1 / |cos phi_k| - 0.05 and the wall y = +-1 at 1 / |sin phi_k| - 0.05: the nearer one
    w = World(bounds=[-1.0, -1.0, 1.0, 1.0])
    phi = 0.1 + np.arange(6) * math.pi / 3.0
    expected = np.minimum(1.0 / np.abs(np.cos(phi)), 1.0 / np.abs(np.sin(phi))) - 0.05
    clean = Ring(SharpGP2Y0A02(noise_std=0.0), count=6, radius=0.05, start_angle=0.1)
    r = clean.sense(w, [0.0, 0.0, 0.0], None)
    np.testing.assert_allclose([x.true_distance for x in r.readings], expected, rtol=1e-12)
    np.testing.assert_allclose(r.mounts[:, 0], 0.05 * np.cos(phi), atol=1e-15)
    np.testing.assert_allclose(r.mounts[:, 1], 0.05 * np.sin(phi), atol=1e-15)
    np.testing.assert_allclose(r.mounts[:, 2], phi, atol=1e-15)
    # the IR's 10-bit reading of a true distance in its rated 0.2-1.5 m is within 3 cm of it
    np.testing.assert_allclose(r.distances, expected, atol=0.03)
    # with noise: the six sensors share one generator but each draws its own, independent
    # noise: over N poses, each member's voltage error has the configured 0.05 V spread and
    # zero mean (+-4 sigma / sqrt(N)), and any two members' errors are uncorrelated (+-5 /
    # sqrt(N)). One draw shared by the members would give correlation 1.
    n = 4000
    poses = np.zeros((n, 3))
    noisy = Ring(SharpGP2Y0A02(noise_std=0.05), count=6, radius=0.05, start_angle=0.1)
    a = noisy.sense(w, poses, np.random.default_rng(9))
    b = noisy.sense(w, poses, np.random.default_rng(9))
    np.testing.assert_array_equal(a.distances, b.distances)
    base = clean.sense(w, poses, None)
    err = np.stack([x.voltage - y.voltage for x, y in zip(a.readings, base.readings, strict=True)])
    assert err.shape == (6, n)
    np.testing.assert_allclose(err.std(axis=1), 0.05, rtol=0.05)
    np.testing.assert_allclose(err.mean(axis=1), 0.0, atol=4.0 * 0.05 / math.sqrt(n))
    corr = np.corrcoef(err)
    assert np.all(np.abs(corr[np.triu_indices(6, 1)]) < 5.0 / math.sqrt(n))


def test_ring_bad_config():
    with pytest.raises(ParameterError, match="count"):
        Ring(count=0)
    with pytest.raises(ParameterError, match="sensor"):
        Ring(sensor=Nearest())
    with pytest.raises(ParameterError, match="radius"):
        Ring(radius=-0.1)


def test_nearest_sensor_is_exact():
    # thesis wall x = 0.5, 0.3 <= y <= 0.7; from the origin the nearest point is the lower end
    w = World.from_spec([{"segment": [[0.5, 0.3], [0.5, 0.7]]}])
    r = Nearest().sense(w, [0.0, 0.0, 1.0], None)
    assert r.distance == pytest.approx(math.hypot(0.5, 0.3))
    np.testing.assert_allclose(r.point, [0.5, 0.3])
    # from (0, 0.5) it is the perpendicular foot (0.5, 0.5)
    r = Nearest().sense(w, [0.0, 0.5, 0.0], None)
    assert r.distance == pytest.approx(0.5)
    np.testing.assert_allclose(r.point, [0.5, 0.5])
    # it agrees with the world's distance over a batch
    poses = np.random.default_rng(0).uniform(-1, 2, (100, 3))
    np.testing.assert_allclose(Nearest().sense(w, poses).distance, distance(w, poses))


def test_nearest_sensor_range_limit_and_mount():
    w = World(segments=[[[1.0, -1.0], [1.0, 1.0]]])
    r = Nearest(max_range=0.5).sense(w, [0.0, 0.0, 0.0], None)
    assert r.distance == math.inf
    assert np.all(np.isnan(r.point))
    # mounted 0.6 m ahead: 0.4 m from the wall, inside the range
    r = Nearest(mount=(0.6, 0.0, 0.0), max_range=0.5).sense(w, [0.0, 0.0, 0.0], None)
    assert r.distance == pytest.approx(0.4)
    with pytest.raises(ParameterError):
        Nearest(max_range=0.0)


def test_obstacle_point_like_the_firmware():
    # x_o = x + d cos(theta), y_o = y + d sin(theta) for a sensor at the centre
    np.testing.assert_allclose(
        obstacle_point([1.0, 2.0, math.pi / 2], [0.0, 0.0, 0.0], 0.2), [1.0, 2.2], atol=1e-15
    )
    # a sensor 0.1 m ahead looking right: origin (0.1, 0), beam along -y
    np.testing.assert_allclose(
        obstacle_point([0.0, 0.0, 0.0], [0.1, 0.0, -math.pi / 2], 0.3), [0.1, -0.3], atol=1e-15
    )
    # batched poses with one distance each
    poses = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, math.pi]])
    np.testing.assert_allclose(
        obstacle_point(poses, [0, 0, 0], [1.0, 2.0]), [[1.0, 0.0], [-2.0, 0.0]], atol=1e-15
    )


def test_obstacle_point_from_a_true_reading_lies_on_the_obstacle():
    w = World(circles=[[1.0, 0.3, 0.25]])
    mount = (0.05, 0.02, 0.1)
    pose = [0.1, 0.2, 0.05]
    r = SharpGP2Y0A02(mount=mount, noise_std=0.0).sense(w, pose, None)
    p = obstacle_point(pose, mount, r.true_distance)
    assert math.hypot(p[0] - 1.0, p[1] - 0.3) == pytest.approx(0.25, abs=1e-12)


def test_sensor_from_spec():
    ring = sensor_from_spec(
        {"type": "ring", "count": 5, "radius": 0.06, "sensor": {"type": "ultrasonic", "rays": 3}}
    )
    assert isinstance(ring, Ring)
    assert ring.count == 5
    assert ring.sensor.rays == 3
    sharp = sensor_from_spec({"type": "sharp_gp2y0a02", "mount": [0.04, 0.0, 0.0]})
    assert sharp.mount == (0.04, 0.0, 0.0)
    with pytest.raises(ParameterError, match="did you mean 'ultrasonic'"):
        sensor_from_spec({"type": "ultrasound"})
    with pytest.raises(ParameterError, match="did you mean 'noise_std'"):
        sensor_from_spec({"type": "ultrasonic", "noise_sd": 0.1})
    with pytest.raises(ParameterError, match="needs a 'type'"):
        sensor_from_spec({"count": 3})
    with pytest.raises(ParameterError, match="ring's sensor"):
        sensor_from_spec({"type": "ring", "sensor": {"type": "nearest"}})

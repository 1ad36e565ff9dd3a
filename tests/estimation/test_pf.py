"""Particle filter: tracking on range-only beacons, global localisation, a kidnapped robot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from diffdrive.estimation import EKF, BeaconMap, BeaconSensor, ParticleFilter, run_estimated
from diffdrive.estimation import filters as F
from diffdrive.estimation.config import pack_estimator
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sim.config import Faults, SimConfig
from diffdrive.sim.scenario import Scenario

LOOP = [(1.5, 0.3), (1.5, 1.2), (0.3, 1.2), (0.3, 0.3)] * 3
SQUARE = BeaconMap(((0.0, 0.0), (1.8, 0.0), (1.8, 1.5), (0.0, 1.5)))
RANGE = BeaconSensor("range", range_std=0.03, dropout=0.2)


def _scenario(seed: int, duration: float = 90.0) -> Scenario:
    return Scenario(
        make_controller("pure_pursuit", waypoints=LOOP, lookahead=0.12, speed=0.1),
        start=(0.3, 0.3, 0.0),
        goal=LOOP[-1],
        sim=SimConfig(
            dt=0.001, duration=duration, control_period=0.05, seed=seed, stop_at_goal=False
        ),
        faults=Faults(slip=0.05),
    )


@pytest.mark.slow
def test_tracks_on_three_range_only_beacons() -> None:
    # three ranges of 3 cm fix a point to a few cm; slip 5 % would drift odometry by decimetres
    beacons = BeaconMap(((0.0, 0.0), (1.8, 0.0), (0.9, 1.5)))
    r = run_estimated(
        _scenario(1, 60.0),
        ParticleFilter(particles=500, slip=0.05),
        beacons,
        RANGE,
        feedback="truth",
    )
    assert r.position_error.max() < 0.05
    assert r.odometry_error[-1] > 2 * r.position_error[-1]


@pytest.mark.slow
def test_finds_itself_from_a_uniform_start() -> None:
    est = ParticleFilter(particles=2000, slip=0.05, global_init=True, initial_pose=(1.0, 1.0, 2.0))
    r = run_estimated(_scenario(2, 30.0), est, SQUARE, RANGE, feedback="truth")
    # the uniform prior (over the beacons' box grown by 1 m) has a position std of about
    # (3.8 m) / sqrt(12) = 1.1 m per axis before the first readings
    pk = pack_estimator(est, SQUARE, RANGE, Robot(), (0.3, 0.3, 0.0))
    x0 = np.zeros(F.state_size(F.EST_PF, 2000))
    F.estimator_init(x0, pk, np.uint64(1))
    assert math.sqrt(x0[F.X_COV]) == pytest.approx(3.8 / math.sqrt(12), rel=0.05)
    assert r.position_error[r.time > 10.0].max() < 0.05


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_kidnapped_robot_recovers(seed: int) -> None:
    # carried from about (0.6, 1.2) heading -x to (1.5, 0.3) heading +y at t = 30 s: the
    # augmented filter's injected particles find it again within a second or two; without
    # them the cloud only creeps there by its own spread (over ten seconds or more)
    kid = (30.0, (1.5, 0.3, math.pi / 2))
    r = run_estimated(
        _scenario(seed),
        ParticleFilter(particles=500, slip=0.05),
        SQUARE,
        RANGE,
        kidnap=kid,
        feedback="truth",
    )
    t, pe = r.time, r.position_error
    assert pe[(t > 20) & (t < 30)].max() < 0.05
    assert pe[(t > 29.99) & (t < 31)].max() > 0.5
    assert pe[t > 50].max() < 0.05

    def recovered_at(run) -> float:
        after = run.time > 29.99
        return float(run.time[after][np.argmax(run.position_error[after] < 0.05)])

    assert recovered_at(r) < 32.0
    plain = ParticleFilter(particles=500, slip=0.05, augmented=False)
    r2 = run_estimated(_scenario(seed), plain, SQUARE, RANGE, kidnap=kid, feedback="truth")
    assert recovered_at(r2) > 35.0


def test_weights_resampling_and_moments_by_hand() -> None:
    # ten particles at x = 0..0.9, one range beacon at x = 2 reading 1.5 (std 0.1): the
    # weights are exp(-0.5 ((1.5 - (2 - x)) / 0.1)^2), largest at x = 0.5; the reported
    # mean is their weighted mean, worked out here independently
    beacons = BeaconMap(((2.0, 0.0),))
    sensor = BeaconSensor("range", range_std=0.1)
    est = ParticleFilter(particles=10, augmented=False)
    p = pack_estimator(est, beacons, sensor, Robot(), (0.0, 0.0, 0.0))
    x = np.zeros(F.state_size(F.EST_PF, 10))
    F.estimator_init(x, p, np.uint64(3))
    xs = np.arange(10) * 0.1
    x[F.X_PART : F.X_PART + 30 : 3] = xs
    x[F.X_PART + 1 : F.X_PART + 30 : 3] = 0.0
    x[F.X_PART + 2 : F.X_PART + 30 : 3] = 0.0
    z = np.array([0.0, 1.5, math.nan, 1.0])
    F.pf_update(x, p, z, np.uint64(3), 0)
    w = np.exp(-0.5 * ((1.5 - (2.0 - xs)) / 0.1) ** 2)
    assert x[F.X_MEAN] == pytest.approx(np.sum(w * xs) / w.sum(), rel=1e-12)
    var = np.sum(w * (xs - np.sum(w * xs) / w.sum()) ** 2) / w.sum()
    assert x[F.X_COV] == pytest.approx(var, rel=1e-9)
    # ESS = (sum w)^2 / sum w^2 = 3.3 < 5 here, so the filter resampled; systematic
    # resampling gives particle i either floor or ceil of 10 w_i / sum(w) copies
    assert w.sum() ** 2 / np.sum(w**2) < 5
    kept = np.round(x[F.X_PART : F.X_PART + 30 : 3], 9)
    for xi, wi in zip(xs, w, strict=True):
        copies = int(np.sum(kept == round(xi, 9)))
        share = 10 * wi / w.sum()
        assert math.floor(share) <= copies <= math.ceil(share)
    np.testing.assert_array_equal(x[F.X_PART + 30 : F.X_PART + 40], 0.0)


def test_same_seed_same_particles_batch_equals_single() -> None:
    est = ParticleFilter(particles=50)
    p = pack_estimator(est, SQUARE, RANGE, Robot(), (0.3, 0.3, 0.0))
    n = F.state_size(F.EST_PF, 50)
    keys = np.array([11, 12, 13], dtype=np.uint64)
    xb = np.zeros((3, n))
    single = np.zeros((3, n))
    for i in range(3):
        F.estimator_init(xb[i], p, keys[i])
        F.estimator_init(single[i], p, keys[i])
    pb = np.tile(p, (3, 1))
    ticks = np.array([[3.0, 4.0], [5.0, 5.0], [0.0, 2.0]])
    truth = np.array([[0.3, 0.3, 0.0], [0.4, 0.3, 0.1], [0.2, 0.5, 0.0]])
    for k in range(0, 500, 50):
        F.estimator_step_batch(xb, pb, ticks, truth, keys, k)
        for i in range(3):
            F.estimator_step(single[i], p, *ticks[i], *truth[i], keys[i], k)
    np.testing.assert_array_equal(xb, single)
    assert not np.array_equal(xb[0], xb[1])


def test_bad_configuration_is_refused() -> None:
    with pytest.raises(ParameterError, match="particles"):
        ParticleFilter(particles=3)
    with pytest.raises(ParameterError, match="alpha"):
        ParticleFilter(alpha_slow=0.5, alpha_fast=0.1)
    with pytest.raises(ParameterError, match="bounds"):
        ParticleFilter(bounds=(1.0, 0.0, 0.0, 1.0))
    with pytest.raises(ParameterError, match="EKF or"):
        pack_estimator("ekf", SQUARE, RANGE, Robot(), (0, 0, 0))  # type: ignore[arg-type]
    assert isinstance(EKF(), EKF)

"""Filter consistency over seeded Monte Carlo runs: NEES and NIS inside their chi-square bounds.

The runs are built so that the filter's model is the truth's: a kinematic robot integrated
along the exact arc with one plant step per control sample (the EKF's mean update), fine
quadrature encoders (20000 ticks per revolution: the rounding of a count, about 2.4 um per
sample, is negligible against the slip), and slip drawn uniform on ``[0, 2 slip]`` per wheel
and step (``Faults.slip``). A wheel's ground arc is then ``rim (1 - s)``: mean
``rim (1 - slip)``, standard deviation ``rim 2 slip / sqrt(12) = rim slip / sqrt(3)``; the
filter is told exactly that (``slip`` and ``wheel_std = slip / sqrt(3) / (1 - slip)``, its
noise being relative to the de-biased arc). The beacon noise is Gaussian with the sensor's
standard deviations, and each run's prior mean is drawn from the prior around the true start.

For N runs the mean NEES at a sample, times N, is chi-square with 3N degrees of freedom when
the filter is consistent (Bar-Shalom, Li and Kirubarajan, *Estimation with Applications to
Tracking and Navigation*, section 5.4): with N = 100 its two-sided 95 % interval is
``[chi2.ppf(0.025, 300), chi2.ppf(0.975, 300)] / 100 = [2.54, 3.50]``. The summed NIS of a
sample over the runs is chi-square with the summed degrees of freedom. About 95 % of the
samples must fall inside; we ask for 90 % (with 200 samples the binomial spread of the
fraction is about 1.5 %), and the mean over all samples must sit near the middle.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2

from diffdrive.estimation import EKF, BeaconMap, BeaconSensor, run_estimated
from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sim.config import Faults, SimConfig
from diffdrive.sim.scenario import Scenario

N_RUNS = 100
SLIP = 0.1


def _circle(n: int = 36, r: float = 0.5) -> list[tuple[float, float]]:
    return [
        (r * math.sin(2 * math.pi * i / n), r - r * math.cos(2 * math.pi * i / n))
        for i in range(1, 4 * n + 1)
    ]


def _runs(sensor: BeaconSensor, wheel_std_factor: float = 1.0) -> list:
    beacons = BeaconMap(((-1.0, -0.5), (1.0, -0.5), (1.0, 1.5), (-1.0, 1.5)))
    std = (0.02, 0.02, 0.05)
    out = []
    for seed in range(N_RUNS):
        # the prior's mean is drawn from the prior around the true start, as consistency needs
        rng = np.random.default_rng(1000 + seed)
        prior = tuple(float(v) for v in rng.normal(0.0, std))
        est = EKF(
            initial_pose=prior,
            initial_std=std,
            slip=SLIP,
            wheel_std=wheel_std_factor * SLIP / math.sqrt(3) / (1 - SLIP),
            tick_std=1 / math.sqrt(6),
        )
        sc = Scenario(
            make_controller("pure_pursuit", waypoints=_circle(), lookahead=0.15, speed=0.1),
            start=(0.0, 0.0, 0.0),
            goal=(0.0, 0.0),
            robot=Robot(ticks_per_rev=20000, encoder="quadrature"),
            sim=SimConfig(dt=0.05, duration=10.0, integrator="arc", seed=seed, stop_at_goal=False),
            faults=Faults(slip=SLIP),
        )
        out.append(run_estimated(sc, est, beacons, sensor, feedback="truth"))
    return out


@pytest.mark.slow
@pytest.mark.parametrize(
    "sensor",
    [
        BeaconSensor("range_bearing", range_std=0.05, bearing_std=0.05),
        BeaconSensor("range", range_std=0.05),
        BeaconSensor("bearing", bearing_std=0.05, fov=math.pi),
    ],
    ids=["range_bearing", "range", "bearing"],
)
def test_nees_and_nis_inside_95_percent_bounds(sensor: BeaconSensor) -> None:
    runs = _runs(sensor)
    anees = _anees(runs)  # sample 0 is the prior
    n = len(anees) + 1
    lo, hi = chi2.ppf([0.025, 0.975], 3 * N_RUNS) / N_RUNS
    inside = np.mean((anees >= lo) & (anees <= hi))
    assert inside >= 0.9, (inside, anees.min(), anees.max())
    assert 2.75 < anees.mean() < 3.25
    nis = np.array([r.nis[1:n] for r in runs]).sum(axis=0)
    dof = np.array([r.nis_dof[1:n] for r in runs]).sum(axis=0)
    assert (dof > 0).all()
    lo_s, hi_s = chi2.ppf(0.025, dof), chi2.ppf(0.975, dof)
    assert np.mean((nis >= lo_s) & (nis <= hi_s)) >= 0.9
    assert 0.95 < nis.sum() / dof.sum() < 1.05


def _anees(runs: list) -> np.ndarray:
    n = min(len(r.time) for r in runs)
    return np.array([r.nees[1:n] for r in runs]).mean(axis=0)


@pytest.mark.slow
def test_an_overconfident_filter_fails_the_same_check() -> None:
    # the check has teeth: told a fifth of the true wheel noise, the filter trusts its
    # odometry too much and its mean NEES leaves the upper bound
    sensor = BeaconSensor("range", range_std=0.05)
    hi = chi2.ppf(0.975, 3 * N_RUNS) / N_RUNS
    assert np.mean(_anees(_runs(sensor, wheel_std_factor=0.2)) > hi) > 0.5

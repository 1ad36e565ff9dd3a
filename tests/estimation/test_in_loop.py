"""The filter inside the simulator: scenarios, the kernel path against the Python driver,
batches, Python controllers, recording, and the packaged scenarios' claims."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from diffdrive.estimation import (
    EKF,
    BeaconMap,
    BeaconSensor,
    Estimation,
    ParticleFilter,
    run_estimated,
)
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller
from diffdrive.scenarios import ScenarioError, list_packaged, load_scenario, parse_scenario
from diffdrive.sim import simulate, simulate_batch
from diffdrive.sim.config import Faults, SimConfig
from diffdrive.sim.scenario import Scenario

LOOP = [(1.5, 0.3), (1.5, 1.2), (0.3, 1.2), (0.3, 0.3)]
BEACONS = BeaconMap(((0.0, 0.0), (1.8, 0.0), (1.8, 1.5), (0.0, 1.5)))


def _scenario(est, seed: int = 4, feedback: str = "estimate", controller=None) -> Scenario:
    return Scenario(
        controller or make_controller("pure_pursuit", waypoints=LOOP, lookahead=0.12, speed=0.1),
        start=(0.3, 0.3, 0.0),
        goal=LOOP[-1],
        sim=SimConfig(
            dt=0.001,
            duration=20.0,
            control_period=0.05,
            seed=seed,
            stop_at_goal=False,
            feedback=feedback,  # type: ignore[arg-type]
        ),
        faults=Faults(slip=0.05),
        estimation=Estimation(est, BEACONS, BeaconSensor(range_std=0.03, dropout=0.2)),
    )


@pytest.mark.parametrize("est", [EKF(slip=0.05), ParticleFilter(particles=100, slip=0.05)])
def test_kernel_equals_the_python_driver_bit_for_bit(est) -> None:
    # run_estimated steps the filter from Python between compiled plant steps; the kernel
    # steps it inside the loop: same seed, same numbers
    sc = _scenario(est)
    tr = simulate(sc)
    ref = run_estimated(sc, est, BEACONS, sc.estimation.sensor)
    n = len(ref.time)
    assert tr.estimate is not None
    np.testing.assert_array_equal(tr.time[:n], ref.time)
    np.testing.assert_array_equal(tr.estimate[:n], ref.estimate)
    np.testing.assert_array_equal(tr.covariance[:n], ref.covariance)
    np.testing.assert_array_equal(tr.nis[:n], ref.nis)
    np.testing.assert_array_equal(tr.pose, ref.trajectory.pose)
    assert tr.estimate_error is not None
    assert tr.estimate_error < 0.05


def test_batch_equals_single_and_python_controller_equals_builtin() -> None:
    scs = [_scenario(EKF(slip=0.05), seed=s) for s in (1, 2, 3)]
    batch = simulate_batch(scs)
    for sc, b in zip(scs, batch, strict=True):
        np.testing.assert_array_equal(b.to_array(), simulate(sc).to_array())
    assert not np.array_equal(batch[0].estimate, batch[1].estimate)
    # a Python callable giving the built-in's commands runs the Python loop: same run (but
    # for the mode column, which only built-in laws report)
    inner = make_controller("pure_pursuit", waypoints=LOOP, lookahead=0.12, speed=0.1)

    class Wrapped:  # a Python-side controller in the one call convention
        observes = True

        def reset(self) -> None:
            inner.reset()

        def __call__(self, obs):
            return inner(obs)

    py = _scenario(EKF(slip=0.05), seed=1, controller=Wrapped())
    mode = batch[0].columns.index("mode")
    np.testing.assert_array_equal(
        np.delete(simulate(py).to_array(), mode, axis=1),
        np.delete(batch[0].to_array(), mode, axis=1),
    )
    mixed = [
        scs[0],
        _scenario(EKF(), seed=1).replace(
            estimation=None, sim=SimConfig(dt=0.001, duration=20.0, control_period=0.05)
        ),
    ]
    with pytest.raises(ParameterError, match="filter on every robot or on none"):
        simulate_batch(mixed)


def test_feedback_changes_what_the_controller_sees_and_csv_has_the_estimate(
    tmp_path: Path,
) -> None:
    est = EKF(slip=0.05)
    on_est = simulate(_scenario(est))
    on_odo = simulate(_scenario(est, feedback="odometry"))
    on_true = simulate(_scenario(est, feedback="truth"))
    assert not np.array_equal(on_est.pose, on_odo.pose)
    assert not np.array_equal(on_est.pose, on_true.pose)
    # on the estimate the robot follows its loop: its true path stays near the loop's corners
    assert abs(on_est.pose[-1, 0] - on_true.pose[-1, 0]) < 0.05
    text = on_est.to_csv(tmp_path / "t.csv").read_text().splitlines()
    head = text[0].split(",")
    assert head[-11:-8] == ["x_est", "y_est", "theta_est"]
    last = [float(v) for v in text[-1].split(",")]
    assert last[head.index("x_est")] == pytest.approx(on_est.estimate[-1, 0], rel=1e-8)
    cov = on_est.covariance[-1]
    np.testing.assert_array_equal(cov, cov.T)
    assert np.all(np.linalg.eigvalsh(cov) > 0)
    unrec = simulate(_scenario(est), record=False)
    assert unrec.estimate is not None
    assert unrec.estimate.shape == (2, 3)
    np.testing.assert_array_equal(unrec.estimate[-1], on_est.estimate[-1])
    np.testing.assert_array_equal(unrec.estimate[0], [0.3, 0.3, 0.0])  # the prior
    # without a filter the trajectory has no estimate and its CSV no estimate columns
    plain = simulate(_scenario(est, feedback="truth").replace(estimation=None))
    assert plain.estimate is None
    assert "x_est" not in plain.columns


def _yaml(extra: str) -> str:
    return (
        "controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}\n"
        "simulation: {duration: 1.0}\n" + extra
    )


def test_loader_reads_and_refuses_estimation_keys() -> None:
    import yaml

    sc = parse_scenario(
        yaml.safe_load(
            _yaml(
                "beacons: [[0, 0], {id: 5, position: [1, 0]}]\n"
                "beacon_sensor: {kind: bearing, fov: 3.0}\n"
                "estimator: {type: particle, particles: 50, bounds: [-1, 2, -1, 2]}\n"
            )
        )
    )
    assert sc.estimation is not None
    assert sc.estimation.beacons.ids == (0, 5)
    assert sc.estimation.sensor.kind == "bearing"
    assert sc.estimation.estimator.bounds == (-1.0, 2.0, -1.0, 2.0)
    cases = {
        "beacons: [[0, 0]]\nestimator: {type: ekf, gat: 3}\n": "estimator: .*did you mean 'gate'",
        "beacons: [[0, 0]]\nestimator: {type: ekff}\n": "estimator: .*did you mean 'ekf'",
        "estimator: {type: ekf}\n": "beacons: missing",
        "beacons: [[0, 0]]\n": "estimator: missing",
        "beacons: [[0, 0]]\nestimator: {type: ekf}\nbeacon_sensor: {kind: range, fov: 9}\n": (
            "beacon_sensor: fov"
        ),
        "beacons: [[0, nan]]\nestimator: {type: ekf}\n": "beacons",
    }
    for extra, match in cases.items():
        with pytest.raises(ScenarioError, match=match):
            parse_scenario(yaml.safe_load(_yaml(extra)), "s.yaml")
    with pytest.raises(ScenarioError, match="feedback: estimate needs an estimator"):
        parse_scenario(
            yaml.safe_load("controller: {type: cartesian}\nsimulation: {feedback: estimate}\n"),
            "s.yaml",
        )


def test_packaged_estimation_scenarios_load() -> None:
    names = [n for n in list_packaged() if n.startswith("estimation/")]
    assert sorted(names) == [
        "estimation/figure-eight-ekf",
        "estimation/kidnapped-robot",
        "estimation/range-only-pf",
        "estimation/umbmark-ccw",
        "estimation/umbmark-cw",
    ]
    for n in names:
        load_scenario(n)


@pytest.mark.slow
def test_figure_eight_odometry_drifts_the_ekf_does_not() -> None:
    # the left wheel 2 % large: on a straight line the true path turns by
    # -0.02 s / L = -0.2 rad per metre that odometry does not see; over about 46 m the
    # odometry's heading is several radians off and its position metres off. Four beacons
    # (2 cm, 0.02 rad) keep the EKF within a few centimetres (issue: below 5 cm).
    tr = simulate(load_scenario("estimation/figure-eight-ekf"))
    assert tr.time[-1] == pytest.approx(600.0)
    odo = np.hypot(*(tr.pose_odom[:, :2] - tr.pose[:, :2]).T)
    ekf = np.hypot(*(tr.estimate[:, :2] - tr.pose[:, :2]).T)
    assert odo[-1] > 1.0
    assert odo[tr.time > 300].max() > odo[tr.time < 60].max()
    assert ekf.max() < 0.05
    assert tr.path_length > 40.0


@pytest.mark.slow
def test_packaged_kidnapped_robot_is_found() -> None:
    tr = simulate(load_scenario("estimation/kidnapped-robot"))
    e = np.hypot(*(tr.estimate[:, :2] - tr.pose[:, :2]).T)
    assert e[0] > 1.0  # the filter is sure of the wrong place: 1.5 m away
    assert e[tr.time > 5.0].max() < 0.05
    assert math.hypot(*(np.array(tr.final_pose[:2]) - (0.3, 0.3))) < 0.1

"""The Chapter 6 report jobs (localisation, calibration) are registered and compute their
verdicts from their numbers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from diffdrive.plotting.estimation import CHI2_2_95, covariance_ellipse
from diffdrive.report.jobs import JOB_MODULES, jobs


def test_ch6_jobs_are_registered() -> None:
    assert "diffdrive.report.ch6" in JOB_MODULES
    registered = jobs()
    for fig in ("fig6.1", "fig6.2", "fig6.3", "fig6.4"):
        assert registered[fig].chapter == 6


@pytest.mark.slow
def test_umbmark_job_writes_its_figure_and_agrees(tmp_path: Path) -> None:
    res = jobs()["fig6.4"].func(tmp_path)
    assert (tmp_path / "fig6.4.png").stat().st_size > 0
    assert res.verdict == "agrees"
    assert max(abs(e) for e in res.measured["relative_errors"]) < 0.002


def test_covariance_ellipse_axes() -> None:
    # diag(4, 1) rotated by 30 degrees: semi-axes sqrt(k * 4) and sqrt(k * 1), k = chi2(2) 95 %
    a = np.radians(30.0)
    r = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    w, h, ang = covariance_ellipse(r @ np.diag([4.0, 1.0]) @ r.T)
    assert w == pytest.approx(2 * np.sqrt(CHI2_2_95 * 4.0))
    assert h == pytest.approx(2 * np.sqrt(CHI2_2_95))
    assert ang % 180 == pytest.approx(30.0)
    assert CHI2_2_95 == pytest.approx(5.991, abs=1e-3)


def test_animation_layer_draws_rays_to_beacons_in_view_and_the_ellipse(tmp_path: Path) -> None:
    from matplotlib.figure import Figure

    from diffdrive.estimation import EKF, BeaconMap, BeaconSensor, Estimation
    from diffdrive.plotting.animate import _estimation_layer, animate
    from diffdrive.registry import make_controller
    from diffdrive.sim import Scenario, SimConfig, simulate

    # robot at the origin facing +x with a 180 degree view: beacons at (1, 0) and (0, 1)
    # are in view (bearings 0 and +90 degrees), the one at (-1, 0) is behind it
    est = Estimation(
        EKF(), BeaconMap(((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0))), BeaconSensor(fov=np.pi)
    )
    sc = Scenario(
        make_controller("cartesian", k_s=0.4, k_theta=0.5),
        goal=(0.5, 0.0),
        sim=SimConfig(duration=1.0, control_period=0.05, feedback="estimate"),
        estimation=est,
    )
    tr = simulate(sc)
    ax = Figure().add_subplot()
    artists, update = _estimation_layer(ax, sc, tr, np.arange(len(tr.time)))
    rays, ellipse, _ = artists
    update(0, 0)
    assert len(rays.get_segments()) == 2
    w, h, _ = covariance_ellipse(tr.covariance[0])
    assert ellipse.width == pytest.approx(w)
    assert ellipse.height == pytest.approx(h)
    out = animate(sc, tmp_path / "a.gif", max_frames=5)
    assert out.stat().st_size > 0

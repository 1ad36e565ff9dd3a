"""Report jobs for Chapter 6 (future work): localisation on beacons, UMBmark calibration.

- ``fig6.1``: the ten-minute figure eight with a 2 % wheel-radius error and slip, driving
  on an EKF over four range-bearing beacons (``estimation/figure-eight-ekf``);
- ``fig6.2``: range-only beacons with the particle filter (``estimation/range-only-pf``);
- ``fig6.3``: the kidnapped robot (``estimation/kidnapped-robot``);
- ``fig6.4``: UMBmark on the packaged clockwise and counter-clockwise squares.

The thesis names better localisation than odometry as future work and states no numbers,
so these are ``new``; each job checks what the issue asks of it and says so.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .jobs import FigureResult, Verdict, figure, save_figure_files

__all__: list[str] = []

CLAIM = (
    "Chapter 6: odometry alone drifts; beacons (indoor GPS-like aids) would give better "
    "localisation. The thesis gives no numbers."
)


def _run(name: str) -> tuple[Any, Any]:
    from ..scenarios import load_scenario
    from ..sim import simulate

    sc = load_scenario(name)
    return sc, simulate(sc)


def _errors(traj: Any) -> tuple[np.ndarray, np.ndarray]:
    odo = np.hypot(*(traj.pose_odom[:, :2] - traj.pose[:, :2]).T)
    est = np.hypot(*(traj.estimate[:, :2] - traj.pose[:, :2]).T)
    return odo, est


def _figure(sc: Any, traj: Any, out: Path, stem: str, title: str) -> list[str]:
    from ..plotting.estimation import plot_estimate

    ax = plot_estimate(traj, sc.estimation.beacons, title=title)
    return save_figure_files(ax.figure, out, stem)


@figure("fig6.1", "Localisation: EKF on beacons, ten-minute figure eight", chapter=6)
def fig_6_1(out: Path) -> FigureResult:
    """Odometry's error against the EKF's on the figure eight."""
    sc, tr = _run("estimation/figure-eight-ekf")
    odo, est = _errors(tr)
    ok = bool(est.max() < 0.05 and odo[-1] > 10 * est[-1])
    verdict: Verdict = "new"
    return FigureResult(
        caption="Ten minutes of pure pursuit round a figure eight, driving on the EKF (blue, "
        "95 % position ellipses) over four range-bearing beacons; the left wheel is 2 % "
        "larger than the odometry believes and the wheels slip 5 % on average. Dashed: the "
        "odometry computed alongside.",
        files=_figure(sc, tr, out, "fig6.1", "Figure eight on an EKF: 4 beacons, 2 % radius error"),
        scenarios=["estimation/figure-eight-ekf"],
        parameters={"beacons": 4, "radius_error_left": 0.02, "slip": 0.05, "duration_s": 600},
        claim=CLAIM,
        measured={
            "odometry_error_final_m": round(float(odo[-1]), 4),
            "odometry_error_max_m": round(float(odo.max()), 4),
            "ekf_error_final_m": round(float(est[-1]), 4),
            "ekf_error_max_m": round(float(est.max()), 4),
            "path_length_m": round(float(tr.path_length), 2),
        },
        verdict=verdict,
        explanation=(
            f"Odometry ends {odo[-1]:.2f} m off (at most {odo.max():.2f} m) while the EKF "
            f"stays within {est.max() * 100:.1f} cm (final {est[-1] * 100:.1f} cm): "
            + ("bounded below 5 cm, as required." if ok else "NOT below 5 cm as required.")
        ),
    )


@figure("fig6.2", "Localisation: range-only beacons, particle filter", chapter=6)
def fig_6_2(out: Path) -> FigureResult:
    """Three range-only beacons and a particle filter."""
    sc, tr = _run("estimation/range-only-pf")
    odo, est = _errors(tr)
    return FigureResult(
        caption="Three laps of a 1.2 m x 0.9 m loop driving on a particle filter over three "
        "range-only beacons (3 cm noise, a fifth of the readings lost), wheels slipping 5 %.",
        files=_figure(sc, tr, out, "fig6.2", "Range-only beacons, particle filter"),
        scenarios=["estimation/range-only-pf"],
        parameters={"beacons": 3, "particles": 500, "range_std_m": 0.03, "dropout": 0.2},
        claim=CLAIM,
        measured={
            "odometry_error_final_m": round(float(odo[-1]), 4),
            "pf_error_final_m": round(float(est[-1]), 4),
            "pf_error_max_m": round(float(est.max()), 4),
        },
        verdict="new",
        explanation=f"Odometry ends {odo[-1]:.2f} m off; the particle filter stays within "
        f"{est.max() * 100:.1f} cm.",
    )


@figure("fig6.3", "Localisation: the kidnapped robot", chapter=6)
def fig_6_3(out: Path) -> FigureResult:
    """A filter sure of the wrong place finds the robot."""
    sc, tr = _run("estimation/kidnapped-robot")
    _, est = _errors(tr)
    found = tr.time[np.argmax(est < 0.05)] if (est < 0.05).any() else None
    return FigureResult(
        caption="The particle filter starts sure (2 cm) of a pose 1.5 m from the truth; its "
        "injected random particles (augmented Monte Carlo localisation) find the robot, which "
        "then drives its loop on the estimate.",
        files=_figure(sc, tr, out, "fig6.3", "Kidnapped robot: the filter finds it"),
        scenarios=["estimation/kidnapped-robot"],
        parameters={"beacons": 4, "particles": 1000, "prior_error_m": 1.5},
        claim=CLAIM,
        measured={
            "error_at_start_m": round(float(est[0]), 3),
            "found_within_5cm_at_s": None if found is None else round(float(found), 2),
            "error_after_5s_max_m": round(float(est[tr.time > 5.0].max()), 4),
        },
        verdict="new",
        explanation="Found (within 5 cm) after "
        + ("never" if found is None else f"{found:.2f} s")
        + f"; afterwards within {est[tr.time > 5.0].max() * 100:.1f} cm.",
    )


@figure("fig6.4", "Odometry calibration: UMBmark", chapter=6)
def fig_6_4(out: Path) -> FigureResult:
    """UMBmark recovers the injected diameter ratio and separation."""
    from ..estimation.umbmark import SquareRun, umbmark
    from ..plotting.trajectory import new_figure

    runs, trs = [], []
    for d in ("cw", "ccw"):
        _, tr = _run(f"estimation/umbmark-{d}")
        trs.append(tr)
        runs.append(SquareRun(np.asarray(tr.pose_odom), tr.final_pose[:2], d))
    cal = umbmark(runs, side=1.0)
    ed_true, eb_true = 1.015 / 0.985, 1.02
    ax = new_figure(6.0, 5.0).add_subplot()
    for tr, d in zip(trs, ("cw", "ccw"), strict=True):
        ax.plot(tr.pose[:, 0], tr.pose[:, 1], label=f"true, {d}")
        ax.plot(tr.pose_odom[:, 0], tr.pose_odom[:, 1], ls="--", label=f"odometry, {d}")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("UMBmark: 1 m squares, cw and ccw")
    ax.legend(fontsize=8)
    err_d = cal.diameter_ratio / ed_true - 1
    err_b = cal.separation_factor / eb_true - 1
    return FigureResult(
        caption="The 1 m UMBmark squares driven on odometry, clockwise and counter-clockwise, "
        "by a robot whose wheel diameters differ by 3 % and whose separation is 2 % wider than "
        "its odometry's; the end points' errors give the corrections.",
        files=save_figure_files(ax.figure, out, "fig6.4"),
        scenarios=["estimation/umbmark-cw", "estimation/umbmark-ccw"],
        parameters={
            "diameter_ratio_injected": round(ed_true, 5),
            "separation_factor_injected": eb_true,
        },
        claim="Borenstein and Feng (1996): the two end-point clusters of a cw and a ccw square "
        "give the wheel-diameter ratio and the effective separation.",
        measured={
            "diameter_ratio": round(cal.diameter_ratio, 5),
            "separation_factor": round(cal.separation_factor, 5),
            "first_order": [round(v, 5) for v in cal.first_order],
            "relative_errors": [round(err_d, 6), round(err_b, 6)],
            "end_error_before_m": round(cal.max_error_before, 4),
            "end_error_after_m": round(cal.max_error_after, 5),
        },
        verdict="agrees" if max(abs(err_d), abs(err_b)) < 0.002 else "differs",
        explanation=f"Recovered E_d = {cal.diameter_ratio:.5f} (injected {ed_true:.5f}) and "
        f"E_b = {cal.separation_factor:.5f} (injected {eb_true}); the paper's first-order "
        f"closed form gives {cal.first_order[0]:.5f} and {cal.first_order[1]:.5f} (its "
        "small-error assumptions do not hold for errors of this size on a 1 m square with a "
        "9.9 cm wheel base, which is why the correction reported is the re-integration fit).",
    )

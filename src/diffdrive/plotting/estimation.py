"""Figures of localisation runs.

True path, odometry, the filter's estimate, the beacons and 95 % covariance ellipses.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .trajectory import new_figure

__all__ = ["covariance_ellipse", "plot_estimate"]

#: chi-square 95 % quantile with 2 degrees of freedom: -2 ln(0.05)
CHI2_2_95 = -2.0 * math.log(0.05)


def covariance_ellipse(cov_xy: Any, scale: float = CHI2_2_95) -> tuple[float, float, float]:
    """Width, height [m] and angle [deg] of the ellipse ``e^T C^-1 e = scale`` of a 2x2 ``C``."""
    c = np.asarray(cov_xy, dtype=float)[:2, :2]
    vals, vecs = np.linalg.eigh(0.5 * (c + c.T))
    vals = np.clip(vals, 0.0, None)
    angle = math.degrees(math.atan2(vecs[1, 1], vecs[0, 1]))
    return 2.0 * math.sqrt(scale * vals[1]), 2.0 * math.sqrt(scale * vals[0]), angle


def plot_estimate(
    traj: Any,
    beacons: Any,
    ax: Any = None,
    *,
    ellipses: int = 12,
    title: str = "",
) -> Any:
    """Draw a run with a filter: truth, odometry, estimate, beacons, 95 % ellipses.

    ``traj`` is a :class:`~diffdrive.sim.Trajectory` with an estimate; ``beacons`` a
    :class:`~diffdrive.estimation.BeaconMap`. ``ellipses`` covariance ellipses are drawn at
    evenly spaced samples. Returns the Axes.
    """
    from matplotlib.patches import Ellipse

    if traj.estimate is None:
        raise ValueError("this trajectory has no estimate (the scenario had no estimator)")
    if ax is None:
        ax = new_figure(6.5, 5.0).add_subplot()
    ax.plot(traj.pose[:, 0], traj.pose[:, 1], color="k", lw=1.4, label="true")
    ax.plot(
        traj.pose_odom[:, 0], traj.pose_odom[:, 1], color="C1", lw=0.9, ls="--", label="odometry"
    )
    ax.plot(traj.estimate[:, 0], traj.estimate[:, 1], color="C0", lw=0.9, label="estimate")
    b = beacons.array
    ax.scatter(b[:, 0], b[:, 1], marker="^", s=60, color="C2", zorder=5, label="beacons")
    for (x, y), i in zip(b, beacons.ids, strict=True):
        ax.annotate(str(i), (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    n = len(traj.time)
    for j in np.linspace(0, n - 1, max(ellipses, 0)).astype(int) if ellipses else []:
        w, h, a = covariance_ellipse(traj.covariance[j])
        ax.add_patch(
            Ellipse(tuple(traj.estimate[j, :2]), w, h, angle=a, fill=False, color="C0", lw=0.8)
        )
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    if title:
        ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    return ax

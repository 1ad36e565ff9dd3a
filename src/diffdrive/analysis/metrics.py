"""Step-response metrics and the verdict that sets a computed value next to a claimed one.

The metrics come from ``control.step_info`` evaluated on an explicit, fine time grid whose
length is chosen from the slowest closed-loop pole, so that the 2 % band is judged on a
response that has had time to settle.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "OVERSHOOT_ABS_TOL_PCT",
    "RELATIVE_TOL",
    "SETTLING_ABS_TOL_S",
    "SETTLING_BAND",
    "StepMetrics",
    "step_horizon",
    "step_metrics",
    "verdict",
]

#: Settling band: the response stays within this fraction of its final value.
SETTLING_BAND = 0.02

#: Relative tolerance under which a computed value "agrees" with a claimed one.
RELATIVE_TOL = 0.10

#: Absolute floor [percentage points] for overshoot comparisons (a claim of 0 % has no
#: relative scale).
OVERSHOOT_ABS_TOL_PCT = 0.5

#: Absolute floor [s] for settling-time comparisons.
SETTLING_ABS_TOL_S = 0.01

StepMetrics = dict[str, float]


def step_horizon(sys: Any, *, settle_factor: float = 15.0, minimum: float = 1.0) -> float:
    """Return a simulation horizon [s] long enough for a stable system's step to settle.

    Parameters
    ----------
    sys : control.TransferFunction or control.StateSpace
        A stable linear time-invariant system.
    settle_factor : float
        Horizon in multiples of the slowest time constant ``1/|Re p|``.
    minimum : float
        Shortest horizon returned [s].

    Returns
    -------
    float
        Horizon [s].
    """
    poles = np.asarray(sys.poles(), dtype=complex)
    decay = -poles.real
    decay = decay[decay > 1e-12]
    if decay.size == 0:
        return minimum
    return max(minimum, settle_factor / float(decay.min()))


def step_metrics(sys: Any, t_final: float | None = None, n_points: int = 20_001) -> StepMetrics:
    """Return the step-response metrics of a stable SISO system.

    Parameters
    ----------
    sys : control.TransferFunction or control.StateSpace
        Stable SISO system; the step is applied at ``t = 0`` from rest.
    t_final : float, optional
        Simulation horizon [s]; default from :func:`step_horizon`.
    n_points : int
        Samples on ``[0, t_final]``; the settling time is resolved to one sample.

    Returns
    -------
    dict
        ``settling_time_s`` (2 % band) [s], ``overshoot_pct`` [%], ``rise_time_s`` (10-90 %)
        [s], ``peak`` (largest output), ``peak_time_s`` [s] and ``final_value`` (DC gain).
        All ``nan`` if the system is unstable.
    """
    import control  # local: python-control imports pyplot

    poles = np.asarray(sys.poles(), dtype=complex)
    keys = ("settling_time_s", "overshoot_pct", "rise_time_s", "peak", "peak_time_s")
    if poles.size and float(poles.real.max()) >= 0.0:
        out = dict.fromkeys(keys, math.nan)
        out["final_value"] = math.nan
        return out
    horizon = step_horizon(sys) if t_final is None else t_final
    t: NDArray[np.float64] = np.linspace(0.0, horizon, n_points)
    info = control.step_info(sys, T=t, SettlingTimeThreshold=SETTLING_BAND)
    return {
        "settling_time_s": float(info["SettlingTime"]),
        "overshoot_pct": float(info["Overshoot"]),
        "rise_time_s": float(info["RiseTime"]),
        "peak": float(info["Peak"]),
        "peak_time_s": float(info["PeakTime"]),
        "final_value": float(info["SteadyStateValue"]),
    }


def verdict(computed: float, claimed: float, abs_tol: float, rel_tol: float = RELATIVE_TOL) -> str:
    """Compare a computed value with a claimed one.

    Parameters
    ----------
    computed, claimed : float
        The two values, in the same unit.
    abs_tol : float
        Absolute tolerance floor, in that unit (used when the claim is near zero).
    rel_tol : float
        Relative tolerance.

    Returns
    -------
    str
        ``"agrees"`` when ``|computed - claimed| <= max(rel_tol |claimed|, abs_tol)``,
        otherwise ``"differs (+x %)"`` or, for a zero claim, ``"differs (+x)"``.

    Examples
    --------
    >>> verdict(1.05, 1.0, 0.01)
    'agrees'
    >>> verdict(1.5, 1.0, 0.01)
    'differs (+50 %)'
    >>> verdict(2.0, 0.0, 0.5)
    'differs (+2)'
    """
    if not (math.isfinite(computed) and math.isfinite(claimed)):
        return "differs (not finite)"
    diff = computed - claimed
    if abs(diff) <= max(rel_tol * abs(claimed), abs_tol):
        return "agrees"
    if claimed == 0.0:
        return f"differs ({diff:+.3g})"
    return f"differs ({100.0 * diff / abs(claimed):+.0f} %)"

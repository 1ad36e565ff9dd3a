"""Report jobs for Chapter 4: the loop analysis, Table 4.1 and the control simulations.

Each job draws one thesis figure (or table) into the output folder and returns a
:class:`~diffdrive.report.jobs.FigureResult` whose verdict is computed from the numbers it
measured. The jobs are:

- ``fig4.3``-``fig4.6``, ``table4.1``: the wheel-speed loop (eqs 4.1-4.4) on the plant the
  thesis quotes, with Table 4.1 computed next to the claims and checked in the simulator;
- ``fig4.9``-``fig4.12``: the heading loop (eqs 4.9-4.12), the full loop next to the third-order
  plant printed as eq 4.9;
- ``fig4.16``-``fig4.19`` (one cartesian sweep) and ``fig4.24``-``fig4.27`` (one posture sweep),
  judged against the claim that only gains with ``k_theta > k_s > 0`` converge;
- ``fig4.29``: the square path; ``fig4.20`` and ``fig4.28``: the hardware runs simulated as
  the thesis robot would have run them.

How convergence is judged
-------------------------
Both laws are homogeneous in the distance: ``v`` is proportional to it and ``omega`` depends
on angles only, so the angle errors evolve the same at every scale. Near the goal the packaged
runs switch to their singular-region laws (eqs 4.28-4.29, 4.45-4.46), which hides what the
angles would have done. The *asymptotic check* therefore reruns each gain with the goal at the
origin (full floating-point resolution), no singular region and no stop radius, for
:data:`ASYMPTOTIC_DURATION_S`, and asks whether the angle errors die out. Outside the stability
region the position still converges, but the cartesian heading error settles at the non-zero
root of ``k_s sin(e) cos(e) = k_theta e`` and the robot spirals into the goal, and the posture
law's angles keep swinging round the approach direction.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import replace
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..analysis import heading, inner_loop, metrics, stability
from ..controllers import CompiledController, make_controller
from ..controllers.wheel_pi import ContinuousPIConfig
from ..robot import Robot
from ..scenarios import load_scenario, load_scenarios
from ..sim import Scenario, SimConfig, Trajectory, simulate, simulate_batch
from .jobs import Erratum, FigureResult, Row, Verdict, figure, listing_row, save_figure_files

__all__ = [
    "ASYMPTOTIC_DURATION_S",
    "HEADING_CONVERGED_RAD",
    "asymptotic_check",
    "fixed_heading_error",
    "polar_errors",
    "settling_time",
    "wheel_step_scenarios",
]

#: Length of the asymptotic check [s]: long enough for the slowest stable angle mode of the
#: thesis gains to die out, short enough that the distance stays far above 1e-300 m.
ASYMPTOTIC_DURATION_S = 40.0

#: An angle error [rad] below this at the end of the asymptotic check counts as gone.
HEADING_CONVERGED_RAD = 0.01

#: Largest deviation [m] of a simulated hardware path from the ideal one that counts as close.
PATH_DEVIATION_OK_M = 0.10

#: Largest final heading error [rad] of the posture hardware run that counts as on target.
FINAL_HEADING_OK_RAD = math.radians(10.0)


# ---- measurement helpers --------------------------------------------------------------------
def polar_errors(
    traj: Trajectory, goal: Sequence[float]
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Distance, pointing error and approach error of a run, sample by sample.

    Parameters
    ----------
    traj : Trajectory
        A run.
    goal : sequence of float
        ``(x, y)`` or ``(x, y, theta)`` [m, m, rad]; without a heading the approach error is
        zero.

    Returns
    -------
    tuple of numpy.ndarray
        ``d`` [m], ``alpha = wrap(beta - theta)`` and ``alpha_d = wrap(beta - theta_goal)``
        [rad], with ``beta`` the bearing of the goal from the robot (eqs 4.20-4.22, 4.34-4.37).
    """
    x, y, th = traj.pose[:, 0], traj.pose[:, 1], traj.pose[:, 2]
    ex, ey = goal[0] - x, goal[1] - y
    beta = np.arctan2(ey, ex)
    alpha = np.angle(np.exp(1j * (beta - th)))
    alpha_d = np.angle(np.exp(1j * (beta - goal[2]))) if len(goal) > 2 else np.zeros_like(beta)
    return np.hypot(ex, ey), alpha, alpha_d


def settling_time(
    time_s: NDArray[np.float64], value: NDArray[np.float64], target: float, band: float
) -> float | None:
    """First time after which ``|value - target| <= band`` for good; None if never."""
    outside = np.flatnonzero(np.abs(value - target) > band)
    if outside.size == 0:
        return float(time_s[0])
    if outside[-1] == value.size - 1:
        return None
    return float(time_s[outside[-1] + 1])


def fixed_heading_error(k_s: float, k_theta: float) -> float:
    """The heading error [rad] at which the cartesian law turns at a constant rate.

    The heading error obeys ``e' = k_s sin(e) cos(e) - k_theta e`` (see
    :func:`diffdrive.analysis.stability.cartesian_error_rates`). For ``k_theta < k_s`` the
    origin is unstable and ``e`` settles at the positive root of the right-hand side in
    (0, pi/2); otherwise the only root there is 0.

    Examples
    --------
    >>> round(fixed_heading_error(0.7, 0.5), 4)
    0.6863
    >>> fixed_heading_error(0.3, 0.5)
    0.0
    """
    if k_theta >= k_s:
        return 0.0
    from scipy.optimize import brentq

    def rate(e: float) -> float:
        return 0.5 * k_s * math.sin(2.0 * e) - k_theta * e

    return float(brentq(rate, 1e-9, 0.5 * math.pi))


def _quiet(build: Callable[[], Any]) -> tuple[Any, list[str]]:
    """Build something that may warn about gains outside the stability region."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RuntimeWarning)
        value = build()
    return value, [str(w.message) for w in caught]


@cache
def _sweep(name: str) -> tuple[tuple[Scenario, ...], tuple[Trajectory, ...], tuple[str, ...]]:
    scenarios, caught = _quiet(lambda: load_scenarios(name))
    return tuple(scenarios), tuple(simulate_batch(scenarios)), tuple(caught)


@cache
def asymptotic_check(
    system: str, gains: tuple[tuple[float, float], ...], duration: float = ASYMPTOTIC_DURATION_S
) -> tuple[dict[str, Any], ...]:
    """Check, gain by gain, whether the angle errors of the cartesian or posture law die out.

    Each gain pair runs from ``(-1, -1, 0)`` to the origin (the geometry of Figs 4.16 and
    4.24 shifted so that the goal has full floating-point resolution) on the kinematic model,
    with no singular region, no stop radius and no reversing, for ``duration`` seconds.

    Parameters
    ----------
    system : {"cartesian", "posture"}
        Which law; the posture goal heading is pi/2 as in Fig 4.24.
    gains : tuple of (k_s, k_theta)
        Gain pairs [1/s].
    duration : float
        Run length [s].

    Returns
    -------
    tuple of dict
        Per pair: ``k_s``, ``k_theta``, ``final_distance_m``, ``final_angle_error_rad`` (the
        larger of ``|alpha|`` and ``|alpha_d|`` at the end), ``late_swing_rad`` (its largest
        value over the last quarter of the run), ``earlier_swing_rad`` (over the second
        quarter) and ``converges`` (the angle error ends below
        :data:`HEADING_CONVERGED_RAD`, or, for the oscillating posture angles, the swing has
        at least halved from the second to the last quarter, with the distance down a
        thousandfold).
    """
    if system not in ("cartesian", "posture"):
        raise ValueError(f"system must be 'cartesian' or 'posture', got {system!r}")
    goal: tuple[float, ...] = (0.0, 0.0) if system == "cartesian" else (0.0, 0.0, 0.5 * math.pi)
    sim = SimConfig(
        dt=1e-3, duration=duration, goal_tolerance=1e-200, stop_at_goal=False, record_dt=0.05
    )
    extra = {} if system == "cartesian" else {"allow_reverse": False}

    def build() -> list[Scenario]:
        return [
            Scenario(
                make_controller(system, k_s=a, k_theta=b, singular_radius=0.0, **extra),
                start=(-1.0, -1.0, 0.0),
                goal=goal,
                robot=Robot(max_wheel_speed=math.inf),  # the analysis's ideal unicycle
                sim=sim,
                name=f"{system} asymptotic k_s={a:g} k_theta={b:g}",
            )
            for a, b in gains
        ]

    scenarios, _ = _quiet(build)
    rows = []
    for (a, b), traj in zip(gains, simulate_batch(scenarios), strict=True):
        d, alpha, alpha_d = polar_errors(traj, goal)
        err = np.maximum(np.abs(alpha), np.abs(alpha_d))
        n = err.size
        late, earlier = float(err[3 * n // 4 :].max()), float(err[n // 4 : n // 2].max())
        # the posture angles oscillate: a swing that halves from the second quarter to the
        # last is dying out (the slowest stable thesis gains take it down by about e)
        shrinking = system == "posture" and late < 0.5 * earlier and d[-1] < 1e-3 * d[0]
        rows.append(
            {
                "k_s": a,
                "k_theta": b,
                "final_distance_m": float(d[-1]),
                "final_angle_error_rad": float(err[-1]),
                "late_swing_rad": late,
                "earlier_swing_rad": earlier,
                "converges": bool(err[-1] < HEADING_CONVERGED_RAD or shrinking),
            }
        )
    return tuple(rows)


def _config(sc: Scenario) -> Any:
    """The config of a scenario's built-in controller."""
    if not isinstance(sc.controller, CompiledController):
        raise TypeError(f"{sc.name}: expected a built-in controller")
    return sc.controller.config


def _controller_name(sc: Scenario) -> str:
    _config(sc)  # raises for a Python controller
    return str(getattr(sc.controller, "name", ""))


def _pose(p: Sequence[float]) -> list[float]:
    return [float(p[0]), float(p[1]), float(math.remainder(p[2], 2.0 * math.pi))]


def _first_inside(d: NDArray[np.float64], radius: float) -> int | None:
    idx = np.flatnonzero(d < radius)
    return int(idx[0]) if idx.size else None


def _fmt_time(t: float | None) -> str:
    return "never" if t is None else f"{t:.2f} s"


def _fmt_list(values: Sequence[Any]) -> str:
    return ", ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in values)


def _case(g: float, z: float) -> str:
    return f"g = {g:g}, z = {z:g}"


def _db(ratio: float) -> float | None:
    """A gain margin as a ratio in dB; None when there is none (infinite)."""
    return 20.0 * math.log10(ratio) if math.isfinite(ratio) and ratio > 0 else None


def _step_rows(rows: Sequence[dict[str, Any]]) -> list[Row]:
    """Table 4.1's cells as rows: computed settling time and overshoot against the claims.

    The tolerances are those of :func:`diffdrive.analysis.metrics.verdict`: 10 % of the claim,
    at least 0.01 s and 0.5 percentage points.
    """
    out = []
    for r in rows:
        case = _case(r["g"], r["z"])
        out.append(
            Row(
                "settling time (2 % band)",
                "s",
                r["settling_time_s"],
                r["thesis_settling_time_s"],
                tol_abs=metrics.SETTLING_ABS_TOL_S,
                tol_rel=metrics.RELATIVE_TOL,
                case=case,
                source="Table 4.1",
            )
        )
        out.append(
            Row(
                "overshoot",
                "%",
                r["overshoot_pct"],
                r["thesis_overshoot_pct"],
                tol_abs=metrics.OVERSHOOT_ABS_TOL_PCT,
                tol_rel=metrics.RELATIVE_TOL,
                case=case,
                source="Table 4.1",
            )
        )
    return out


# ---- the wheel-speed loop (Figs 4.3-4.6, Table 4.1) -------------------------------------------
_LOOP_CLAIM = (
    "Three PI designs with a double low-pass filter at 100 rad/s (eq 4.2, Table 4.1) control "
    "the wheel speed on the plant of eq 4.1."
)


@cache
def _table_rows() -> tuple[dict[str, Any], ...]:
    return tuple(inner_loop.table_4_1(inner_loop.thesis_plant()))


def _designs() -> tuple[inner_loop.Design, ...]:
    return inner_loop.THESIS_TABLE_4_1


@figure("fig4.3", "Wheel-speed loop G: Bode plot", chapter=4)
def fig_4_3(out: Path) -> FigureResult:
    """Bode plot of the open wheel-speed loops, with their margins."""
    import control

    from ..plotting.analysis_figures import fig_4_3 as draw

    plant = inner_loop.thesis_plant()
    rows = []
    for d in _designs():
        gm, pm, wcg, wcp = control.margin(inner_loop.loop(plant, d.g, d.z))
        stable = bool(np.all(np.real(inner_loop.closed_loop(plant, d.g, d.z).poles()) < 0))
        rows.append(
            {
                "g": d.g,
                "z": d.z,
                "gain_margin": float(gm),
                "phase_margin_deg": float(pm),
                "gain_crossover_rad_s": float(wcp),
                "phase_crossover_rad_s": float(wcg),
                "closed_loop_stable": stable,
            }
        )
    ok = all(r["closed_loop_stable"] and r["phase_margin_deg"] > 0 for r in rows)
    table = []
    for r in rows:
        case = _case(r["g"], r["z"])
        table += [
            Row("closed loop stable", "", r["closed_loop_stable"], True, "equals", case=case,
                source="section 4.1: the designs are used"),
            Row("phase margin", "deg", r["phase_margin_deg"], 0.0, "at_least", case=case,
                source="a stable design"),
            Row("gain margin", "dB", _db(r["gain_margin"]), case=case,
                note="none (infinite)" if _db(r["gain_margin"]) is None else ""),
            Row("gain crossover", "rad/s", r["gain_crossover_rad_s"], case=case),
        ]  # fmt: skip
    return FigureResult(
        caption="Bode magnitude and phase of G = P K (eq 4.3) for the three Table 4.1 designs "
        "on the eq 4.1 plant.",
        files=save_figure_files(draw(), out, "fig4.3"),
        parameters={"plant": "eq 4.1", "designs": [[d.g, d.z] for d in _designs()]},
        claim=_LOOP_CLAIM + " The thesis gives the plot without margins.",
        measured={"designs": rows},
        rows=table,
        explanation=(
            "Every design gives a stable closed loop with phase margins of "
            f"{_fmt_list([r['phase_margin_deg'] for r in rows])} degrees at gain crossovers "
            f"{_fmt_list([r['gain_crossover_rad_s'] for r in rows])} rad/s."
            if ok
            else "At least one design does not give a stable loop with a positive phase margin."
        ),
    )


@figure("fig4.4", "Wheel-speed closed loop H: Bode magnitude", chapter=4)
def fig_4_4(out: Path) -> FigureResult:
    """Bode magnitude of the closed wheel-speed loops, with DC gain and bandwidth."""
    import control

    from ..plotting.analysis_figures import fig_4_4 as draw

    plant = inner_loop.thesis_plant()
    rows = []
    for d in _designs():
        h = inner_loop.closed_loop(plant, d.g, d.z)
        w = np.logspace(-2, 4, 2000)
        mag = np.abs(np.asarray(h(1j * w))).ravel()
        rows.append(
            {
                "g": d.g,
                "z": d.z,
                "dc_gain": float(control.dcgain(h)),
                "bandwidth_rad_s": float(control.bandwidth(h)),
                "peak_db": float(20.0 * np.log10(mag.max())),
            }
        )
    table = []
    for r in rows:
        case = _case(r["g"], r["z"])
        table += [
            Row("DC gain", "1", r["dc_gain"], 1.0, tol_abs=1e-6, case=case,
                source="integral action: unit DC gain"),
            Row("bandwidth (-3 dB)", "rad/s", r["bandwidth_rad_s"], case=case),
            Row("resonant peak", "dB", r["peak_db"], case=case),
        ]  # fmt: skip
    return FigureResult(
        caption="Closed-loop magnitude of H = G / (1 + G) (eq 4.4) for the Table 4.1 designs.",
        files=save_figure_files(draw(), out, "fig4.4"),
        parameters={"plant": "eq 4.1", "designs": [[d.g, d.z] for d in _designs()]},
        claim=_LOOP_CLAIM + " The closed loops follow the speed reference at low frequency.",
        measured={"designs": rows},
        rows=table,
        explanation=(
            "The integrator gives unit DC gain in every design; bandwidths "
            f"{_fmt_list([r['bandwidth_rad_s'] for r in rows])} rad/s, resonant peaks "
            f"{_fmt_list([r['peak_db'] for r in rows])} dB (the peaks are the overshoots of "
            "Table 4.1 seen in frequency)."
        ),
    )


@figure("fig4.5", "Wheel-speed step response", chapter=4)
def fig_4_5(out: Path) -> FigureResult:
    """Step responses of the wheel-speed loop, judged against Table 4.1."""
    from ..plotting.analysis_figures import fig_4_5 as draw

    rows = [dict(r) for r in _table_rows()]
    return FigureResult(
        caption="Unit-step responses of the three Table 4.1 designs on the eq 4.1 plant.",
        files=save_figure_files(draw(), out, "fig4.5"),
        parameters={"plant": "eq 4.1", "settling_band": metrics.SETTLING_BAND},
        claim="The step responses have the settling times and overshoots of Table 4.1.",
        measured={"designs": rows},
        rows=_step_rows(rows),
        explanation=_table_explanation(rows),
    )


def _table_explanation(rows: Sequence[dict[str, Any]]) -> str:
    parts = [
        f"g = {r['g']:g}, z = {r['z']:g}: settling {r['settling_time_s']:.2f} s "
        f"(thesis {r['thesis_settling_time_s']:.2f} s, {r['settling_verdict']}), overshoot "
        f"{r['overshoot_pct']:.1f} % (thesis {r['thesis_overshoot_pct']:g} %, "
        f"{r['overshoot_verdict']})"
        for r in rows
    ]
    return (
        "; ".join(parts)
        + ". Computed on the plant the thesis quotes, with a 2 % band. The PI zero at 5 or "
        "5.5 rad/s sits far above the plant's slow pole at 1.02 rad/s, which brings an "
        "overshoot of about 24 % that the claims of 10 % and 5 % do not show."
    )


@figure("fig4.6", "Wheel-speed control action", chapter=4)
def fig_4_6(out: Path) -> FigureResult:
    """Controller output for a unit speed step."""
    import control

    from ..plotting.analysis_figures import fig_4_6 as draw

    plant = inner_loop.thesis_plant()
    rows = []
    t = np.linspace(0.0, 10.0, 20001)
    for d in _designs():
        u = np.asarray(control.step_response(inner_loop.control_action(plant, d.g, d.z), T=t).y)
        u = u.ravel()
        rows.append(
            {
                "g": d.g,
                "z": d.z,
                "peak_command": float(u.max()),
                "peak_time_s": float(t[int(np.argmax(u))]),
                "final_command": float(u[-1]),
                "expected_final_command": float(1.0 / control.dcgain(plant)),
            }
        )
    table = []
    for r in rows:
        case = _case(r["g"], r["z"])
        table += [
            Row("final command", "1", r["final_command"], r["expected_final_command"],
                tol_rel=0.01, case=case, source="1 / DC gain of eq 4.1"),
            Row("peak command", "1", r["peak_command"], case=case),
            Row("time of the peak", "s", r["peak_time_s"], case=case),
        ]  # fmt: skip
    return FigureResult(
        caption="Controller output for a unit speed-reference step, Table 4.1 designs.",
        files=save_figure_files(draw(), out, "fig4.6"),
        parameters={"plant": "eq 4.1"},
        claim=_LOOP_CLAIM + " The figure shows the command each design needs for a unit step.",
        measured={"designs": rows},
        rows=table,
        explanation=(
            "Each command starts at zero (the double filter), peaks at "
            f"{_fmt_list([r['peak_command'] for r in rows])} per unit step and settles at the "
            f"inverse plant DC gain {rows[0]['expected_final_command']:.3f}. The thesis does "
            "not say what a unit of command is (eq 4.1 hides k_pwm), so only the shapes can be "
            "compared."
        ),
    )


@figure("table4.1", "Table 4.1: wheel-loop designs, claimed and computed", chapter=4)
def table_4_1(out: Path) -> FigureResult:
    """Table 4.1 computed on the eq 4.1 plant and checked in the simulator."""
    rows = [dict(r) for r in _table_rows()]
    sim_rows = _simulated_wheel_steps()
    files = save_figure_files(_table_figure(rows, sim_rows), out, "table4.1")
    sim_ok = all(r["within_10_pct"] for r in sim_rows)
    table = _step_rows(rows)
    for s in sim_rows:
        case = f"simulator, {_case(s['g'], s['z'])}"
        table += [
            Row("settling time (2 % band)", "s", s["simulated_settling_time_s"],
                s["predicted_settling_time_s"], tol_rel=0.1, case=case,
                source="analysis of the simulator's plant"),
            Row("overshoot", "%", s["simulated_overshoot_pct"], s["predicted_overshoot_pct"],
                tol_abs=metrics.OVERSHOOT_ABS_TOL_PCT, tol_rel=0.1, case=case,
                source="analysis of the simulator's plant"),
        ]  # fmt: skip
    fast_thesis, fast_ours = _fast_poles()
    table.append(
        Row("fast plant pole", "rad/s", fast_ours, fast_thesis, tol_rel=0.1,
            case="plant: eq 3.15 with Table 3.1", source="eq 4.1",
            note="-R_a / L_a of Table 3.1")
    )  # fmt: skip
    return FigureResult(
        caption="Settling time (2 % band) and overshoot of each design, computed from the "
        "transfer functions of eqs 4.1-4.4, next to the thesis's claims; last columns: the "
        "simulator's dynamic model with the eq 4.2 loop, against the analysis of its own plant.",
        files=files,
        parameters={"plant": "eq 4.1", "settling_band": metrics.SETTLING_BAND},
        claim="Design 1 settles in 1 s without overshoot, design 2 in 5/3 s with 10 %, "
        "design 3 in 1 s with 5 %.",
        measured={"rows": rows, "simulator": sim_rows},
        rows=table,
        errata=_table_errata(rows, fast_thesis, fast_ours),
        explanation=_table_explanation(rows)
        + (
            " In the simulator (motor of Table 3.1, volts straight to the motor, PWM quantised "
            "to 1/255) the wheel follows a small speed step within 10 % of the settling time "
            "and overshoot the analysis predicts for that plant."
            if sim_ok
            else " The simulator's wheel step does not match the analysis of its own plant."
        ),
    )


def _fast_poles() -> tuple[float, float]:
    """The fast pole [rad/s] of eq 4.1 and of eq 3.15 with Table 3.1's motor."""
    thesis = float(np.real(inner_loop.thesis_plant().poles()).min())
    ours = float(np.real(inner_loop.our_plant(Robot().motor, k_pwm=1.0).poles()).min())
    return thesis, ours


def _table_errata(
    rows: Sequence[dict[str, Any]], fast_thesis: float, fast_ours: float
) -> list[Erratum]:
    out = []
    over = [r for r in rows if r["overshoot_verdict"] != "agrees"]
    if over:
        out.append(
            Erratum(
                "thesis",
                "Table 4.1's overshoots: on the eq 4.1 plant "
                + ", ".join(
                    f"{_case(r['g'], r['z'])} overshoots {r['overshoot_pct']:.1f} % (claimed "
                    f"{r['thesis_overshoot_pct']:g} %)"
                    for r in over
                )
                + ".",
            )
        )
    slow = [r for r in rows if r["settling_verdict"] != "agrees"]
    if slow:
        out.append(
            Erratum(
                "thesis",
                "Table 4.1's settling times: "
                + ", ".join(
                    f"{_case(r['g'], r['z'])} settles in {r['settling_time_s']:.2f} s (claimed "
                    f"{r['thesis_settling_time_s']:.2f} s)"
                    for r in slow
                )
                + ".",
            )
        )
    if not math.isclose(fast_thesis, fast_ours, rel_tol=0.1):
        out.append(
            Erratum(
                "thesis",
                f"Eq 4.1's fast pole {fast_thesis:.0f} rad/s is not Table 3.1's motor "
                f"(-R_a/L_a = {fast_ours:.0f} rad/s): the quoted plant and the motor table "
                "cannot both hold.",
            )
        )
    return out


#: Speed step [rad/s] small enough that no design's command reaches the 6 V supply.
WHEEL_STEP_RAD_S = 0.6


def wheel_step_scenarios() -> list[Scenario]:
    """The wheel-speed steps of Table 4.1's designs: one open-loop run per wheel-loop design."""
    robot0 = Robot(model="dynamic")
    return [
        Scenario(
            make_controller("constant", v=WHEEL_STEP_RAD_S * robot0.wheel_radius, omega=0.0),
            goal=(100.0, 0.0),
            robot=replace(robot0, wheel_loop=ContinuousPIConfig(g=d.g, z=d.z)),
            sim=SimConfig(dt=1e-3, duration=6.0, record_dt=1e-3, stop_at_goal=False),
            name=f"wheel step g={d.g:g} z={d.z:g}",
        )
        for d in _designs()
    ]


@cache
def _simulated_wheel_steps() -> tuple[dict[str, Any], ...]:
    import control

    robot0 = Robot(model="dynamic")
    plant = inner_loop.our_plant(robot0.motor, k_pwm=1.0)
    scenarios = wheel_step_scenarios()
    rows = []
    for d, traj in zip(_designs(), simulate_batch(scenarios), strict=True):
        info = control.step_info(
            traj.wheel_speed[:, 0], traj.time, yfinal=WHEEL_STEP_RAD_S, SettlingTimeThreshold=0.02
        )
        predicted = metrics.step_metrics(inner_loop.closed_loop(plant, d.g, d.z))
        ts, os_ = float(info["SettlingTime"]), float(info["Overshoot"])
        ok_ts = abs(ts - predicted["settling_time_s"]) <= 0.1 * predicted["settling_time_s"]
        ok_os = abs(os_ - predicted["overshoot_pct"]) <= max(
            0.1 * predicted["overshoot_pct"], metrics.OVERSHOOT_ABS_TOL_PCT
        )
        rows.append(
            {
                "g": d.g,
                "z": d.z,
                "step_rad_s": WHEEL_STEP_RAD_S,
                "simulated_settling_time_s": ts,
                "simulated_overshoot_pct": os_,
                "predicted_settling_time_s": predicted["settling_time_s"],
                "predicted_overshoot_pct": predicted["overshoot_pct"],
                "within_10_pct": bool(ok_ts and ok_os),
            }
        )
    return tuple(rows)


def _table_figure(rows: Sequence[dict[str, Any]], sim_rows: Sequence[dict[str, Any]]) -> Any:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9.0, 2.0), layout="constrained")
    ax = fig.add_subplot()
    ax.axis("off")
    header = [
        "g",
        "z",
        "t_s thesis [s]",
        "t_s computed [s]",
        "OS thesis [%]",
        "OS computed [%]",
        "t_s simulated [s]",
        "OS simulated [%]",
    ]
    body = [
        [
            f"{r['g']:g}",
            f"{r['z']:g}",
            f"{r['thesis_settling_time_s']:.2f}",
            f"{r['settling_time_s']:.2f}",
            f"{r['thesis_overshoot_pct']:g}",
            f"{r['overshoot_pct']:.1f}",
            f"{s['simulated_settling_time_s']:.2f}",
            f"{s['simulated_overshoot_pct']:.1f}",
        ]
        for r, s in zip(rows, sim_rows, strict=True)
    ]
    table = ax.table(cellText=body, colLabels=header, loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(9)
    table.scale(1.0, 1.4)
    for i, r in enumerate(rows, start=1):
        for col, key in ((3, "settling_verdict"), (5, "overshoot_verdict")):
            colour = "#d8f0d8" if r[key] == "agrees" else "#f6d5d5"
            table[i, col].set_facecolor(colour)
    ax.set_title("Table 4.1 (eq 4.1 plant; simulated: Table 3.1 motor, volts in)")
    return fig


# ---- the heading loop (Figs 4.9-4.12) ----------------------------------------------------------
_HEADING_CLAIM = (
    "A proportional heading loop k_theta = g (eq 4.10) on P_theta = H / s (eq 4.9, printed "
    "as 24570 / ((s + 4995)(s + 4.957) s)) for g = 0.5, 1 and 2."
)


def _heading_row(plant: Any, g: float) -> dict[str, float]:
    import control

    row = heading.heading_loop_metrics(plant, g)
    row["bandwidth_rad_s"] = float(control.bandwidth(heading.heading_closed_loop(plant, g)))
    return row


@cache
def _heading_rows() -> tuple[tuple[dict[str, float], ...], tuple[dict[str, float], ...]]:
    full = heading.heading_plant()
    printed = heading.printed_heading_plant()
    return (
        tuple(_heading_row(full, g) for g in heading.HEADING_GAINS),
        tuple(_heading_row(printed, g) for g in heading.HEADING_GAINS),
    )


#: The heading-loop quantities: label and unit.
_HEADING_QUANTITIES: dict[str, tuple[str, str]] = {
    "gain_crossover_rad_s": ("gain crossover", "rad/s"),
    "phase_margin_deg": ("phase margin", "deg"),
    "gain_margin_db": ("gain margin", "dB"),
    "bandwidth_rad_s": ("bandwidth (-3 dB)", "rad/s"),
    "settling_time_s": ("settling time (2 % band)", "s"),
    "overshoot_pct": ("overshoot", "%"),
}


def _heading_result(
    fig_id: str,
    caption: str,
    draw: Callable[[], Any],
    out: Path,
    keys: list[str],
    *,
    equation_rows: bool = False,
) -> FigureResult:
    full, printed = _heading_rows()
    rows = []
    table = []
    for f, p in zip(full, printed, strict=True):
        row: dict[str, Any] = {"g": f["g"]}
        for k in keys:
            tol = metrics.OVERSHOOT_ABS_TOL_PCT if k == "overshoot_pct" else 1e-9
            v = metrics.verdict(f[k], p[k], tol)
            row[k] = f[k]
            row[f"{k}_eq_4_9"] = p[k]
            row[f"{k}_verdict"] = v
            label, unit = _HEADING_QUANTITIES[k]
            table.append(
                Row(label, unit, f[k], p[k], tol_abs=tol, tol_rel=metrics.RELATIVE_TOL,
                    case=f"g = {f['g']:g}", source="eq 4.9 as printed")
            )  # fmt: skip
        rows.append(row)
    check = heading.check_eq_4_9()
    errata: list[Erratum] = []
    if equation_rows:
        recon = check["reconstruction"]
        order = check["loop_with_filter"]["order"]
        table += [
            Row("numerator of H/s", "1/s^3", recon["numerator"], check["printed"]["numerator"],
                tol_abs=0.5, case="eq 4.9", source="eq 4.9 as printed",
                note="design 1 without the filter: 7.5 x 3300"),
            Row("order of H/s", "count", order, 3, "equals", case="eq 4.9",
                source="eq 4.9 as printed", note="the loop of eqs 4.2-4.4, filter included"),
        ]  # fmt: skip
        if abs(recon["numerator"] - check["printed"]["numerator"]) > 0.5:
            errata.append(
                Erratum(
                    "thesis",
                    f"Eq 4.9's numerator is printed {check['printed']['numerator']:.0f}; the "
                    f"loop it stands for gives 7.5 x 3300 = {recon['numerator']:.0f} (two "
                    f"digits swapped), and that loop is of order {order}, not 3.",
                )
            )
    detail = "; ".join(
        f"g = {r['g']:g}: "
        + ", ".join(f"{k} {r[k]:.3g} (eq 4.9: {r[k + '_eq_4_9']:.3g})" for k in keys)
        for r in rows
    )
    return FigureResult(
        caption=caption,
        files=save_figure_files(draw(), out, fig_id),
        parameters={"gains": list(heading.HEADING_GAINS), "inner_loop": "design 1 on eq 4.1"},
        claim=_HEADING_CLAIM,
        measured={"gains": rows, "eq_4_9_check": check},
        rows=table,
        errata=errata,
        explanation=(
            f"Our loop (the full sixth-order H/s) against the printed eq 4.9: {detail}. "
            + str(check["conclusion"])
        ),
    )


@figure("fig4.9", "Heading loop G_theta: Bode plot", chapter=4)
def fig_4_9(out: Path) -> FigureResult:
    """Bode plot of the heading loop, margins against the printed eq 4.9 plant."""
    from ..plotting.analysis_figures import fig_4_9 as draw

    return _heading_result(
        "fig4.9",
        "Bode magnitude and phase of G_theta = g P_theta (eq 4.11), g = 0.5, 1, 2.",
        draw,
        out,
        ["gain_crossover_rad_s", "phase_margin_deg", "gain_margin_db"],
        equation_rows=True,
    )


@figure("fig4.10", "Heading closed loop H_theta: Bode magnitude", chapter=4)
def fig_4_10(out: Path) -> FigureResult:
    """Closed heading loop magnitude; bandwidths against eq 4.9."""
    from ..plotting.analysis_figures import fig_4_10 as draw

    return _heading_result(
        "fig4.10",
        "Magnitude of H_theta = G_theta / (1 + G_theta) (eq 4.12), g = 0.5, 1, 2.",
        draw,
        out,
        ["bandwidth_rad_s"],
    )


@figure("fig4.11", "Heading step response", chapter=4)
def fig_4_11(out: Path) -> FigureResult:
    """Heading step responses; settling and overshoot against eq 4.9."""
    from ..plotting.analysis_figures import fig_4_11 as draw

    return _heading_result(
        "fig4.11",
        "Heading response to a unit heading step, g = 0.5, 1, 2.",
        draw,
        out,
        ["settling_time_s", "overshoot_pct"],
    )


@figure("fig4.12", "Heading control action", chapter=4)
def fig_4_12(out: Path) -> FigureResult:
    """Turn-rate command for a heading step; settling against eq 4.9."""
    from ..plotting.analysis_figures import fig_4_12 as draw

    return _heading_result(
        "fig4.12",
        "Turn-rate command for a unit heading step (it starts at g and decays), g = 0.5, 1, 2.",
        draw,
        out,
        ["settling_time_s"],
    )


# ---- cartesian and posture sweeps (Figs 4.16-4.19, 4.24-4.27) -----------------------------------
def _labels(scenarios: Sequence[Scenario]) -> list[str]:
    return [f"k_s = {_config(sc).k_s:g}" for sc in scenarios]


def _sweep_rows(system: str, name: str) -> list[dict[str, Any]]:
    scenarios, trajs, _ = _sweep(name)
    gains = tuple((float(_config(sc).k_s), float(_config(sc).k_theta)) for sc in scenarios)
    asym = asymptotic_check(system, gains)
    rows = []
    for sc, traj, (k_s, k_theta), a in zip(scenarios, trajs, gains, asym, strict=True):
        d, alpha, alpha_d = polar_errors(traj, sc.goal)
        row: dict[str, Any] = {
            "k_s": k_s,
            "k_theta": k_theta,
            "linear_stable": bool(stability.analytic_condition(k_s, k_theta)),
            "reached_goal": traj.reached_goal,
            "time_to_goal_s": traj.time_to_goal,
            "final_pose": _pose(traj.final_pose),
            "final_distance_m": traj.final_distance,
            "path_length_m": traj.path_length,
            "heading_turned_rad": float(traj.pose[:, 2].max() - traj.pose[:, 2].min()),
            "asymptotic": a,
            "errors_converge": a["converges"],
        }
        if system == "cartesian":
            i = _first_inside(d, 0.01)
            row["heading_error_at_1cm_rad"] = None if i is None else float(abs(alpha[i]))
            row["predicted_fixed_heading_error_rad"] = fixed_heading_error(k_s, k_theta)
        else:
            i = _first_inside(d, 0.02)
            row["approach_error_at_2cm_rad"] = None if i is None else float(abs(alpha_d[i]))
            row["final_heading_error_rad"] = float(
                abs(math.remainder(traj.final_pose[2] - sc.goal[2], 2.0 * math.pi))
            )
        for comp, col in (("x", 0), ("y", 1)):
            span = sc.goal[col] - sc.start[col]
            series = traj.pose[:, col]
            row[f"{comp}_settling_time_s"] = settling_time(
                traj.time, series, sc.goal[col], 0.02 * abs(span)
            )
            row[f"{comp}_overshoot_pct"] = float(
                max(0.0, 100.0 * (np.max(np.sign(span) * (series - sc.goal[col]))) / abs(span))
            )
        rows.append(row)
    return rows


def _sweep_verdict(rows: Sequence[dict[str, Any]], system: str) -> tuple[Verdict, str]:
    stable = [r["linear_stable"] for r in rows]
    reached = [r["reached_goal"] for r in rows]
    converge = [r["errors_converge"] for r in rows]
    gains = _fmt_list([r["k_s"] for r in rows])
    k_theta = rows[0]["k_theta"]
    inside = [r["k_s"] for r in rows if r["linear_stable"]]
    outside = [r["k_s"] for r in rows if not r["linear_stable"]]
    what = (
        "the heading error settles at a non-zero value (predicted "
        + _fmt_list(
            [r["predicted_fixed_heading_error_rad"] for r in rows if not r["linear_stable"]]
        )
        + " rad) and the robot spirals into the goal, turning for ever"
        if system == "cartesian"
        else "the approach and pointing angles keep swinging (late swings "
        + _fmt_list([r["asymptotic"]["late_swing_rad"] for r in rows if not r["linear_stable"]])
        + " rad) while the distance shrinks: the robot weaves round the approach line"
    )
    summary = (
        f"k_s = {gains} with k_theta = {k_theta:g}; inside the region: k_s = "
        f"{_fmt_list(inside) or 'none'}, outside: {_fmt_list(outside) or 'none'}. Reached the "
        f"goal: {reached}. Times to goal "
        f"{_fmt_list([r['time_to_goal_s'] or math.nan for r in rows])} s. Angle errors die out "
        f"in the asymptotic check: {converge}."
    )
    if reached == stable:
        return "agrees", summary + " Exactly the gains inside the region reach the goal."
    if converge == stable:
        return "partly", (
            summary + " Every run reaches the goal position, so gains outside the region do not "
            "fail to converge as the thesis says; what they lose is the heading: " + what + ". "
            "The packaged runs hide this near the goal, where the singular-region law takes over."
        )
    return "differs", summary + " The simulated convergence does not follow the region."


def _sweep_table(rows: Sequence[dict[str, Any]], system: str, focus: str) -> list[Row]:
    """One case per gain: reached, angle errors, the focus figure's own numbers, eq 4.53."""
    claim = "section 4.3.3" if system == "cartesian" else "section 4.4.3"
    table: list[Row] = []
    for r in rows:
        case = f"k_s = {r['k_s']:g}, k_theta = {r['k_theta']:g}"
        inside = r["linear_stable"]
        table += [
            Row("inside k_theta > k_s > 0", "", inside, case=case, source="eq 4.33 / 4.53"),
            Row("reaches the goal", "", r["reached_goal"], inside, "equals", case=case,
                source=f"{claim}: converges only inside"),
            Row("angle errors die out (asymptotic check)", "", r["errors_converge"], inside,
                "equals", case=case, source=f"{claim}: converges only inside"),
            Row("time to goal", "s", r["time_to_goal_s"], case=case),
        ]  # fmt: skip
        if system == "cartesian":
            table.append(
                Row("heading error 1 cm from the goal", "rad", r["heading_error_at_1cm_rad"],
                    case=case, note="predicted fixed error "
                    f"{r['predicted_fixed_heading_error_rad']:.3g} rad")
            )  # fmt: skip
        else:
            table.append(
                Row("approach error 2 cm from the goal", "rad", r["approach_error_at_2cm_rad"],
                    case=case)
            )  # fmt: skip
            roots = stability.posture_eigenvalues(r["k_s"], r["k_theta"])
            largest = float(np.max(roots.real))
            if inside:
                table += [
                    Row("roots of the eq 4.52 matrix real", "",
                        bool(np.all(np.abs(roots.imag) < 1e-12)), True, "equals", case=case,
                        source="eq 4.53: negative real roots"),
                    Row("largest real part of those roots", "1/s", largest, 0.0, "at_most",
                        case=case, source="eq 4.53: negative real roots"),
                ]  # fmt: skip
            else:
                table.append(Row("largest real part of the eq 4.52 roots", "1/s", largest,
                                 case=case))  # fmt: skip
        if focus in ("x", "y"):
            table += [
                Row(f"{focus} settling time (2 % of the move)", "s",
                    r[f"{focus}_settling_time_s"], case=case),
                Row(f"{focus} overshoot", "%", r[f"{focus}_overshoot_pct"], case=case),
            ]  # fmt: skip
        elif focus == "theta":
            table += [
                Row("heading swing", "rad", r["heading_turned_rad"], case=case),
                Row("final heading", "rad", r["final_pose"][2], case=case),
            ]  # fmt: skip
    return table


def _sweep_errata(rows: Sequence[dict[str, Any]], system: str) -> list[Erratum]:
    out: list[Erratum] = []
    outside_reached = [r for r in rows if not r["linear_stable"] and r["reached_goal"]]
    if outside_reached:
        lost = "heading error" if system == "cartesian" else "approach and pointing angles"
        gains = _fmt_list([r["k_s"] for r in outside_reached])
        fixed = [r for r in outside_reached if r.get("predicted_fixed_heading_error_rad", 0) > 0]
        extra = (
            " (it settles at "
            + ", ".join(
                f"{r['predicted_fixed_heading_error_rad']:.3g} rad at k_s = {r['k_s']:g}"
                for r in fixed
            )
            + " and the robot spirals in)"
            if system == "cartesian" and fixed
            else ""
            if system == "cartesian"
            else " (they keep swinging while the distance shrinks)"
        )
        out.append(
            Erratum(
                "thesis",
                f"{system.capitalize()} stabilisation outside k_theta > k_s: k_s = {gains} "
                f"still reach the goal position; what they lose is the {lost}{extra}.",
            )
        )
    if system == "cartesian":
        out += [
            Erratum(
                "departure",
                "Listing A.4 never wraps the heading error to (-pi, pi]; our law always does "
                "(where the listing's error leaves that range its robot stalls on a line).",
            ),
            Erratum(
                "departure",
                f"k_theta = {rows[0]['k_theta']:g} as listing A.4; the text of section 4.3.3 "
                "says 0.4.",
            ),
        ]
    else:
        complex_at = [
            r["k_s"]
            for r in rows
            if r["linear_stable"]
            and np.any(np.abs(stability.posture_eigenvalues(r["k_s"], r["k_theta"]).imag) > 1e-12)
        ]
        if complex_at:
            out.append(
                Erratum(
                    "thesis",
                    f"Eq 4.53 promises negative real roots for k_theta > k_s > 0, but at k_s = "
                    f"{_fmt_list(complex_at)} with k_theta = {rows[0]['k_theta']:g} they are "
                    "complex (negative real parts, so still stable): real only when "
                    "(k_theta - k_s)^2 >= 4 k_s k_theta.",
                )
            )
    return out


_CART = "thesis/fig4.16"
_POST = "thesis/fig4.24"
_CART_CLAIM = (
    "From (0, 0) to (100, 100) cm with k_s = 0.1, 0.3, 0.5, 0.7 (k_theta = 0.4 in the text, "
    "0.5 in listing A.4, which we follow): the system converges only where k_theta > k_s > 0."
)
_POST_CLAIM = (
    "From (0, 0, 0) to (100 cm, 100 cm, pi/2) with k_s = 0.1, 0.3, 0.5, 0.7 and k_theta = 0.4: "
    "the system converges only where k_theta > k_s > 0."
)


#: The listing scenario that runs the thesis's own code for each packaged sweep.
_LISTING = {_CART: "listing/A.4", _POST: "listing/A.5"}
#: Paths closer than this [m] to the listing's are the same run (issue 13's 5 mm).
LISTING_TOLERANCE_M = 0.005


def _listing_comparison(
    name: str, scenarios: Sequence[Scenario], trajs: Sequence[Trajectory]
) -> str:
    """Our runs against the listing's own code: the largest deviation and where it stalls."""
    listing = _LISTING.get(name)
    if listing is None:
        return ""
    _, ref, _ = _sweep(listing)
    devs, ends = [], []
    for ours, theirs in zip(trajs, ref, strict=True):
        n = min(len(ours.time), len(theirs.time))
        gap = np.hypot(*(ours.pose[:n, :2] - theirs.pose[:n, :2]).T)
        devs.append(round(float(gap.max()) * 1e3, 1))
        goal = np.asarray(theirs.goal[:2])
        ends.append(round(float(np.hypot(*(np.asarray(theirs.final_pose[:2]) - goal))), 4))
    gains = _fmt_list([float(sc.controller.config.k_s) for sc in scenarios])  # type: ignore[union-attr]
    text = (
        f" Against the listing's own code ({listing}: heading error not wrapped, no singular "
        f"radius), our runs at k_s = {gains} depart by at most {_fmt_list(devs)} mm; the "
        f"listing ends {_fmt_list(ends)} m from the goal."
    )
    if name == _CART:
        text += (
            " Where the listing stalls short of the goal its heading error has left "
            "(-pi, pi]: the angle wrap, not instability, stops the thesis's runs at the larger "
            "gains."
        )
    return text


def _sweep_job(
    fig_id: str,
    system: str,
    name: str,
    draw: Callable[..., Any],
    caption: str,
    claim: str,
    out: Path,
    focus: str,
) -> FigureResult:
    scenarios, trajs, caught = _sweep(name)
    rows = _sweep_rows(system, name)
    _, explanation = _sweep_verdict(rows, system)
    explanation += _listing_comparison(name, scenarios, trajs)
    table = _sweep_table(rows, system, focus)
    listing_runs: tuple[Trajectory, ...] | None = None
    if name in _LISTING:
        # the listing's own runs in the same axes, and how far ours are from them: judged on
        # the path (Figs 4.16, 4.24), the same numbers for information beside x, y, theta(t)
        listing_runs = _sweep(_LISTING[name])[1]
        for r, ours, theirs in zip(rows, trajs, listing_runs, strict=True):
            n = min(len(ours.time), len(theirs.time))
            gap = float(np.hypot(*(ours.pose[:n, :2] - theirs.pose[:n, :2]).T).max())
            case = f"k_s = {r['k_s']:g}, k_theta = {r['k_theta']:g}"
            row = listing_row(case, gap, LISTING_TOLERANCE_M)
            table.append(row if focus == "xy" else replace(row, rule="info"))
    labels = _labels(scenarios)
    figure_ = (
        draw(list(trajs), labels)
        if listing_runs is None
        else draw(list(trajs), labels, listing=list(listing_runs))
    )
    if focus in ("x", "y"):
        explanation += (
            f" {focus}(t): settling times (2 % of the move) "
            f"{_fmt_list([r[f'{focus}_settling_time_s'] or math.nan for r in rows])} s, "
            f"overshoots {_fmt_list([r[f'{focus}_overshoot_pct'] for r in rows])} %."
        )
    elif focus == "theta":
        explanation += (
            " Total heading swing "
            f"{_fmt_list([r['heading_turned_rad'] for r in rows])} rad, final headings "
            f"{_fmt_list([r['final_pose'][2] for r in rows])} rad."
        )
    first = scenarios[0]
    return FigureResult(
        caption=caption,
        files=save_figure_files(figure_, out, fig_id),
        scenarios=[name] if listing_runs is None else [name, _LISTING[name]],
        parameters={
            "k_s": [r["k_s"] for r in rows],
            "k_theta": rows[0]["k_theta"],
            "start": list(first.start),
            "goal": list(first.goal),
            "dt_s": first.sim.dt,
            "duration_s": first.sim.duration,
            "gain_warnings": list(caught),
        },
        claim=claim,
        measured={"runs": rows},
        rows=table,
        # the four figures of a sweep are the same runs: their errata are listed once
        errata=_sweep_errata(rows, system) if focus == "xy" else [],
        explanation=explanation,
    )


def _make_sweep_jobs() -> None:
    from ..plotting import control_figures as cf

    specs = [
        ("fig4.16", "cartesian", _CART, cf.fig_4_16, "Cartesian stabilisation: path", "xy"),
        ("fig4.17", "cartesian", _CART, cf.fig_4_17, "Cartesian stabilisation: x(t)", "x"),
        ("fig4.18", "cartesian", _CART, cf.fig_4_18, "Cartesian stabilisation: y(t)", "y"),
        ("fig4.19", "cartesian", _CART, cf.fig_4_19, "Cartesian stabilisation: theta(t)", "theta"),
        ("fig4.24", "posture", _POST, cf.fig_4_24, "Posture stabilisation: path", "xy"),
        ("fig4.25", "posture", _POST, cf.fig_4_25, "Posture stabilisation: x(t)", "x"),
        ("fig4.26", "posture", _POST, cf.fig_4_26, "Posture stabilisation: y(t)", "y"),
        ("fig4.27", "posture", _POST, cf.fig_4_27, "Posture stabilisation: theta(t)", "theta"),
    ]
    for fig_id, system, name, draw, title, focus in specs:
        claim = _CART_CLAIM if system == "cartesian" else _POST_CLAIM
        caption = (
            f"{title} for k_s = 0.1, 0.3, 0.5, 0.7 ({name}; the four figures of the "
            f"{system} sweep are the same runs)."
        )

        def job(
            out: Path,
            fig_id: str = fig_id,
            system: str = system,
            name: str = name,
            draw: Callable[..., Any] = draw,
            caption: str = caption,
            claim: str = claim,
            focus: str = focus,
        ) -> FigureResult:
            return _sweep_job(fig_id, system, name, draw, caption, claim, out, focus)

        job.__name__ = "fig_" + fig_id[3:].replace(".", "_")
        figure(fig_id, title, chapter=4)(job)


_make_sweep_jobs()


# ---- the square path (Fig 4.29) -------------------------------------------------------------
@figure("fig4.29", "Path tracking: the square", chapter=4)
def fig_4_29(out: Path) -> FigureResult:
    """The 1 m square tracked as a sequence of cartesian goals."""
    from ..plotting.control_figures import fig_4_29 as draw

    name = "thesis/fig4.29"
    sc = load_scenario(name)
    traj = simulate(sc)
    cfg = _config(sc)
    waypoints = [list(p) for p in cfg.waypoints]
    lookahead = float(cfg.lookahead)
    xy = traj.pose[:, :2]
    closest = [float(np.hypot(*(xy - np.asarray(p)).T).min()) for p in waypoints]
    # the last corner is also the start: judge it on the second half of the lap only
    half = xy[len(xy) // 2 :]
    closest[-1] = float(np.hypot(*(half - np.asarray(waypoints[-1])).T).min())
    corners_ok = all(c <= lookahead for c in closest)
    reached = traj.reached_goal
    table = [Row("finishes the lap", "", reached, True, "equals", source="section 4.5")]
    table += [
        Row(f"closest approach to corner {i} ({p[0]:g}, {p[1]:g})", "m", c, lookahead,
            "at_most", source="the look-ahead")
        for i, (p, c) in enumerate(zip(waypoints, closest, strict=True), start=1)
    ]  # fmt: skip
    table += [
        Row("time to finish", "s", traj.time_to_goal),
        Row("path length", "m", traj.path_length, note="the square's perimeter is 4 m"),
    ]
    return FigureResult(
        caption="The 1 m x 1 m square followed as a sequence of cartesian goals with a 0.10 m "
        "look-ahead (k_s = 0.2, k_theta = 1); circles show the look-ahead round each corner.",
        files=save_figure_files(draw(traj, waypoints, lookahead), out, "fig4.29"),
        scenarios=[name],
        parameters={
            "waypoints": waypoints,
            "lookahead_m": lookahead,
            "k_s": float(cfg.k_s),
            "k_theta": float(cfg.k_theta),
        },
        claim="The robot tracks the 100 x 100 square with a look-ahead of 10 cm, k_s = 0.2, "
        "k_theta = 1.",
        measured={
            "reached_goal": reached,
            "time_to_goal_s": traj.time_to_goal,
            "final_pose": _pose(traj.final_pose),
            "closest_approach_to_corners_m": closest,
            "path_length_m": traj.path_length,
            "corners_within_lookahead": corners_ok,
        },
        rows=table,
        explanation=(
            f"Closest approach to the corners {_fmt_list(closest)} m (look-ahead "
            f"{lookahead:g} m); lap finished at {_fmt_time(traj.time_to_goal)} over "
            f"{traj.path_length:.2f} m of path (the square's perimeter is 4 m: the look-ahead "
            "cuts each corner). The thesis gives no numbers to compare beyond the shape."
        ),
    )


# ---- the simulated hardware runs (Figs 4.20, 4.28) -------------------------------------------
def _ideal(sc: Scenario) -> Scenario:
    """The same controller on the kinematic model, true pose fed back at every step."""
    robot = Robot(
        wheel_radius=sc.robot.wheel_radius,
        wheel_separation=sc.robot.wheel_separation,
        model="kinematic",
        ticks_per_rev=sc.robot.ticks_per_rev,
        max_wheel_speed=math.inf,  # ideal: no motor limit either
    )
    sim = replace(sc.sim, feedback="truth", control_period=None, stop_at_goal=True)
    return sc.replace(robot=robot, sim=sim, name=f"{sc.name} (ideal)")


def _deviation(path: NDArray[np.float64], ideal: NDArray[np.float64]) -> float:
    """Largest distance [m] from a point of ``path`` to the nearest point of ``ideal``."""
    worst = 0.0
    for chunk in np.array_split(path, max(1, len(path) // 500)):
        dist = np.hypot(
            chunk[:, None, 0] - ideal[None, :, 0], chunk[:, None, 1] - ideal[None, :, 1]
        )
        worst = max(worst, float(dist.min(axis=1).max()))
    return worst


def _hardware_job(
    fig_id: str, name: str, out: Path, claim: str, draw: Callable[..., Any]
) -> FigureResult:
    sc = load_scenario(name)
    traj = simulate(sc)
    ideal = simulate(_ideal(sc))
    cfg = _config(sc)
    stop_radius = float(cfg.stop_radius)
    deviation = _deviation(traj.pose[:, :2], ideal.pose[:, :2])
    measured: dict[str, Any] = {
        "reached_goal": traj.reached_goal,
        "time_to_goal_s": traj.time_to_goal,
        "final_pose": _pose(traj.final_pose),
        "final_pose_odometry": _pose(traj.final_pose_odom),
        "final_odometry_error_m": traj.odometry_error,
        "final_heading_odometry_error_rad": float(
            math.remainder(traj.final_pose[2] - traj.final_pose_odom[2], 2.0 * math.pi)
        ),
        "final_distance_m": traj.final_distance,
        "ideal_time_to_goal_s": ideal.time_to_goal,
        "ideal_final_pose": _pose(ideal.final_pose),
        "largest_deviation_from_ideal_m": deviation,
        "path_length_m": traj.path_length,
    }
    extra = ""
    if len(sc.goal) > 2:
        err = float(abs(math.remainder(traj.final_pose[2] - sc.goal[2], 2.0 * math.pi)))
        measured["final_heading_error_rad"] = err
        extra = (
            f" Final heading {traj.final_pose[2]:.3f} rad against the goal's {sc.goal[2]:g} "
            f"(error {err:.3f} rad; the stop radius freezes the heading before the final turn "
            "can happen)."
        )
    table = [
        Row("reaches the goal", "", traj.reached_goal, True, "equals", source="the claim"),
        Row("largest distance from the ideal path", "m", deviation, PATH_DEVIATION_OK_M,
            "at_most", source="'follows the simulated path' (our bound)"),
    ]  # fmt: skip
    if "final_heading_error_rad" in measured:
        table.append(
            Row("final heading error", "rad", measured["final_heading_error_rad"],
                FINAL_HEADING_OK_RAD, "at_most", source="the goal heading (our bound: 10 deg)",
                note="the stop radius freezes the heading")
        )  # fmt: skip
    table += [
        Row("time to goal", "s", traj.time_to_goal,
            note=f"ideal kinematic run: {_fmt_time(ideal.time_to_goal)}"),
        Row("odometry error at the end", "m", traj.odometry_error),
        Row("final distance to the goal", "m", traj.final_distance),
    ]  # fmt: skip
    return FigureResult(
        caption=(
            "The hardware run simulated as the robot would have run it (dynamic model, 100 ms "
            "loop on 20-tick single-channel odometry, firmware wheel PI, 0.10 m/s cap, 0.04 m "
            "stop radius): true path, odometry path and the ideal kinematic path."
        ),
        files=save_figure_files(draw(traj, ideal, stop_radius=stop_radius), out, fig_id),
        scenarios=[name],
        parameters={
            "controller": _controller_name(sc),
            "k_s": float(cfg.k_s),
            "k_theta": float(cfg.k_theta),
            "v_max_m_s": float(cfg.v_max),
            "stop_radius_m": stop_radius,
            "control_period_s": sc.sim.control_period,
            "goal": list(sc.goal),
        },
        claim=claim,
        measured=measured,
        rows=table,
        errata=(
            [
                Erratum(
                    "departure",
                    "Sketch A.2 sets the running reference's y with cos where sin is meant, and "
                    "odometry with R = 2 cm, L = 10 cm (the robot's are 1.9 and 9.9 cm); ours "
                    "uses sin and the robot's values.",
                )
            ]
            if len(sc.goal) > 2
            else []
        ),
        explanation=(
            f"Reached within {sc.sim.goal_tolerance:g} m of the goal at "
            f"{_fmt_time(traj.time_to_goal)} (ideal kinematic run: "
            f"{_fmt_time(ideal.time_to_goal)}); the true path stays within "
            f"{deviation * 100:.1f} cm of the ideal one (the dynamic model's wheels lag the "
            "references by the motor's time constant of about 1 s and cannot reverse); "
            "odometry is "
            f"{traj.odometry_error * 100:.1f} cm off at the end (one tick is "
            f"{sc.robot.metres_per_tick * 100:.2f} cm of wheel travel, so each tick of "
            "difference between the wheels turns the heading estimate by "
            f"{sc.robot.metres_per_tick / sc.robot.wheel_separation:.3f} rad)." + extra
        ),
    )


@figure("fig4.20", "Cartesian run on the robot (simulated)", chapter=4)
def fig_4_20(out: Path) -> FigureResult:
    """The cartesian hardware run of section 4.3.4, simulated."""
    from ..plotting.control_figures import fig_4_20 as draw

    return _hardware_job(
        "fig4.20",
        "thesis/fig4.20",
        out,
        "On the robot, with k_s = 0.4 and k_theta = 0.5, the path from (0, 0) to (100, 100) cm "
        "followed the simulated one and reached the goal.",
        draw,
    )


@figure("fig4.28", "Posture run on the robot (simulated)", chapter=4)
def fig_4_28(out: Path) -> FigureResult:
    """The posture hardware run of section 4.4.4, simulated."""
    from ..plotting.control_figures import fig_4_28 as draw

    return _hardware_job(
        "fig4.28",
        "thesis/fig4.28",
        out,
        "On the robot the posture law took it from (0, 0, 0) to (100 cm, 100 cm, 0), following "
        "the simulated path (text: k_s = 0.4, k_theta = 0.5; sketch A.2: heading gain 1).",
        draw,
    )

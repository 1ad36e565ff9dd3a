"""Gather the Chapter 4 analysis into one JSON-serialisable dict and render it as text.

``analyze()`` is what ``diffdrive analyze [--json]`` prints. Its ``table_4_1`` key holds
Table 4.1 computed on the plant the thesis quotes (eq 4.1), one object per design with keys
``g``, ``z``, ``settling_time_s``, ``overshoot_pct``, ``thesis_settling_time_s`` and
``thesis_overshoot_pct`` (plus verdicts). ``table_4_1_our_plant`` is the same on eq 3.15
with Table 3.1 and the ``k_pwm`` that eq 4.1's numerator implies, and
``table_4_1_our_plant_dc_matched`` with the ``k_pwm`` that matches eq 4.1's DC gain.
Non-finite numbers are written as ``null``.
"""

from __future__ import annotations

import math
import textwrap
from typing import Any

import numpy as np

from ..motors import MotorParams
from . import controllability, heading, inner_loop, stability
from .robot import analyze_robot

__all__ = ["analyze", "analyze_scenario", "format_robot_text", "format_text"]

#: Gains used in the thesis's cartesian and posture simulations and hardware runs.
_THESIS_GAIN_PAIRS = (
    (0.1, 0.4),
    (0.3, 0.4),
    (0.5, 0.4),
    (0.7, 0.4),
    (0.1, 0.5),
    (0.3, 0.5),
    (0.5, 0.5),
    (0.7, 0.5),
    (0.4, 0.5),
    (0.2, 1.0),
)


def _clean(obj: Any) -> Any:
    """Turn numpy scalars/arrays into Python types and non-finite floats into ``None``."""
    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_clean(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _clean(obj.tolist())
    if isinstance(obj, np.bool_ | bool):
        return bool(obj)
    if isinstance(obj, np.integer | int):
        return int(obj)
    if isinstance(obj, np.floating | float):
        x = float(obj)
        return x if math.isfinite(x) else None
    return obj


def _eig_pairs(eig: np.ndarray) -> list[list[float]]:
    order = np.lexsort((eig.imag, eig.real))
    return [[float(e.real), float(e.imag)] for e in eig[order]]


def _stability_section() -> dict[str, Any]:
    rows = []
    for k_s, k_theta in _THESIS_GAIN_PAIRS:
        ce = stability.cartesian_eigenvalues(k_s, k_theta)
        pe = stability.posture_eigenvalues(k_s, k_theta)
        rows.append(
            {
                "k_s": k_s,
                "k_theta": k_theta,
                "cartesian_eigenvalues": _eig_pairs(ce),
                "posture_eigenvalues": _eig_pairs(pe),
                "cartesian_stable": bool(ce.real.max() < 0),
                "posture_stable": bool(pe.real.max() < 0),
                "posture_oscillatory": bool(np.abs(pe.imag).max() > 0),
                "condition_k_theta_gt_k_s_gt_0": bool(stability.analytic_condition(k_s, k_theta)),
            }
        )
    grid = np.round(np.linspace(0.0, 1.0, 11), 10)
    return {
        "gains": rows,
        "map_grid_k_s": grid,
        "map_grid_k_theta": grid,
        "cartesian_map": stability.stability_map(grid, grid, "cartesian"),
        "posture_map": stability.stability_map(grid, grid, "posture"),
        "note": (
            "Eqs 4.33 and 4.53 give the right region (k_theta > k_s > 0) but call the roots "
            "negative real; the posture quadratic s^2 + (k_theta - k_s) s + k_s k_theta has "
            "complex roots when (k_theta - k_s)^2 < 4 k_s k_theta, e.g. at the hardware gains "
            "k_s = 0.4, k_theta = 0.5."
        ),
    }


def _controllability_section() -> dict[str, Any]:
    rng = np.random.default_rng(0)
    states = np.column_stack(
        [rng.uniform(-2, 2, 64), rng.uniform(-2, 2, 64), rng.uniform(-np.pi, np.pi, 64)]
    )
    ranks = controllability.bracket_rank(states)
    dets = [float(np.linalg.det(controllability.bracket_matrix(s))) for s in states]
    a, b = controllability.linearise((0.0, 0.0, 0.0))
    return {
        "sampled_states": len(states),
        "bracket_rank_min": int(ranks.min()),
        "bracket_rank_max": int(ranks.max()),
        "bracket_det_range": [min(dets), max(dets)],
        "linearisation_A": a,
        "linearisation_B": b,
        "linearisation_ctrb_rank": controllability.linear_controllability_rank(),
    }


def analyze(params: MotorParams | None = None) -> dict[str, Any]:
    """Run the Chapter 4 analysis.

    Parameters
    ----------
    params : MotorParams, optional
        Motor for "our plant" (default: Table 3.1).

    Returns
    -------
    dict
        JSON-serialisable: ``plant_comparison``, ``table_4_1`` (eq 4.1 plant),
        ``table_4_1_our_plant``, ``table_4_1_our_plant_dc_matched``, ``heading_loop`` (loop of
        eqs 4.2-4.4, design 1), ``heading_loop_eq_4_9`` (the printed eq 4.9 plant),
        ``eq_4_9_check``, ``stability``, ``controllability``. Times in seconds, overshoots
        in percent, margins as factors and in dB, phase in degrees.
    """
    p = params or MotorParams()
    ks = inner_loop.implied_k_pwm(p)
    thesis = inner_loop.thesis_plant()
    p_theta = heading.heading_plant()
    p_printed = heading.printed_heading_plant()
    result = {
        "plant_comparison": inner_loop.plant_comparison(p),
        "table_4_1": inner_loop.table_4_1(thesis),
        "table_4_1_our_plant": inner_loop.table_4_1(inner_loop.our_plant(p, ks["from_numerator"])),
        "table_4_1_our_plant_dc_matched": inner_loop.table_4_1(
            inner_loop.our_plant(p, ks["from_dc_gain"])
        ),
        "heading_loop": [heading.heading_loop_metrics(p_theta, g) for g in heading.HEADING_GAINS],
        "heading_loop_eq_4_9": [
            heading.heading_loop_metrics(p_printed, g) for g in heading.HEADING_GAINS
        ],
        "eq_4_9_check": heading.check_eq_4_9(),
        "stability": _stability_section(),
        "controllability": _controllability_section(),
    }
    return dict(_clean(result))


def analyze_scenario(scenario: Any, overrides: list[str] | None = None) -> dict[str, Any]:
    """Analyse a scenario's own robot: motor plant, wheel loop and heading loop.

    Parameters
    ----------
    scenario : str or Scenario
        A scenario file or packaged name (loaded with ``overrides``), or a loaded
        :class:`~diffdrive.sim.scenario.Scenario`.
    overrides : list of str, optional
        ``KEY.PATH=VALUE`` overrides, as ``--set`` takes them (only with a name).

    Returns
    -------
    dict
        JSON-serialisable: ``scenario`` (its name), ``model`` (the robot's plant model),
        ``control_period_s`` and the sections of
        :func:`diffdrive.analysis.robot.analyze_robot` (``motor``, ``wheel_loop``,
        ``heading_loop``). Non-finite numbers are written as ``null``.

    Raises
    ------
    ScenarioError
        If the scenario cannot be loaded.
    ParameterError
        If ``scenario`` is neither a name nor a Scenario.
    """
    from ..params import ParameterError
    from ..sim.scenario import Scenario

    if isinstance(scenario, str):
        from ..scenarios import load_scenario

        sc = load_scenario(scenario, overrides or [])
    elif isinstance(scenario, Scenario):
        if overrides:
            raise ParameterError("overrides apply to a scenario name, not a loaded Scenario")
        sc = scenario
    else:
        raise ParameterError(
            f"scenario must be a name, a path or a Scenario, got {type(scenario).__name__}"
        )
    period = sc.sim.control_period
    result = {
        "scenario": sc.name,
        "model": sc.robot.model,
        "control_period_s": period,
        **analyze_robot(sc.robot, period),
    }
    return dict(_clean(result))


def format_robot_text(result: dict[str, Any]) -> str:
    """Render the result of :func:`analyze_scenario` as plain text (no trailing newline)."""
    m = result["motor"]
    w = result["wheel_loop"]
    num = " ".join(f"{x:.6g}" for x in m["numerator"])
    den = ", ".join(f"{x:.6g}" for x in m["denominator"])
    lines = [f"Robot of {result['scenario']} ({result['model']} model)", "Motor (eq 3.15)"]
    lines.append(f"  W(s) = {num} / poly[{den}]   [rad/s per V at the wheel]")
    poles = ", ".join(_complex(re, im) for re, im in m["poles_rad_s"])
    taus = ", ".join(f"{t * 1e3:.4g} ms" for t in m["time_constants_s"])
    lines.append(f"  poles {poles} rad/s; time constants {taus}")
    lines.append(
        f"  DC gain {m['dc_gain']:.4g} rad/s/V; top speed at {m['params']['supply_voltage']:g} V "
        f"{m['top_wheel_speed_rad_s']:.4g} rad/s = {m['top_speed_m_s']:.4g} m/s"
    )
    gains = ", ".join(f"{k} = {v:g}" for k, v in w["gains"].items())
    at = "" if w["sample_time_s"] is None else f", sampled every {w['sample_time_s']:g} s"
    lines.append("")
    lines.append(f"Wheel loop: {w['kind']} ({gains}{at})")
    lines.append(
        f"  closed-loop poles {', '.join(_complex(re, im) for re, im in w['closed_loop_poles'])}"
    )
    lines.append(
        f"  GM {_fmt(w['gain_margin'], '.3g')} ({_fmt(w['gain_margin_db'], '.1f')} dB), "
        f"PM {_fmt(w['phase_margin_deg'], '.1f')} deg at {_fmt(w['gain_crossover_rad_s'], '.3g')}"
        f" rad/s; step: Ts {_fmt(w['settling_time_s'], '.3f')} s, "
        f"OS {_fmt(w['overshoot_pct'], '.2f')} %"
    )
    lines.append("")
    lines += _heading_text("Heading loop, P = H/s (eqs 4.9-4.12)", result["heading_loop"])
    return "\n".join(line.rstrip() for line in lines)


def _complex(re: float, im: float) -> str:
    return f"{re:.4g}" if im == 0 else f"{re:.4g}{im:+.4g}j"


def _wrap(text: str) -> list[str]:
    return textwrap.wrap(text, width=96, initial_indent="  ", subsequent_indent="  ")


def _fmt(x: Any, spec: str) -> str:
    return "-" if x is None else format(x, spec)


def _table_text(title: str, rows: list[dict[str, Any]]) -> list[str]:
    lines = [title]
    lines.append(
        f"  {'g':>5} {'z':>5} | {'Ts [s]':>8} {'thesis':>7} {'verdict':<17} | "
        f"{'OS [%]':>7} {'thesis':>7} {'verdict':<17}"
    )
    for r in rows:
        lines.append(
            f"  {r['g']:>5g} {r['z']:>5g} | {_fmt(r['settling_time_s'], '8.3f')} "
            f"{_fmt(r['thesis_settling_time_s'], '7.3f')} {r['settling_verdict']:<17} | "
            f"{_fmt(r['overshoot_pct'], '7.2f')} {_fmt(r['thesis_overshoot_pct'], '7.2f')} "
            f"{r['overshoot_verdict']:<17}"
        )
    return lines


def _heading_text(title: str, rows: list[dict[str, Any]]) -> list[str]:
    lines = [title]
    lines.append(
        f"  {'g':>4} | {'GM':>9} {'GM [dB]':>8} {'w180':>8} | {'PM [deg]':>8} {'wc':>7} | "
        f"{'Ts [s]':>7} {'OS [%]':>7}"
    )
    for r in rows:
        lines.append(
            f"  {r['g']:>4g} | {_fmt(r['gain_margin'], '9.1f')} "
            f"{_fmt(r['gain_margin_db'], '8.1f')} "
            f"{_fmt(r['phase_crossover_rad_s'], '8.2f')} | {_fmt(r['phase_margin_deg'], '8.1f')} "
            f"{_fmt(r['gain_crossover_rad_s'], '7.3f')} | {_fmt(r['settling_time_s'], '7.3f')} "
            f"{_fmt(r['overshoot_pct'], '7.2f')}"
        )
    return lines


def format_text(result: dict[str, Any]) -> str:
    """Render the result of :func:`analyze` as plain-text tables.

    Parameters
    ----------
    result : dict
        As returned by :func:`analyze`.

    Returns
    -------
    str
        Human-readable report (no trailing newline).
    """
    pc = result["plant_comparison"]
    lines = ["Inner-loop plant (eq 3.15 with Table 3.1 vs eq 4.1)"]
    t, o = pc["thesis"], pc["ours"]
    lines.append(
        f"  thesis: {t['numerator']:g} / ((s + {-t['poles_rad_s'][0]:g})(s + "
        f"{-t['poles_rad_s'][1]:g}))   DC gain {t['dc_gain']:.4f}"
    )
    lines.append(
        f"  ours:   {o['numerator']:g} / ((s + {-o['poles_rad_s'][0]:.4f})(s + "
        f"{-o['poles_rad_s'][1]:.2f}))   DC gain {o['dc_gain']:.4f}   (k_pwm = {o['k_pwm']:g})"
    )
    ik = pc["implied_k_pwm"]
    fit = pc["exact_fit_keeping_k_J_B"]
    lines.append(
        f"  implied k_pwm: {ik['from_numerator']:.4g} (numerator), "
        f"{ik['from_dc_gain']:.4g} (DC gain)"
    )
    lines.append(
        f"  exact fit keeping k, J, B: L_a = {fit['inductance_h'] * 1e3:.4f} mH, "
        f"R_a = {fit['resistance_ohm']:.4f} ohm, k_pwm = {fit['k_pwm']:.4f}"
    )
    lines += _wrap(pc["explanation"])
    lines.append("")
    lines += _table_text(
        "Table 4.1 on the eq 4.1 plant (2 % settling time, overshoot)", result["table_4_1"]
    )
    lines.append("")
    lines += _table_text(
        f"Table 4.1 on our plant (k_pwm = {ik['from_numerator']:.4g})",
        result["table_4_1_our_plant"],
    )
    lines.append("")
    lines += _table_text(
        f"Table 4.1 on our plant, DC gain matched (k_pwm = {ik['from_dc_gain']:.4g})",
        result["table_4_1_our_plant_dc_matched"],
    )
    lines.append("")
    lines += _heading_text(
        "Heading loop, P = H/s with H from design 1 on the eq 4.1 plant (eqs 4.9-4.12)",
        result["heading_loop"],
    )
    lines.append("")
    lines += _heading_text("Heading loop on eq 4.9 as printed", result["heading_loop_eq_4_9"])
    lines.append("")
    lines.append("Eq 4.9 check")
    lines += _wrap(result["eq_4_9_check"]["conclusion"])
    lines.append("")
    st = result["stability"]
    lines.append("Linearised error dynamics (eqs 4.32, 4.52)")
    lines.append(f"  {'k_s':>4} {'k_th':>4} | {'cartesian eigenvalues':<26} | posture eigenvalues")
    for r in st["gains"]:
        ce = ", ".join(f"{re:+.3f}" for re, _ in r["cartesian_eigenvalues"])
        pe = ", ".join(
            f"{re:+.3f}" + (f"{im:+.3f}j" if im else "") for re, im in r["posture_eigenvalues"]
        )
        worst = max(re for re, _ in r["posture_eigenvalues"])
        flag = "stable" if worst < -1e-12 else ("marginal" if worst <= 1e-12 else "UNSTABLE")
        lines.append(f"  {r['k_s']:>4g} {r['k_theta']:>4g} | {ce:<26} | {pe}  ({flag})")
    lines += _wrap(st["note"])
    lines.append("")
    c = result["controllability"]
    lines.append("Controllability (eqs 4.15, 4.17)")
    lines.append(
        f"  rank [h1, h2, [h1, h2]] over {c['sampled_states']} sampled states: "
        f"{c['bracket_rank_min']}..{c['bracket_rank_max']} "
        f"(det {c['bracket_det_range'][0]:.6f}..{c['bracket_det_range'][1]:.6f})"
    )
    lines.append(
        f"  rank [B, AB, A^2 B] of the linearisation at rest: {c['linearisation_ctrb_rank']}"
    )
    return "\n".join(line.rstrip() for line in lines)

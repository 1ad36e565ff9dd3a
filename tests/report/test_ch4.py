"""The Chapter 4 report jobs: files written, results complete, verdicts computed."""

from __future__ import annotations

import json
import math

import pytest

from diffdrive.report import ch4
from diffdrive.report.jobs import JOB_MODULES, FigureResult, jobs

CH4_IDS = [
    "fig4.3",
    "fig4.4",
    "fig4.5",
    "fig4.6",
    "fig4.9",
    "fig4.10",
    "fig4.11",
    "fig4.12",
    "table4.1",
    "fig4.16",
    "fig4.17",
    "fig4.18",
    "fig4.19",
    "fig4.20",
    "fig4.24",
    "fig4.25",
    "fig4.26",
    "fig4.27",
    "fig4.28",
    "fig4.29",
]
SIMULATED = {f"fig4.{n}" for n in (16, 17, 18, 19, 20, 24, 25, 26, 27, 28, 29)}


@pytest.fixture(scope="module")
def results(tmp_path_factory):
    out = tmp_path_factory.mktemp("ch4")
    registry = jobs()
    return out, {i: registry[i].func(out) for i in CH4_IDS}


def test_every_chapter_4_job_is_registered():
    assert "diffdrive.report.ch4" in JOB_MODULES
    registry = jobs()
    assert set(CH4_IDS) <= set(registry)
    assert all(registry[i].chapter == 4 for i in CH4_IDS)


@pytest.mark.parametrize("fig_id", CH4_IDS)
def test_job_writes_png_and_svg_and_a_complete_result(results, fig_id):
    out, res = results
    r = res[fig_id]
    assert isinstance(r, FigureResult)
    assert r.id == fig_id
    assert r.files == [f"{fig_id}.png", f"{fig_id}.svg"]
    png = (out / r.files[0]).read_bytes()
    assert png.startswith(b"\x89PNG")
    assert len(png) > 5000
    assert b"<svg" in (out / r.files[1]).read_bytes()[:2000]
    assert r.title
    assert r.caption
    assert r.claim
    assert r.explanation
    assert r.parameters
    assert r.measured
    assert r.verdict in {"agrees", "differs", "partly"}
    json.dumps(r.to_dict(), allow_nan=False)  # JSON-ready, no NaN
    if fig_id in SIMULATED:
        assert r.scenarios
        assert all(s.startswith(("thesis/fig4.", "listing/A.")) for s in r.scenarios)


# Eqs 4.33 and 4.53: the linearised errors are stable exactly when k_theta > k_s > 0. The
# cartesian figures use k_theta = 0.5 (listing A.4), the posture figures k_theta = 0.4, each
# with k_s = 0.1, 0.3, 0.5, 0.7: inside the region 0.1 and 0.3, outside 0.5 and 0.7 (0.5 is on
# the boundary k_theta = k_s for the cartesian law: not strictly inside). Outside the region
# the cartesian heading error settles at the non-zero root e* of k_s sin(e) cos(e) = k_theta e,
# |e*| < pi / 2, so d' = -k_s d cos(e*) < 0 still drives the distance to zero: the robot
# spirals into the goal. The posture law's angles keep swinging about the approach line while
# d shrinks. So every run reaches the goal position, the errors die out only inside the region,
# and the thesis's claim "converges only where k_theta > k_s" holds for the angles, not the
# position: the verdict is "partly".
SWEEPS = {
    "fig4.16": 0.5,
    "fig4.17": 0.5,
    "fig4.18": 0.5,
    "fig4.19": 0.5,
    "fig4.24": 0.4,
    "fig4.27": 0.4,
}


@pytest.mark.parametrize(("fig_id", "k_theta"), SWEEPS.items())
def test_sweep_verdicts_follow_the_analysis(results, fig_id, k_theta):
    _, res = results
    runs = res[fig_id].measured["runs"]
    assert [r["k_s"] for r in runs] == [0.1, 0.3, 0.5, 0.7]
    assert res[fig_id].parameters["k_theta"] == k_theta
    assert [r["linear_stable"] for r in runs] == [True, True, False, False]
    assert [r["reached_goal"] for r in runs] == [True, True, True, True]
    assert [r["errors_converge"] for r in runs] == [True, True, False, False]
    assert res[fig_id].verdict == "partly"
    for r in runs:
        x, y, _ = r["final_pose"]
        assert math.hypot(1.0 - x, 1.0 - y) < 0.011


def _row(k_s, stable, reached, converge):
    return {
        "k_s": k_s,
        "k_theta": 0.4,
        "linear_stable": stable,
        "reached_goal": reached,
        "errors_converge": converge,
        "time_to_goal_s": 10.0 if reached else None,
        "predicted_fixed_heading_error_rad": 0.0 if stable else 0.3,
        "asymptotic": {"late_swing_rad": 0.0 if stable else 0.2},
    }


@pytest.mark.parametrize("system", ["cartesian", "posture"])
@pytest.mark.parametrize(
    ("reached", "converge", "expected"),
    [
        ((True, False), (True, False), "agrees"),  # exactly the stable gains reach the goal
        ((True, True), (True, False), "partly"),  # all reach it; only the stable ones settle
        ((True, True), (True, True), "differs"),  # nothing follows the region
        ((False, True), (False, True), "differs"),  # the region inverted
    ],
)
def test_sweep_verdict_rule_on_hand_made_runs(system, reached, converge, expected):
    # two gains, k_s = 0.1 inside the region and 0.7 outside
    rows = [_row(0.1, True, reached[0], converge[0]), _row(0.7, False, reached[1], converge[1])]
    verdict, explanation = ch4._sweep_verdict(rows, system)
    assert verdict == expected
    assert "inside the region: k_s = 0.1" in explanation


def test_cartesian_sweep_numbers(results):
    _, res = results
    runs = {r["k_s"]: r for r in res["fig4.16"].measured["runs"]}
    # inside the region the heading error has died out by 1 cm from the goal; outside it has
    # settled at the predicted non-zero value
    assert runs[0.1]["heading_error_at_1cm_rad"] < 0.05
    assert runs[0.7]["heading_error_at_1cm_rad"] == pytest.approx(
        runs[0.7]["predicted_fixed_heading_error_rad"], abs=0.05
    )
    assert runs[0.7]["predicted_fixed_heading_error_rad"] == pytest.approx(
        ch4.fixed_heading_error(0.7, 0.5)
    )
    assert not runs[0.7]["errors_converge"]
    assert runs[0.3]["errors_converge"]
    # the spiral: outside the region the heading error holds at e* = 0.69 rad while the
    # distance decays at k_s cos(e*): from 1.41 m to 1 cm the robot turns about
    # k_theta e* ln(141) / (k_s cos e*) = 0.5 * 0.69 * 4.95 / (0.7 * 0.77) = 3.2 rad; inside
    # it turns onto the goal once (pi/4 here) and then comes to rest
    assert runs[0.7]["heading_turned_rad"] > 3.0
    assert runs[0.1]["heading_turned_rad"] < 1.2


def _step_metrics(g: float, z: float) -> tuple[float, float]:
    # an independent closed loop: plant 3300 / ((s + 1.02)(s + 5000)) (eq 4.1), controller
    # g (s + z) / s * (100 / (s + 100))^2 (eq 4.2), H = G / (1 + G) (eq 4.4); the 2 % settling
    # time and the peak overshoot [%] of its unit step response
    import numpy as np
    from scipy import signal

    num = 3300.0 * g * 1e4 * np.array([1.0, z])
    den = np.polymul(
        np.polymul([1.0, 0.0], np.polymul([1.0, 1.02], [1.0, 5000.0])), [1.0, 200.0, 1e4]
    )
    t = np.linspace(0.0, 10.0, 400_001)
    _, y = signal.step((num, np.polyadd(den, num)), T=t)
    outside = np.nonzero(np.abs(y - 1.0) > 0.02)[0]
    return float(t[outside[-1] + 1]), float(max(0.0, 100.0 * (y.max() - 1.0)))


# thesis Table 4.1: (g, z, settling time [s], peak overshoot [%])
TABLE_4_1 = [(7.5, 1.0, 1.0, 0.0), (5.0, 5.0, 5.0 / 3.0, 10.0), (9.0, 5.5, 1.0, 5.0)]


def test_table_verdict_from_an_independent_step_response(results):
    from diffdrive.analysis.metrics import OVERSHOOT_ABS_TOL_PCT, RELATIVE_TOL, SETTLING_ABS_TOL_S

    _, res = results
    t = res["table4.1"]
    rows = t.measured["rows"]
    assert [(r["g"], r["z"]) for r in rows] == [(g, z) for g, z, _, _ in TABLE_4_1]
    agree = []
    for r, (g, z, ts_thesis, os_thesis) in zip(rows, TABLE_4_1, strict=True):
        ts, os_ = _step_metrics(g, z)
        assert r["settling_time_s"] == pytest.approx(ts, abs=1e-3)
        assert r["overshoot_pct"] == pytest.approx(os_, abs=0.05)
        assert (r["thesis_settling_time_s"], r["thesis_overshoot_pct"]) == (ts_thesis, os_thesis)
        ts_ok = abs(ts - ts_thesis) <= max(RELATIVE_TOL * ts_thesis, SETTLING_ABS_TOL_S)
        os_ok = abs(os_ - os_thesis) <= max(RELATIVE_TOL * os_thesis, OVERSHOOT_ABS_TOL_PCT)
        assert (r["settling_verdict"] == "agrees") == ts_ok
        assert (r["overshoot_verdict"] == "agrees") == os_ok
        agree += [ts_ok, os_ok]
    # design 1 settles in 0.75 s (not 1 s) without overshoot, design 2 settles in time but
    # overshoots 25 %, design 3 misses both: some cells agree, not all
    assert agree == [False, True, True, False, False, False]
    assert t.verdict == "partly"
    for s in t.measured["simulator"]:
        assert s["within_10_pct"]
        assert s["simulated_settling_time_s"] == pytest.approx(
            s["predicted_settling_time_s"], rel=0.1
        )


def test_hardware_runs_report_odometry_and_ideal_path(results):
    _, res = results
    for fig_id in ("fig4.20", "fig4.28"):
        m = res[fig_id].measured
        assert m["reached_goal"]
        x, y, _ = m["final_pose"]
        xo, yo, _ = m["final_pose_odometry"]
        assert m["final_odometry_error_m"] == pytest.approx(math.hypot(x - xo, y - yo))
        assert m["ideal_time_to_goal_s"] < m["time_to_goal_s"]  # the dynamic robot lags
        assert 0.0 < m["largest_deviation_from_ideal_m"] < 0.5
        ok = m["largest_deviation_from_ideal_m"] <= ch4.PATH_DEVIATION_OK_M
        if fig_id == "fig4.28":
            ok = ok and m["final_heading_error_rad"] <= ch4.FINAL_HEADING_OK_RAD
        assert res[fig_id].verdict == ("agrees" if ok else "partly")


def test_square_path_result(results):
    _, res = results
    m = res["fig4.29"].measured
    assert len(m["closest_approach_to_corners_m"]) == 4
    assert m["corners_within_lookahead"] == all(
        c <= 0.1 for c in m["closest_approach_to_corners_m"]
    )
    assert m["path_length_m"] < 4.0  # the look-ahead cuts the corners


def test_settling_time_helper():
    import numpy as np

    t = np.arange(5.0)
    assert ch4.settling_time(t, np.array([0.0, 0.5, 1.1, 1.0, 1.0]), 1.0, 0.2) == 2.0
    assert ch4.settling_time(t, np.array([0.0, 0.5, 1.0, 1.0, 2.0]), 1.0, 0.2) is None


def _is_number(v):
    return isinstance(v, int | float) and not isinstance(v, bool)


@pytest.mark.parametrize("fig_id", CH4_IDS)
def test_every_job_declares_rows_with_units_and_its_verdict_follows(results, fig_id):
    from diffdrive.report.jobs import figure_verdict

    r = results[1][fig_id]
    assert r.rows
    assert any(row.verdict != "info" for row in r.rows)  # every chapter 4 figure is judged
    for row in r.rows:
        if _is_number(row.ours):
            assert row.unit, f"{fig_id}: {row.quantity} has no unit"
    assert r.verdict == figure_verdict(r.rows)


def test_table_rows_carry_the_analysis_cell_verdicts(results):
    t = results[1]["table4.1"]
    design_rows = [row for row in t.rows if row.source == "Table 4.1"]
    cells = []
    for r in t.measured["rows"]:
        cells += [r["settling_verdict"], r["overshoot_verdict"]]
    assert [row.verdict for row in design_rows] == [
        "agrees" if c == "agrees" else "differs" for c in cells
    ]
    # the overshoots the closing note gives: 24.8 % and 24.0 % against 10 % and 5 %
    over = {row.case: row for row in design_rows if row.quantity == "overshoot"}
    assert over["g = 5, z = 5"].ours == pytest.approx(24.8, abs=0.1)
    assert over["g = 9, z = 5.5"].ours == pytest.approx(24.0, abs=0.1)
    assert any("overshoots" in e.text for e in t.errata)


def test_posture_roots_row_and_erratum(results):
    r = results[1]["fig4.24"]
    real = [row for row in r.rows if row.quantity == "roots of the eq 4.52 matrix real"]
    # (k_theta - k_s)^2 < 4 k_s k_theta at (0.1, 0.4) and (0.3, 0.4): 0.09 < 0.16, 0.01 < 0.48
    assert [row.ours for row in real] == [False, False]
    assert all(row.verdict == "differs" for row in real)
    assert any("Eq 4.53" in e.text for e in r.errata)
    assert not results[1]["fig4.25"].errata  # listed once per sweep


def test_eq_4_9_numerator_row(results):
    rows = {row.quantity: row for row in results[1]["fig4.9"].rows if row.case == "eq 4.9"}
    assert rows["numerator of H/s"].ours == pytest.approx(7.5 * 3300)
    assert rows["numerator of H/s"].thesis == 24570
    assert rows["numerator of H/s"].verdict == "differs"
    assert any("24570" in e.text and "24750" in e.text for e in results[1]["fig4.9"].errata)


@pytest.mark.parametrize(
    ("path_fig", "time_figs"),
    [
        ("fig4.16", ("fig4.17", "fig4.18", "fig4.19")),
        ("fig4.24", ("fig4.25", "fig4.26", "fig4.27")),
    ],
)
def test_time_figures_show_the_listing_runs_beside_ours(results, path_fig, time_figs):
    # the listing's runs are drawn in x(t), y(t), theta(t) too, with the same distances as the
    # path figure judges, given there for information (the path figure carries the verdict)
    from diffdrive.report.jobs import LISTING_SOURCE

    _, res = results
    judged = [r for r in res[path_fig].rows if r.source == LISTING_SOURCE]
    assert len(judged) == 4
    assert all(r.rule == "at_most" for r in judged)
    for fig_id in time_figs:
        shown = [r for r in res[fig_id].rows if r.source == LISTING_SOURCE]
        assert [r.ours for r in shown] == [r.ours for r in judged]
        assert all(r.rule == "info" for r in shown)
        assert any(name.startswith("listing/") for name in res[fig_id].scenarios)

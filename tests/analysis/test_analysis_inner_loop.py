"""Inner-loop plant and Table 4.1."""

import os
import re
from pathlib import Path

import control
import numpy as np
import pytest

from diffdrive.analysis import inner_loop as il
from diffdrive.motors import MotorParams, motor_transfer_function

THESIS_TEXT = Path(__file__).resolve().parents[3] / "shared" / "thesis" / "000_a61f0ec86cf22011.txt"


def test_motor_dc_gain_and_poles_match_eq_3_15():
    # Eq 3.15: W = k / (k^2 + (L s + R)(J s + B)).
    # DC gain k / (k^2 + R B) = 0.01 / (1e-4 + 0.01) = 0.990099...
    # Poles: roots of L J s^2 + (L B + R J) s + (R B + k^2)
    #      = 1e-5 s^2 + 0.01001 s + 0.0101  ->  s^2 + 1001 s + 1010.
    p = MotorParams()
    k, la, ra, b = p.k_t, p.inductance, p.resistance, p.damping
    w = motor_transfer_function(p)
    assert control.dcgain(w) == pytest.approx(k / (k**2 + ra * b), rel=1e-12)
    assert control.dcgain(w) == pytest.approx(0.01 / 0.0101, rel=1e-12)
    disc = np.sqrt(1001.0**2 - 4 * 1010.0)
    expected = sorted([(-1001.0 + disc) / 2, (-1001.0 - disc) / 2])
    assert sorted(np.real(w.poles())) == pytest.approx(expected, rel=1e-9)
    # slow pole ~ -(R B + k^2)/(R J) ~ -1.010, fast ~ -R/L = -1000
    assert expected[1] == pytest.approx(-1.0100, abs=1e-4)
    assert expected[0] == pytest.approx(-ra / la, rel=1e-4)


def test_thesis_plant_is_eq_4_1():
    p = il.thesis_plant()
    assert sorted(np.real(p.poles())) == pytest.approx([-5000.0, -1.02])
    assert control.dcgain(p) == pytest.approx(3300.0 / (1.02 * 5000.0))


def test_implied_k_pwm():
    ks = il.implied_k_pwm()
    # Numerator: k k_pwm / (L J) = 0.01 k_pwm / 1e-5 = 1000 k_pwm = 3300.
    assert ks["from_numerator"] == pytest.approx(3.3)
    # DC gain: k_pwm * 0.990099 = 3300/5100 -> k_pwm = 0.647059 / 0.990099.
    assert ks["from_dc_gain"] == pytest.approx((3300 / 5100) / (0.01 / 0.0101))
    assert control.dcgain(il.our_plant(k_pwm=ks["from_dc_gain"])) == pytest.approx(3300 / 5100)


def test_exact_fit_reproduces_eq_4_1():
    fit = il.fit_thesis_plant()
    params = MotorParams(inductance=fit["inductance_h"], resistance=fit["resistance_ohm"])
    ours = il.our_plant(params, k_pwm=fit["k_pwm"])
    thesis = il.thesis_plant()
    lead = ours.den[0][0][0]
    np.testing.assert_allclose(np.ravel(ours.den[0][0]) / lead, np.ravel(thesis.den[0][0]))
    np.testing.assert_allclose(np.ravel(ours.num[0][0]) / lead, [3300.0])
    # L_a = 1e-4 / 9.998 H, i.e. ten times below Table 3.1's 0.1 mH.
    assert fit["inductance_h"] == pytest.approx(1e-4 / 9.998)


def test_plant_comparison_is_data_and_explains():
    pc = il.plant_comparison()
    assert pc["ours"]["poles_rad_s"][1] == pytest.approx(-1000.0, rel=1e-3)
    assert pc["thesis"]["poles_rad_s"] == [-1.02, -5000.0]
    assert "R_a/L_a" in pc["explanation"]


def test_controller_is_eq_4_2():
    # K(s) = g (s + z)/s * 1e4/(s + 100)^2; check at s = j.
    g, z = 5.0, 5.0
    s = 1j
    expected = g * (s + z) / s * (100 / (s + 100)) ** 2
    assert complex(il.controller(g, z)(s)) == pytest.approx(expected)


@pytest.mark.parametrize("design", il.THESIS_TABLE_4_1)
def test_closed_loops_are_stable_with_unit_dc_gain(design):
    # The PI integrator forces zero steady-state error.
    for plant in (il.thesis_plant(), il.our_plant()):
        h = il.closed_loop(plant, design.g, design.z)
        assert np.max(np.real(h.poles())) < 0
        assert control.dcgain(h) == pytest.approx(1.0)
        # Control action settles at 1 / P(0).
        u = il.control_action(plant, design.g, design.z)
        assert control.dcgain(u) == pytest.approx(1.0 / control.dcgain(plant))


def test_table_4_1_keys_and_claims():
    rows = il.table_4_1(il.thesis_plant())
    assert [(r["g"], r["z"]) for r in rows] == [(7.5, 1.0), (5.0, 5.0), (9.0, 5.5)]
    required = {
        "g",
        "z",
        "settling_time_s",
        "overshoot_pct",
        "thesis_settling_time_s",
        "thesis_overshoot_pct",
    }
    for r in rows:
        assert required <= set(r)
    assert [r["thesis_settling_time_s"] for r in rows] == pytest.approx([1.0, 5 / 3, 1.0])
    assert [r["thesis_overshoot_pct"] for r in rows] == [0.0, 10.0, 5.0]
    # Design 1 on the eq 4.1 plant: the PI zero at -1 nearly cancels the pole at -1.02, leaving
    # roughly 0.66 g / s at low frequency: a first-order loop, no overshoot, settling near
    # ln(50) / (0.66 * 7.5) = 0.79 s.
    assert rows[0]["overshoot_pct"] < 0.1
    assert rows[0]["settling_time_s"] == pytest.approx(np.log(50) / (0.66 * 7.5), rel=0.1)
    # Designs 2 and 3 overshoot far more than the 10 % and 5 % claimed.
    assert rows[1]["overshoot_pct"] > 20.0
    assert rows[2]["overshoot_pct"] > 20.0
    assert rows[1]["overshoot_verdict"].startswith("differs")


def test_dc_matched_plant_reproduces_thesis_metrics():
    # The fast pole barely matters: with equal DC gains the metrics agree within 2 %.
    k = il.implied_k_pwm()["from_dc_gain"]
    ours = il.table_4_1(il.our_plant(k_pwm=k))
    thesis = il.table_4_1(il.thesis_plant())
    for a, b in zip(ours, thesis, strict=True):
        assert a["settling_time_s"] == pytest.approx(b["settling_time_s"], rel=0.02)
        assert a["overshoot_pct"] == pytest.approx(b["overshoot_pct"], rel=0.02, abs=0.01)


def test_claimed_values_match_thesis_text():
    # the thesis lies in shared/ beside the checkout (as CI lays it out); in CI its absence
    # is a failure, elsewhere (a clone on its own) the check cannot run
    if not THESIS_TEXT.exists():
        if os.environ.get("CI"):
            pytest.fail(f"the thesis text is missing: {THESIS_TEXT}")
        pytest.skip(f"the thesis text is not beside this checkout ({THESIS_TEXT})")
    text = THESIS_TEXT.read_text(encoding="utf-8")
    block = text[text.index("Table 4.1") :][:600]
    rows = re.findall(
        r"^\|\s*(\d)\s*\|\s*([\d.]+)\s*\|\s*([\d.]+)\s*\|\s*(.+?)\s*\|\s*([\d.]+)\s*\|",
        block,
        flags=re.MULTILINE,
    )
    assert len(rows) == 3

    def num(cell):
        m = re.fullmatch(r"\$\\frac\{(\d+)\}\{(\d+)\}\$", cell)
        return int(m.group(1)) / int(m.group(2)) if m else float(cell)

    for row, d in zip(rows, il.THESIS_TABLE_4_1, strict=True):
        assert (float(row[1]), float(row[2])) == (d.g, d.z)
        assert num(row[3]) == pytest.approx(d.settling_time_s)
        assert float(row[4]) == d.overshoot_pct

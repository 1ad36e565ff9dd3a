"""Heading loop (eqs 4.9-4.12)."""

import math

import numpy as np
import pytest

from diffdrive.analysis import heading as hd


def test_printed_plant_is_eq_4_9():
    p = hd.printed_heading_plant()
    assert sorted(np.real(p.poles())) == pytest.approx([-4995.0, -4.957, 0.0], abs=1e-9)
    # Times s, at s -> 0: 24570 / (4995 * 4.957).
    s = 1e-9
    assert abs(complex(p(s)) * s) == pytest.approx(24570 / (4995 * 4.957), rel=1e-6)


def test_heading_plant_has_integrator_and_sixth_order():
    p = hd.heading_plant()
    poles = np.sort(np.real(p.poles()))
    # H has 5 poles (plant 2, PI 1, filter 2); the integrator makes 6.
    assert len(poles) == 6
    assert np.min(np.abs(p.poles())) < 1e-9


def test_eq_4_9_reconstruction():
    chk = hd.check_eq_4_9()
    r = chk["reconstruction"]
    # g * 3300 = 24750 with g = 7.5; s^2 + 5000 s + 24750 has roots (-5000 +- sqrt(25e6 - 99e3))/2.
    assert r["numerator"] == 24750.0
    root = (-5000.0 + math.sqrt(5000.0**2 - 4 * 24750.0)) / 2
    assert r["poles_rad_s"][1] == pytest.approx(root)
    assert r["poles_rad_s"][1] == pytest.approx(-4.955, abs=1e-3)
    assert abs(r["numerator_rel_diff"]) < 0.01
    assert max(abs(x) for x in r["pole_rel_diff"]) < 1e-3
    assert chk["loop_with_filter"]["order"] == 6
    assert chk["loop_without_filter"]["order"] == 4


@pytest.mark.parametrize("g", hd.HEADING_GAINS)
def test_margins_satisfy_their_definitions(g):
    plant = hd.heading_plant()
    m = hd.heading_loop_metrics(plant, g)
    loop = g * plant
    # At the gain crossover |L| = 1 and PM = 180 + arg L.
    lw = complex(loop(1j * m["gain_crossover_rad_s"]))
    assert abs(lw) == pytest.approx(1.0, rel=1e-4)
    assert m["phase_margin_deg"] == pytest.approx(180.0 + math.degrees(np.angle(lw)), abs=0.05)
    # At the phase crossover arg L = -180 deg and GM = 1/|L|.
    lp = complex(loop(1j * m["phase_crossover_rad_s"]))
    assert lp.imag == pytest.approx(0.0, abs=1e-6 * abs(lp))
    assert lp.real < 0
    assert m["gain_margin"] == pytest.approx(1.0 / abs(lp), rel=1e-4)
    assert m["gain_margin_db"] == pytest.approx(20 * math.log10(m["gain_margin"]))


def test_gain_margin_scales_inversely_with_gain():
    plant = hd.heading_plant()
    gm = [hd.heading_loop_metrics(plant, g)["gain_margin"] for g in hd.HEADING_GAINS]
    assert gm[0] / gm[1] == pytest.approx(2.0, rel=1e-4)
    assert gm[1] / gm[2] == pytest.approx(2.0, rel=1e-4)


def test_heading_loop_trends_with_gain():
    # Well below the inner loop's bandwidth H ~ 1, so G_theta ~ g/s: crossover near g. Raising
    # g speeds the loop up and eats phase margin.
    ms = [hd.heading_loop_metrics(hd.heading_plant(), g) for g in hd.HEADING_GAINS]
    for g, m in zip(hd.HEADING_GAINS, ms, strict=True):
        assert m["gain_crossover_rad_s"] == pytest.approx(g, rel=0.06)
    ts = [m["settling_time_s"] for m in ms]
    pm = [m["phase_margin_deg"] for m in ms]
    assert ts[0] > ts[1] > ts[2]
    assert pm[0] > pm[1] > pm[2]
    assert ms[0]["overshoot_pct"] < 0.01

import json
import math

import numpy as np
import pytest

from diffdrive.report.jobs import JOB_MODULES, jobs

CH5 = ("fig5.4", "fig5.6", "fig5.7", "fig5.9", "compare")


def test_ch5_jobs_are_registered():
    assert "diffdrive.report.ch5" in JOB_MODULES
    registered = jobs()
    for fig in CH5:
        assert registered[fig].chapter == 5


@pytest.mark.parametrize("fig", CH5)
def test_ch5_job_writes_its_figure_and_a_computed_verdict(fig, tmp_path):
    result = jobs()[fig].func(tmp_path)
    assert result.id == fig
    assert result.files[0] == f"{fig}.png"
    for name in result.files:
        assert (tmp_path / name).stat().st_size > 0
    assert result.claim
    assert result.explanation
    json.dumps(result.to_dict())  # results.json must take it
    expected = {
        "fig5.4": "agrees",  # works past the wall, oscillates, trapped by the U
        "fig5.6": "partly",  # the formula, but sigma rises: the 'decay' is 1 - sigma's
        "fig5.7": "agrees",  # fewer reversals than switching, fails in the U-trap
        "fig5.9": "agrees",  # reaches the goal in the Fig 5.9 world and the U-trap
        "compare": "new",
    }[fig]
    assert result.verdict == expected


def test_fig5_4_numbers_support_its_verdict(tmp_path):
    m = jobs()["fig5.4"].func(tmp_path).measured
    assert m["wall_with_band"]["reached_goal"]
    assert m["wall_without_band"]["mode_switches"] > m["wall_with_band"]["mode_switches"]
    assert (
        m["wall_without_band"]["heading_reversals"]
        > m["wall_blending_for_reference"]["heading_reversals"]
    )
    assert not m["u_trap_switching"]["reached_goal"]


def test_fig5_6_sigma_values(tmp_path):
    m = jobs()["fig5.6"].func(tmp_path).measured
    assert m["sigma_at_0cm"] == 0.0
    assert m["sigma_at_2cm"] == pytest.approx(1 - 0.36788, abs=1e-4)
    assert m["increasing"]


@pytest.mark.parametrize("fig", CH5)
def test_ch5_rows_have_units_and_give_the_verdict(fig, tmp_path):
    from diffdrive.report.jobs import figure_verdict

    result = jobs()[fig].func(tmp_path)
    assert result.rows
    for row in result.rows:
        if isinstance(row.ours, int | float) and not isinstance(row.ours, bool):
            assert row.unit, f"{fig}: {row.quantity} has no unit"
    assert result.verdict == figure_verdict(result.rows)
    if fig == "fig5.6":
        decays = next(r for r in result.rows if r.quantity == "sigma as d_o grows")
        assert (decays.ours, decays.thesis, decays.verdict) == ("rises", "decays", "differs")


def test_path_distance_of_parallel_and_crossing_paths():
    from diffdrive.report.ch5 import path_distance

    line = [[0.0, 0.0], [1.0, 0.0]]
    assert path_distance(line, [[0.0, 0.2], [1.0, 0.2]]) == pytest.approx(0.2)
    # a detour 0.3 m up and back: its tip is 0.3 m from the line, the line no farther than
    # that from it; the timing (number of points) does not matter
    detour = [[0.0, 0.0], [0.5, 0.3], [1.0, 0.0]]
    assert path_distance(detour, line) == pytest.approx(0.3)
    dense = [[x, 0.0] for x in np.linspace(0.0, 1.0, 101)]
    assert path_distance(dense, detour) == pytest.approx(0.3)


def test_path_distance_of_a_robot_at_rest_and_of_long_paths():
    from diffdrive.report.ch5 import path_distance

    # a robot that stops repeats its last point: the repeats change nothing
    line = [[0.0, 0.0], [1.0, 0.0]]
    resting = [[0.0, 0.1], [1.0, 0.1], [1.0, 0.1], [1.0, 0.1]]
    assert path_distance(resting, line) == pytest.approx(0.1)
    # a path that never moves is a point: (0.3, 0.4) is 0.5 m from the line's start (0, 0)
    # and from everything of the line at most hypot(0.7, 0.4) = 0.806 m away (its end)
    still = [[0.3, 0.4]] * 5
    assert path_distance(still, line) == pytest.approx(math.hypot(0.7, 0.4))
    # a spiral of 20,000 points against a copy shifted by (3 mm, 4 mm): every point of
    # either is at most 5 mm from the other (the shift), and the spiral's far end is exactly
    # that far from the copy's (their ends are each other's nearest points there)
    t = np.linspace(0.0, 20.0, 20_000)
    spiral = np.c_[np.cos(t) * t / 10, np.sin(t) * t / 10]
    gap = path_distance(spiral, spiral + np.array([0.003, 0.004]))
    assert 0.0 < gap <= 0.005 + 1e-12


def test_route_rule_agrees_on_the_listings_route_and_differs_on_the_other():
    from diffdrive.report.ch5 import route_rows

    # the listing's route into the pocket (x 0.3-0.5 m, y 0.3-0.7 m) and out, and one under it
    listing = [[0.0, 0.0], [0.25, 0.35], [0.4, 0.45], [0.25, 0.65], [0.6, 0.8], [1.0, 1.0]]
    near = [[p[0] + 0.03, p[1]] for p in listing]  # 3 cm off: the same route
    under = [[0.0, 0.0], [0.6, 0.2], [0.6, 0.8], [1.0, 1.0]]  # round the outside
    same = route_rows(near, listing, "near")
    other = route_rows(under, listing, "under")
    assert [r.verdict for r in same] == ["agrees", "agrees"]
    assert [r.verdict for r in other] == ["differs", "differs"]


def test_fig5_9_takes_the_thesis_route_and_the_ccw_variant_does_not(tmp_path):
    result = jobs()["fig5.9"].func(tmp_path)
    route = result.measured["route"]
    assert route["enters_pocket"]
    assert not route["ccw_enters_pocket"]
    assert route["largest_distance_from_listing_m"] <= 0.10
    assert route["ccw_largest_distance_from_listing_m"] > 0.3  # about 50 cm: the other side


def test_fig5_6_rows_come_out_differs_for_a_wrong_sigma(tmp_path, monkeypatch):
    import diffdrive.behaviours as behaviours

    # a sigma that decays (the text's reading) instead of eq 5.8's 1 - exp(-gamma d): every
    # value row must then differ from eq 5.8, and the 'decays' row agree
    monkeypatch.setattr(behaviours, "blending_sigma", lambda d, g: np.exp(-g * np.asarray(d)))
    result = jobs()["fig5.6"].func(tmp_path)
    values = [r for r in result.rows if r.quantity.startswith("sigma at ")]
    assert len(values) == 4
    assert all(r.verdict == "differs" for r in values)
    decays = next(r for r in result.rows if r.quantity == "sigma as d_o grows")
    assert decays.verdict == "agrees"
    assert result.verdict != "agrees"


def test_path_distance_equals_a_brute_force_over_every_pair():
    from diffdrive.report.ch5 import path_distance

    def to_line(points, line):  # every point against every piece
        a, b = line[:-1], line[1:]
        ab = b - a
        t = np.clip(((points[:, None] - a) * ab).sum(axis=2) / (ab * ab).sum(axis=1), 0, 1)
        return np.hypot(*(a + t[..., None] * ab - points[:, None]).transpose(2, 0, 1)).min(1)

    rng = np.random.default_rng(7)
    for _ in range(5):
        p = np.cumsum(rng.normal(0.0, 0.05, (300, 2)), axis=0)
        q = np.cumsum(rng.normal(0.0, 0.05, (200, 2)), axis=0)
        brute = max(to_line(p, q).max(), to_line(q, p).max())
        assert path_distance(p, q) == pytest.approx(brute, rel=1e-12, abs=1e-15)

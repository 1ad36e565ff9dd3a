import json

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

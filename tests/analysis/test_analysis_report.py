"""analyze() and format_text()."""

import json
import subprocess
import sys

import pytest

from diffdrive.analysis.report import analyze, format_text


@pytest.fixture(scope="module")
def result():
    return analyze()


def test_json_serialisable(result):
    text = json.dumps(result, allow_nan=False)
    assert json.loads(text) == result


def test_table_4_1_schema(result):
    keys = {
        "g",
        "z",
        "settling_time_s",
        "overshoot_pct",
        "thesis_settling_time_s",
        "thesis_overshoot_pct",
    }
    for name in ("table_4_1", "table_4_1_our_plant", "table_4_1_our_plant_dc_matched"):
        rows = result[name]
        assert len(rows) == 3
        for r in rows:
            assert keys <= set(r)
            assert isinstance(r["settling_time_s"], float)
    # The thesis-plant table and ours differ (five times the loop gain on ours).
    assert result["table_4_1_our_plant"][0]["settling_time_s"] < (
        0.5 * result["table_4_1"][0]["settling_time_s"]
    )


def test_sections_present(result):
    assert len(result["heading_loop"]) == 3
    assert [r["g"] for r in result["heading_loop"]] == [0.5, 1.0, 2.0]
    assert result["controllability"]["bracket_rank_min"] == 3
    assert result["controllability"]["linearisation_ctrb_rank"] == 2
    assert result["eq_4_9_check"]["reconstruction"]["numerator"] == 24750.0
    st = result["stability"]
    hw = next(r for r in st["gains"] if (r["k_s"], r["k_theta"]) == (0.4, 0.5))
    assert hw["posture_stable"]
    assert hw["posture_oscillatory"]


def test_format_text(result):
    text = format_text(result)
    assert "Table 4.1" in text
    assert "differs" in text
    for r in result["table_4_1"]:
        assert f"{r['settling_time_s']:8.3f}" in text
    assert "24750" in text
    assert all(len(line) <= 120 for line in text.splitlines())


def test_import_does_not_load_pyplot():
    code = (
        "import sys, diffdrive, diffdrive.analysis.report, diffdrive.plotting.analysis_figures;"
        "print('matplotlib' in sys.modules, 'control' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]

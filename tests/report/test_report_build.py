import json
from pathlib import Path

import pytest

from diffdrive.report import jobs as jobs_module
from diffdrive.report.build import ReproduceError, json_safe, reproduce
from diffdrive.report.html import render_index
from diffdrive.report.jobs import FigureResult, figure


@pytest.fixture
def fake_jobs(monkeypatch):
    """Replace the registry with two small jobs, one of which fails."""
    registry: dict = {}
    monkeypatch.setattr(jobs_module, "_JOBS", registry)
    monkeypatch.setattr(jobs_module, "JOB_MODULES", ())

    @figure("fig9.1", "A good figure", chapter=9)
    def good(out: Path) -> FigureResult:
        from diffdrive.plotting.trajectory import new_figure

        fig = new_figure(2, 2)
        fig.add_subplot().plot([0, 1], [0, 1])
        files = jobs_module.save_figure_files(fig, out, "fig9.1")
        return FigureResult(
            id="fig9.1",
            title="A good figure",
            files=files,
            claim="a line",
            measured={"slope": 1.0, "nan": float("nan")},
            verdict="agrees",
        )

    @figure("fig9.2", "A broken figure", chapter=9)
    def bad(out: Path) -> FigureResult:
        raise RuntimeError("the wall moved")

    return registry


def test_a_failing_job_does_not_stop_the_others(fake_jobs, tmp_path):
    result = reproduce(tmp_path, n_jobs=1)
    assert result.errors == ["fig9.2"]
    assert (tmp_path / "fig9.1.png").stat().st_size > 0
    assert (tmp_path / "fig9.1.svg").exists()
    data = json.loads((tmp_path / "results.json").read_text())
    assert list(data) == ["fig9.1", "fig9.2"]
    assert data["fig9.1"]["verdict"] == "agrees"
    # strict JSON: no NaN literals, null with the reason
    assert data["fig9.1"]["measured"]["nan"] is None
    assert data["fig9.1"]["null_reasons"]["measured.nan"] == "not a finite number (nan)"
    assert data["fig9.2"]["verdict"] == "error"
    assert "the wall moved" in data["fig9.2"]["explanation"]
    page = (tmp_path / "index.html").read_text()
    assert 'id="fig9.1"' in page
    assert 'id="fig9.2"' in page
    assert '<img src="fig9.1.png"' in page
    assert "the wall moved" in page


def test_only_runs_the_named_figures_and_keeps_the_rest(fake_jobs, tmp_path):
    reproduce(tmp_path)
    reproduce(tmp_path, only=["fig9.1"])
    data = json.loads((tmp_path / "results.json").read_text())
    assert set(data) == {"fig9.1", "fig9.2"}  # the earlier fig9.2 entry is kept
    with pytest.raises(ReproduceError, match=r"did you mean 'fig9\.1'"):
        reproduce(tmp_path, only=["fig9.11"])
    with pytest.raises(ReproduceError, match="jobs"):
        reproduce(tmp_path, n_jobs=0)


def test_html_escapes_text():
    page = render_index(
        {"fig1.1": {"id": "fig1.1", "title": "<script>x</script>", "verdict": "new", "files": []}}
    )
    assert "<script>x</script>" not in page
    assert "&lt;script&gt;" in page
    assert "http" not in page.replace("https://", "").split("<body>")[0]  # no remote assets


def test_json_safe():
    import numpy as np

    reasons: dict = {}
    assert json_safe(
        {"a": np.float64(1.5), "b": [float("inf"), np.int64(2)], "c": np.arange(2)}, reasons
    ) == {"a": 1.5, "b": [None, 2], "c": [0, 1]}
    assert reasons == {"b[0]": "not a finite number (inf)"}

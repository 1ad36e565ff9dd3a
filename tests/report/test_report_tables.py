"""The rows, their rules, the figure verdict and the tables drawn from them (page and terminal)."""

from __future__ import annotations

import html
import io
import re
from pathlib import Path

import pytest

from diffdrive.report import jobs as jobs_module
from diffdrive.report.console import print_results
from diffdrive.report.html import render_index
from diffdrive.report.jobs import (
    LISTING_SOURCE,
    Erratum,
    FigureResult,
    Row,
    figure,
    figure_verdict,
    listing_row,
)
from diffdrive.report.tables import format_number, row_cells


# ---- each row rule: a case that holds and a case that makes it fail ---------------------------
def test_within_relative_tolerance():
    # 10 % of 1.67 is 0.167: 1.81 is inside, 1.90 is not
    assert Row("t", "s", 1.81, 1.67, tol_rel=0.1).verdict == "agrees"
    assert Row("t", "s", 1.90, 1.67, tol_rel=0.1).verdict == "differs"


def test_within_absolute_floor_for_a_zero_claim():
    # a 0 % claim has no relative scale: the 0.5 point floor decides
    assert Row("os", "%", 0.4, 0.0, tol_abs=0.5, tol_rel=0.1).verdict == "agrees"
    assert Row("os", "%", 0.6, 0.0, tol_abs=0.5, tol_rel=0.1).verdict == "differs"


def test_within_with_no_tolerance_is_exact():
    assert Row("n", "1", 24750.0, 24750.0).verdict == "agrees"
    assert Row("n", "1", 24750.0, 24570.0).verdict == "differs"


def test_at_most_is_an_upper_bound():
    assert Row("d", "m", 0.099, 0.10, "at_most").verdict == "agrees"
    assert Row("d", "m", 0.10, 0.10, "at_most").verdict == "agrees"  # the bound itself
    assert Row("d", "m", 0.117, 0.10, "at_most").verdict == "differs"
    assert Row("d", "m", 0.105, 0.10, "at_most", tol_abs=0.01).verdict == "agrees"


def test_at_least_is_a_lower_bound():
    assert Row("pm", "deg", 84.2, 0.0, "at_least").verdict == "agrees"
    assert Row("pm", "deg", -3.0, 0.0, "at_least").verdict == "differs"


def test_equals_for_outcomes():
    assert Row("reached", "", True, True, "equals").verdict == "agrees"
    assert Row("reached", "", True, False, "equals").verdict == "differs"
    assert Row("sigma", "", "rises", "decays", "equals").verdict == "differs"


def test_info_rows_are_not_judged():
    row = Row("path length", "m", 3.9)
    assert row.rule == "info"
    assert row.verdict == "info"
    # a rule without a thesis value has nothing to judge against
    assert Row("t", "s", 2.0, None, "within", tol_rel=0.1).verdict == "info"


def test_missing_or_non_finite_values_never_agree():
    assert Row("settling", "s", None, 1.0, tol_rel=1.0).verdict == "differs"
    assert Row("settling", "s", float("nan"), 1.0, tol_rel=1.0).verdict == "differs"
    assert Row("margin", "dB", float("inf"), 10.0, "at_most").verdict == "differs"


def test_unknown_rule_is_refused():
    with pytest.raises(ValueError, match="unknown rule"):
        Row("x", "s", 1.0, 1.0, "roughly")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="erratum kind"):
        Erratum("typo", "x")  # type: ignore[arg-type]


def test_difference_is_ours_minus_thesis():
    row = Row("overshoot", "%", 24.8, 10.0, tol_rel=0.1)
    assert row.difference == pytest.approx(14.8)
    cells = row_cells(jobs_module.asdict(row))
    assert cells.difference == "+14.8 (+148 %)"
    assert cells.thesis == "10"
    assert cells.ours == "24.8"
    assert cells.verdict == "differs"
    bound = row_cells(jobs_module.asdict(Row("d", "m", 0.05, 0.1, "at_most")))
    assert bound.thesis == "≤ 0.1"
    assert bound.difference == "-0.05 (-50 %)"


def test_listing_hook_row():
    row = listing_row("k_s = 0.5", 0.004, 0.01)
    assert row.source == LISTING_SOURCE
    assert row.unit == "m"
    assert row.verdict == "agrees"
    assert listing_row("k_s = 0.7", 0.3, 0.01).verdict == "differs"


# ---- the figure verdict -----------------------------------------------------------------------
def _r(verdict: str) -> dict:
    return {"verdict": verdict}


def test_figure_verdict_rule():
    assert figure_verdict([_r("agrees"), _r("agrees"), _r("info")]) == "agrees"
    assert figure_verdict([_r("differs"), _r("info")]) == "differs"
    assert figure_verdict([_r("agrees"), _r("differs")]) == "partly"
    assert figure_verdict([_r("info")]) == "new"
    assert figure_verdict([]) == "new"


def test_the_registry_takes_the_verdict_from_the_rows(monkeypatch, tmp_path):
    monkeypatch.setattr(jobs_module, "_JOBS", {})

    @figure("fig9.9", "rows decide", chapter=9)
    def job(out: Path) -> FigureResult:
        # the job claims agreement, its rows say otherwise: the rows win
        return FigureResult(verdict="agrees", rows=[Row("x", "s", 2.0, 1.0, tol_rel=0.1)])

    result = job(tmp_path)
    assert result.verdict == "differs"
    assert result.chapter == 9


# ---- number formatting (3-4 significant figures) ---------------------------------------------
@pytest.mark.parametrize(
    ("value", "text"),
    [
        (38.880464358458845, "38.88"),
        (0.75070000001, "0.7507"),
        (24750.0, "24750"),
        (-1000.0, "-1000"),
        (1.0, "1"),
        (0.0, "0"),
        (1.04e-4, "1.040 × 10⁻⁴"),
        (9.99996e-5, "1.000 × 10⁻⁴"),
        (123456789.0, "1.235 × 10⁸"),
        (float("inf"), "∞"),
    ],
)
def test_format_number(value, text):
    assert format_number(value) == text


# ---- the page ---------------------------------------------------------------------------------
def _results() -> dict:
    good = FigureResult(
        id="fig4.5",
        title="A figure",
        chapter=4,
        files=["fig4.5.png"],
        claim="it settles",
        parameters={"designs": [[7.5, 1.0], [5.0, 5.0]], "nested": {"a": 1, "b": [1, 2]}},
        measured={"designs": [{"g": 7.5, "settling_time_s": 0.7507}]},
        rows=[
            Row("settling time", "s", 0.750712345, 1.0, tol_rel=0.1, case="g = 7.5, z = 1"),
            Row("overshoot", "%", 0.0, 0.0, tol_abs=0.5, case="g = 7.5, z = 1"),
            Row("reached", "", True, True, "equals"),
        ],
        errata=[Erratum("thesis", "Table 4.1's settling time is 0.75 s, not 1 s.")],
        explanation="because",
    )
    new = FigureResult(
        id="compare", title="beyond", chapter=5, rows=[Row("reached", "count", 3)], verdict="new"
    )
    good.verdict = figure_verdict(good.rows)
    return {"fig4.5": good.to_dict(), "compare": new.to_dict()}


def _text(page: str) -> str:
    body = page.split("<body>", 1)[1]
    return html.unescape(re.sub(r"<[^>]+>", " ", body))


def test_no_raw_json_in_the_page():
    text = _text(render_index(_results()))
    assert '{"' not in text
    assert not re.search(r'"\w+"\s*:', text)
    assert "0.750712345" not in text  # rounded to 4 significant figures
    assert "0.7507" in text


def test_page_has_summary_errata_and_chapter_contents():
    page = render_index(_results())
    summary = page.index('id="summary"')
    assert summary < page.index('id="chapter4"') < page.index('id="chapter5"')
    assert "Where the thesis is wrong" in page
    # the erratum links to its figure
    assert re.search(r"Table 4\.1&#x27;s settling time.*?<a href=\"#fig4\.5\">", page)
    assert '<nav class="toc"' in page
    assert 'href="results.json"' in page
    assert "@media print" in page
    counts = re.search(r'<ul class="counts">(.*?)</ul>', page).group(1)
    assert "partly</span> 1" in counts  # 0.75 s against 1 s is outside 10 %
    assert "new</span> 1" in counts


def test_every_figure_table_has_units_and_row_verdicts():
    page = render_index(_results())
    for fig in ("fig4.5", "compare"):
        table = re.search(rf'<table class="rows" id="{re.escape(fig)}-rows">(.*?)</table>', page)
        assert table, fig
        assert '<th scope="col">unit</th>' in table.group(1)
        assert '<th scope="col">verdict</th>' in table.group(1)
    rows = re.search(r'id="fig4.5-rows">(.*?)</table>', page).group(1)
    assert "<td>s</td>" in rows
    assert "<td>%</td>" in rows
    assert rows.count('class="verdict agrees"') == 2
    assert rows.count('class="verdict differs"') == 1


# ---- the terminal -----------------------------------------------------------------------------
def test_terminal_tables_wrap_instead_of_cutting():
    from rich.console import Console

    buf = io.StringIO()
    long = "a quantity with a rather long name that cannot fit in a narrow column at all"
    results = _results()
    results["fig4.5"]["rows"].append(
        jobs_module.asdict(Row(long, "rad/s", 12.3456, 12.0, tol_rel=0.1))
    )
    print_results(Console(file=buf, width=80, color_system=None), results, seconds=1.0)
    out = buf.getvalue()
    assert "…" not in out
    assert max(len(line) for line in out.splitlines()) <= 80
    words = re.sub(r"[│┃|\s]+", " ", out)
    for word in long.split():
        assert word in words
    assert "12.35" in out
    assert "Table 4.1's settling time" in re.sub(r"\s*│\s*", " ", out)
    assert "agrees" in out

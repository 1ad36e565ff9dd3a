"""The reproduction report as one self-contained HTML page (relative links, no network).

The page opens with the summary (figures per verdict, the rule that gives a figure its
verdict, and the errata: where the thesis is wrong and where we depart from it, each linked
to its figure), then one section per chapter with its own table of contents, then each
figure with its image, its claim, its table of rows (quantity, unit, thesis, ours,
difference, verdict) and the reasons. The raw numbers stay in ``results.json``, linked.
Headings run h1 > h2 (summary, chapters) > h3 (figures) without a skipped level, and a
print stylesheet drops the navigation and keeps tables and figures whole.
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from typing import Any

from .. import __version__
from .jobs import ERRATUM_KINDS, ROW_RULES, VERDICT_RULE
from .tables import (
    CHAPTER_TITLES,
    COLUMNS,
    chapter_of,
    errata,
    format_value,
    row_cells,
    verdict_counts,
)

__all__ = ["CSS", "render_index"]

#: The page's stylesheet. Every text colour on its background has a contrast ratio of at
#: least 4.5:1 (WCAG AA; checked in the browser test).
CSS = """
body { font: 15px/1.5 system-ui, sans-serif; margin: 0 auto; max-width: 1100px; padding: 1em 2em;
       color: #1d2327; background: #ffffff; }
h1 { margin-bottom: 0.2em; }
a { color: #0b57a4; }
.meta, .small { color: #4d5358; }
.small { font-size: 12px; display: block; }
section.chapter { margin-top: 2.5em; }
section.figure { border-top: 2px solid #ccc; margin-top: 2em; padding-top: 0.5em; }
section.figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
.verdict { font-weight: 600; padding: 1px 8px; border-radius: 4px; color: #ffffff;
           white-space: nowrap; }
.agrees { background: #2e7d32; } .differs { background: #c62828; }
.partly { background: #a34400; } .new { background: #1565c0; } .error { background: #6a1b9a; }
a.anchor { font-weight: 400; text-decoration: none; margin-left: 0.3em; }
table { border-collapse: collapse; margin: 0.4em 0 0.8em; }
td, th { border-bottom: 1px solid #ddd; padding: 3px 10px; text-align: left;
         vertical-align: top; }
table.rows td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
table.rows tr.case th { background: #eef1f4; color: #1d2327; font-weight: 600; }
caption { text-align: left; font-weight: 600; padding-bottom: 0.2em; }
ol.toc, ul.errata { padding-left: 1.4em; }
ol.toc li, ul.errata li { margin: 0.15em 0; }
.interrupted { background: #616161; }
pre { background: #f6f6f6; padding: 0.6em; white-space: pre-wrap; word-break: break-word;
      font-size: 13px; }
dt { font-weight: 600; } dd { margin: 0 0 0.6em 1.2em; }
@media print {
  body { max-width: none; padding: 0; font-size: 11pt; }
  nav.toc, .noprint { display: none; }
  a { color: inherit; text-decoration: none; }
  section.figure { break-inside: avoid-page; border-top: 1px solid #999; }
  section.chapter { break-before: page; }
  table, tr, img { break-inside: avoid; }
  img { max-height: 16cm; }
  .verdict { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
}
"""


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _badge(verdict: str) -> str:
    return f'<span class="verdict {_e(verdict)}">{_e(verdict)}</span>'


def _param(v: Any) -> str:
    """A parameter's value as plain text (no JSON: lists as tuples, mappings as k = v)."""
    if isinstance(v, Mapping):
        return ", ".join(f"{k} = {_param(x)}" for k, x in v.items())
    if isinstance(v, list | tuple):
        inner = ", ".join(_param(x) for x in v)
        return f"({inner})" if all(isinstance(x, int | float) for x in v) else inner
    return format_value(v)


def _rows_table(fig_id: str, rows: list[Mapping[str, Any]]) -> str:
    if not rows:
        return '<p class="meta">No measurements recorded.</p>'
    head = "".join(f'<th scope="col">{_e(c)}</th>' for c in COLUMNS)
    body = []
    case = None
    for row in rows:
        if row.get("case", "") != case:
            case = row.get("case", "")
            if case:
                body.append(f'<tr class="case"><th colspan="{len(COLUMNS)}">{_e(case)}</th></tr>')
        c = row_cells(row)
        quantity = _e(c.quantity) + (f'<span class="small">{_e(c.note)}</span>' if c.note else "")
        extra = " · ".join(x for x in (c.criterion, c.source) if x)
        thesis = _e(c.thesis) + (f'<span class="small">{_e(extra)}</span>' if extra else "")
        verdict = _badge(c.verdict) if c.verdict != "—" else "—"
        body.append(
            f"<tr><td>{quantity}</td><td>{_e(c.unit)}</td><td>{thesis}</td>"
            f'<td class="num">{_e(c.ours)}</td><td class="num">{_e(c.difference)}</td>'
            f"<td>{verdict}</td></tr>"
        )
    judged = [r for r in rows if r.get("verdict", "info") != "info"]
    agree = sum(r.get("verdict") == "agrees" for r in judged)
    caption = (
        f"Measurements: {agree} of {len(judged)} judged rows agree"
        if judged
        else "Measurements (nothing in the thesis to judge them by)"
    )
    return (
        f'<table class="rows" id="{_e(fig_id)}-rows"><caption>{_e(caption)}</caption>'
        f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"
    )


def _figure(fig_id: str, r: Mapping[str, Any]) -> str:
    verdict = str(r.get("verdict", "error"))
    title = str(r.get("title", ""))
    files = [str(f) for f in r.get("files", [])]
    images = [f for f in files if f.lower().endswith(".png")]
    others = [f for f in files if not f.lower().endswith(".png")]
    parts = [
        f'<section class="figure" id="{_e(fig_id)}" aria-labelledby="{_e(fig_id)}-h">',
        f'<h3 id="{_e(fig_id)}-h">{_e(fig_id)}: {_e(title)} {_badge(verdict)} '
        f'<a class="anchor noprint" href="#{_e(fig_id)}" aria-label="link to {_e(fig_id)}">#</a>'
        "</h3>",
    ]
    alt = r.get("caption") or title
    for img in images:
        parts.append(f'<p><img src="{_e(img)}" alt="{_e(fig_id)}: {_e(alt)}"></p>')
    if others:
        links = ", ".join(f'<a href="{_e(f)}">{_e(f)}</a>' for f in others)
        parts.append(f"<p>Also: {links}</p>")
    parts.append("<dl>")
    if r.get("caption"):
        parts.append(f"<dt>What it shows</dt><dd>{_e(r['caption'])}</dd>")
    if r.get("claim"):
        parts.append(f"<dt>What the thesis claims</dt><dd>{_e(r['claim'])}</dd>")
    parts.append("</dl>")
    if verdict != "error":
        parts.append(_rows_table(fig_id, list(r.get("rows", []) or [])))
    lines = [e for e in r.get("errata", []) or []]
    if lines:
        items = "".join(
            f"<li>{_e(ERRATUM_KINDS.get(str(e.get('kind')), e.get('kind')))}: "
            f"{_e(e.get('text', ''))}</li>"
            for e in lines
        )
        parts.append(f'<p><strong>Errata found here</strong></p><ul class="errata">{items}</ul>')
    parts.append("<dl>")
    if r.get("explanation"):
        if verdict == "error":
            body = f"<pre>{_e(r['explanation'])}</pre>"
        else:
            body = _e(r["explanation"])
        parts.append(f"<dt>Why: {_e(verdict)}</dt><dd>{body}</dd>")
    if r.get("scenarios") or r.get("parameters"):
        sc = ", ".join(_e(s) for s in r.get("scenarios", []))
        params = "; ".join(
            f"{_e(k)} = {_e(_param(v))}" for k, v in (r.get("parameters") or {}).items()
        )
        parts.append(
            f"<dt>Scenarios and parameters</dt><dd>{sc or 'none'}"
            + (f'<span class="small">{params}</span>' if params else "")
            + "</dd>"
        )
    took = f"{_e(format_value(float(r['seconds'])))} s · " if r.get("seconds") else ""
    parts.append(
        f'</dl><p class="meta">{took}'
        f'<a href="#top" class="noprint">back to the top</a></p></section>'
    )
    return "\n".join(parts)


def _summary(results: Mapping[str, Mapping[str, Any]]) -> str:
    counts = verdict_counts(results)
    items = "".join(f"<li>{_badge(v)} {n}</li>" for v, n in counts.items())
    rules = "".join(f"<dt>{_e(k)}</dt><dd>{_e(v)}</dd>" for k, v in ROW_RULES.items())
    lists = []
    groups = errata(results)
    for kind, heading in (
        ("thesis", "Where the thesis is wrong"),
        ("departure", "Where we depart from the thesis"),
    ):
        lines = groups.get(kind, [])
        if not lines:
            continue
        li = "".join(
            f'<li>{_e(e.text)} <a href="#{_e(e.fig_id)}">{_e(e.fig_id)}</a></li>' for e in lines
        )
        lists.append(f'<h3>{_e(heading)}</h3><ul class="errata">{li}</ul>')
    return (
        '<section id="summary" aria-labelledby="summary-h"><h2 id="summary-h">Summary</h2>'
        f"<p><strong>{len(results)} figures and tables</strong> by verdict:</p>"
        f'<ul class="counts">{items}</ul>'
        f"<p>{_e(VERDICT_RULE)} Each row is judged by its rule:</p><dl>{rules}</dl>"
        + "".join(lists)
        + "</section>"
    )


def _chapters(results: Mapping[str, Mapping[str, Any]]) -> str:
    by_chapter: dict[int, list[str]] = {}
    for fig_id, r in results.items():
        by_chapter.setdefault(chapter_of(fig_id, r), []).append(fig_id)
    out = []
    for chapter in sorted(by_chapter):
        ids = by_chapter[chapter]
        title = CHAPTER_TITLES.get(chapter, f"Chapter {chapter}" if chapter else "Other")
        anchor = f"chapter{chapter}"
        toc = "".join(
            f'<li><a href="#{_e(k)}">{_e(k)}: {_e(results[k].get("title", ""))}</a> '
            f"{_badge(str(results[k].get('verdict', 'error')))}</li>"
            for k in ids
        )
        figures = "\n".join(_figure(k, results[k]) for k in ids)
        out.append(
            f'<section class="chapter" id="{anchor}" aria-labelledby="{anchor}-h">'
            f'<h2 id="{anchor}-h">{_e(title)}</h2>'
            f'<nav class="toc" aria-label="{_e(title)}: contents"><ol class="toc">{toc}</ol></nav>'
            f"{figures}</section>"
        )
    return "\n".join(out)


def render_index(results: Mapping[str, Mapping[str, Any]], *, seconds: float | None = None) -> str:
    """The whole page for ``results`` (keyed by figure id, as in results.json)."""
    # no date and no timing unless asked for: two reproductions give the same page byte for
    # byte (the folder's run.json records when, where and how long)
    took = f" in {seconds:.1f} s" if seconds is not None else ""
    chapters = sorted({chapter_of(k, r) for k, r in results.items()})
    jump = " · ".join(
        f'<a href="#chapter{c}">{_e(CHAPTER_TITLES.get(c, f"Chapter {c}"))}</a>' for c in chapters
    )
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="icon" href="data:,">
<title>diffdrive: reproduction of the thesis</title>
<style>{CSS}</style>
</head>
<body>
<header id="top">
<h1>Reproducing the thesis</h1>
<p class="meta">Feedback Control and Obstacle Avoidance for Non-Holonomic Differential Drive
Robots: every simulation figure and table, regenerated by diffdrive {_e(__version__)}{_e(took)}
(when, where and how long: <a href="run.json">run.json</a>). Each figure states what the
thesis claims and sets our numbers next to the thesis's in a table, row by row. Units are SI
unless a row says otherwise; figures that mirror the thesis may label axes in cm. Every
number, unrounded, is in <a href="results.json">results.json</a>.</p>
<p class="noprint">Jump to: <a href="#summary">Summary</a> · {jump}</p>
</header>
<main>
{_summary(results)}
{_chapters(results)}
</main>
</body>
</html>
"""

"""The reproduction report as one self-contained HTML page (relative links, no network)."""

from __future__ import annotations

import html
import json
from datetime import UTC, datetime
from typing import Any

from .. import __version__

__all__ = ["render_index"]

_CSS = """
body { font: 15px/1.5 system-ui, sans-serif; margin: 0 auto; max-width: 1100px; padding: 1em 2em;
       color: #1d2327; }
h1 { margin-bottom: 0.2em; }
.meta { color: #555; }
nav table, table.measured { border-collapse: collapse; }
nav td, nav th, table.measured td, table.measured th { border-bottom: 1px solid #ddd;
       padding: 2px 10px; text-align: left; vertical-align: top; }
section.figure { border-top: 2px solid #ccc; margin-top: 2em; padding-top: 0.5em; }
section.figure img { max-width: 100%; height: auto; border: 1px solid #eee; }
.verdict { font-weight: 600; padding: 1px 8px; border-radius: 4px; color: white; }
.agrees { background: #2e7d32; } .differs { background: #c62828; }
.partly { background: #ef6c00; } .new { background: #1565c0; } .error { background: #6a1b9a; }
.interrupted { background: #616161; }
pre { background: #f6f6f6; padding: 0.6em; white-space: pre-wrap; word-break: break-word;
      font-size: 13px; }
code { word-break: break-all; }
dt { font-weight: 600; } dd { margin: 0 0 0.6em 1.2em; }
"""


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _value(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, list) and len(v) <= 6 and all(isinstance(x, int | float) for x in v):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict | list):
        return json.dumps(v, indent=1, default=str)
    return str(v)


def _measured_table(measured: dict[str, Any]) -> str:
    if not measured:
        return "<p><em>no numbers</em></p>"
    rows = []
    for k, v in measured.items():
        text = _value(v)
        cell = f"<pre>{_e(text)}</pre>" if "\n" in text else _e(text)
        rows.append(f"<tr><th>{_e(k)}</th><td>{cell}</td></tr>")
    return '<table class="measured">' + "".join(rows) + "</table>"


def _figure(fig_id: str, r: dict[str, Any]) -> str:
    verdict = r.get("verdict", "error")
    images = [f for f in r.get("files", []) if f.lower().endswith(".png")]
    others = [f for f in r.get("files", []) if not f.lower().endswith(".png")]
    parts = [
        f'<section class="figure" id="{_e(fig_id)}">',
        f"<h2>{_e(fig_id)}: {_e(r.get('title', ''))} "
        f'<span class="verdict {_e(verdict)}">{_e(verdict)}</span></h2>',
    ]
    for img in images:
        parts.append(f'<p><img src="{_e(img)}" alt="{_e(fig_id)}: {_e(r.get("title", ""))}"></p>')
    if others:
        links = ", ".join(f'<a href="{_e(f)}">{_e(f)}</a>' for f in others)
        parts.append(f"<p>Also: {links}</p>")
    parts.append("<dl>")
    if r.get("caption"):
        parts.append(f"<dt>What it shows</dt><dd>{_e(r['caption'])}</dd>")
    if r.get("claim"):
        parts.append(f"<dt>What the thesis claims</dt><dd>{_e(r['claim'])}</dd>")
    parts.append(f"<dt>What we measured</dt><dd>{_measured_table(r.get('measured', {}))}</dd>")
    if r.get("explanation"):
        tag = "pre" if verdict == "error" else "dd"
        body = f"<pre>{_e(r['explanation'])}</pre>" if tag == "pre" else _e(r["explanation"])
        parts.append(f"<dt>Verdict: {_e(verdict)}</dt><dd>{body}</dd>")
    if r.get("scenarios") or r.get("parameters"):
        sc = ", ".join(_e(s) for s in r.get("scenarios", []))
        params = _e(json.dumps(r.get("parameters", {}), default=str))
        parts.append(
            f"<dt>Scenarios and parameters</dt><dd>{sc or '-'}<br><code>{params}</code></dd>"
        )
    parts.append(f'</dl><p class="meta">{_e(r.get("seconds", 0))} s</p></section>')
    return "\n".join(parts)


def render_index(results: dict[str, dict[str, Any]], *, seconds: float | None = None) -> str:
    """The whole page for ``results`` (keyed by figure id, as in results.json)."""
    counts: dict[str, int] = {}
    for r in results.values():
        counts[r.get("verdict", "error")] = counts.get(r.get("verdict", "error"), 0) + 1
    summary = ", ".join(f"{n} {_e(v)}" for v, n in sorted(counts.items()))
    when = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    took = f" in {seconds:.1f} s" if seconds is not None else ""
    rows = "".join(
        f'<tr><td><a href="#{_e(k)}">{_e(k)}</a></td><td>{_e(r.get("title", ""))}</td>'
        f'<td><span class="verdict {_e(r.get("verdict", "error"))}">'
        f"{_e(r.get('verdict', 'error'))}</span></td></tr>"
        for k, r in results.items()
    )
    body = "\n".join(_figure(k, r) for k, r in results.items())
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<link rel="icon" href="data:,">
<title>diffdrive: reproduction of the thesis</title>
<style>{_CSS}</style>
</head>
<body>
<h1>Reproducing the thesis</h1>
<p class="meta">Feedback Control and Obstacle Avoidance for Non-Holonomic Differential Drive
Robots: every simulation figure and table, regenerated by diffdrive {_e(__version__)} on
{_e(when)}{_e(took)}. Each figure states what the thesis claims, what we measured and whether
the two agree. Numbers are SI; figures that mirror the thesis may label axes in cm.</p>
<p><strong>{len(results)} figures and tables:</strong> {summary}.
The numbers are also in <a href="results.json">results.json</a>.</p>
<nav><table><tr><th>id</th><th>title</th><th>verdict</th></tr>{rows}</table></nav>
{body}
</body>
</html>
"""

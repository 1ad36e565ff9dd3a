"""The internal link check of the built site (tools/check_site_links.py) finds what is broken.

Each case is a small hand-written site whose one broken link is known, so the expected report
is that link and nothing else.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _tool():
    spec = importlib.util.spec_from_file_location(
        "check_site_links", ROOT / "tools" / "check_site_links.py"
    )
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


check = _tool()

INDEX = """<html><head><link rel="stylesheet" href="_static/s.css"></head><body>
<h1 id="top">Top</h1>
<a href="#top">here</a> <a href="guide/page.html#usage">usage</a> <a href="guide/">guide</a>
<a href="https://example.org/missing.html#nowhere">external</a> <a href="mailto:a@b.c">mail</a>
<a href="//cdn.example.org/x.js">cdn</a> <img src="img/a%20b.png"> <a name="old">old</a>
<a href="index.html#old">legacy anchor</a>
</body></html>"""
PAGE = '<html><body><h2 id="usage">Usage</h2><a href="../index.html#top">up</a></body></html>'


def _site(tmp_path: Path, extra: dict[str, str] | None = None) -> Path:
    files = {
        "index.html": INDEX,
        "guide/page.html": PAGE,
        "guide/index.html": "<html><body>guide</body></html>",
        "_static/s.css": "body {}",
        "img/a b.png": "png",
    }
    files.update(extra or {})
    for name, text in files.items():
        path = tmp_path / "site" / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return tmp_path / "site"


def test_a_whole_site_passes(tmp_path, capsys):
    site = _site(tmp_path)
    assert check.broken_links(site) == []
    assert check.main([str(site)]) == 0
    assert "3 pages, every link and anchor resolves" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("page", "why"),
    [
        ('<a href="guide/gone.html">x</a>', "guide/gone.html (no such file)"),
        ('<a href="guide/page.html#usge">x</a>', "guide/page.html#usge (no anchor #usge there)"),
        ('<a href="#nowhere">x</a>', "#nowhere (no anchor #nowhere there)"),
        ('<img src="img/b.png">', "img/b.png (no such file)"),
        ('<script src="_static/app.js"></script>', "_static/app.js (no such file)"),
        ('<a href="../../etc/passwd">x</a>', "../../etc/passwd (points outside the site)"),
    ],
)
def test_a_broken_link_is_named_with_its_page(tmp_path, capsys, page, why):
    site = _site(tmp_path, {"broken.html": f"<html><body>{page}</body></html>"})
    assert check.broken_links(site) == [f"broken.html: {why}"]
    assert check.main([str(site)]) == 1
    err = capsys.readouterr().err
    assert f"broken.html: {why}" in err
    assert "1 broken internal link(s) in 4 pages" in err


def test_a_folder_without_pages_fails(tmp_path, capsys):
    (tmp_path / "empty").mkdir()
    assert check.main([str(tmp_path / "empty")]) == 1
    assert check.main([str(tmp_path / "nothing")]) == 2
    assert "not a folder" in capsys.readouterr().err

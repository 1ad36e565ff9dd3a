"""A tutorial that stops working fails the docs build (the site's own configuration).

A copy of the site's configuration with one real tutorial, a failing assertion appended as its
last cell, is built with the flags ``make test`` uses (``-W``, fresh environment): the build
must fail, name the tutorial, and show that assertion, which runs only after every cell
before it has passed (a failing cell stops the notebook). ``make test`` builds the tutorial as
it is (``make docs-check``).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"
TUTORIAL = "your-own-controller"
INJECTED = '\n```{code-cell} ipython3\nassert 0.1 + 0.2 == 0.3, "injected: a wrong result"\n```\n'


def _site(root: Path, tutorial_text: str) -> Path:
    docs = root / "docs"
    (docs / "tutorials").mkdir(parents=True)
    for path in [DOCS / "conf.py", *DOCS.glob("_*.py")]:  # the configuration and its helpers
        shutil.copy(path, docs / path.name)
    (docs / "index.md").write_text(f"# A site\n\n```{{toctree}}\ntutorials/{TUTORIAL}\n```\n")
    (docs / "tutorials" / f"{TUTORIAL}.md").write_text(tutorial_text)
    return docs


def _build(docs: Path) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, MPLBACKEND="Agg")
    flags = ["-E", "-W", "--keep-going", "-T", "-q", "-b", "html"]
    return subprocess.run(
        [sys.executable, "-m", "sphinx", *flags, str(docs), str(docs.parent / "html")],
        capture_output=True,
        text=True,
        timeout=600,
        env=env,
        check=False,
    )


@pytest.mark.slow
def test_a_failing_assertion_in_a_tutorial_fails_the_build(tmp_path):
    text = (DOCS / "tutorials" / f"{TUTORIAL}.md").read_text()

    bad = _build(_site(tmp_path / "bad", text.rstrip("\n") + "\n" + INJECTED))
    assert bad.returncode != 0
    report = bad.stdout + bad.stderr
    assert "Configuration error" not in report, report[-3000:]
    assert f"tutorials/{TUTORIAL}.md" in report
    assert "AssertionError" in report
    assert "injected: a wrong result" in report
    assert not (tmp_path / "bad" / "html" / "tutorials" / f"{TUTORIAL}.html").exists()

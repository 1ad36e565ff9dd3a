"""`make test` builds the site as a check: fresh, warnings as errors, then the link check."""

from __future__ import annotations

import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def test_make_test_runs_the_docs_check(tmp_path: Path) -> None:
    if shutil.which("make") is None:
        pytest.fail("make is not installed (apt-get install make)")
    lines = subprocess.run(
        ["make", "-n", "test", f"VENV={tmp_path / 'venv'}"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
        timeout=120,
    ).stdout.splitlines()
    build = [i for i, line in enumerate(lines) if "/sphinx-build " in line]
    assert len(build) == 1, build
    flags = lines[build[0]].split()
    # a fresh environment (every tutorial executed), warnings as errors, tracebacks shown
    assert {"-E", "-W", "--keep-going", "-T"} <= set(flags), flags
    links = [i for i, line in enumerate(lines) if "tools/check_site_links.py" in line]
    assert links, lines
    assert links[-1] > build[0]
    assert "build/docs-check/html" in lines[links[-1]]


def test_the_test_extra_installs_the_docs_toolchain() -> None:
    extras = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"
    ]
    names = {req.split(">")[0].split("=")[0].split("[")[0].strip() for req in extras["test"]}
    assert {"sphinx", "furo", "numpydoc", "myst-nb", "nbclient", "ipykernel"} <= names

"""Two reproductions write the same bytes: every file but ``run.json`` (which records the
wall times, the platform and the command) is identical, figures (PNG and SVG), tables,
``results.json`` and ``index.html`` included. A subset of figures (one analysis figure, one
dynamic-model simulation) in two separate processes, as two ``make demo`` runs would be."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

FIGURES = ("fig4.6", "fig4.20")


def _reproduce(out: Path) -> None:
    env = {**os.environ, "MPLBACKEND": "Agg"}
    args = ["-m", "diffdrive", "reproduce", "--quiet", "--jobs", "1", "--out", str(out)]
    done = subprocess.run(
        [sys.executable, *args, "--only", *FIGURES],
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr[-2000:]


def _files(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()
    }


@pytest.mark.slow
def test_two_reproductions_are_byte_identical_but_for_run_json(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    _reproduce(a)
    _reproduce(b)
    files_a, files_b = _files(a), _files(b)
    assert sorted(files_a) == sorted(files_b)
    assert any(n.endswith(".svg") for n in files_a)
    assert any(n.endswith(".png") for n in files_a)
    differ = sorted(n for n in files_a if files_a[n] != files_b[n])
    assert differ == ["run.json"]  # the wall times are only there
    record = json.loads(files_a["run.json"])
    assert set(record["figures"]) == set(FIGURES)
    assert all(f["seconds"] > 0 for f in record["figures"].values())
    assert sorted(record["files"]) == sorted(files_a)
    results = json.loads(files_a["results.json"])
    assert all("seconds" not in r for r in results.values())
    page = files_a["index.html"].decode()
    assert " UTC" not in page  # no date on the page

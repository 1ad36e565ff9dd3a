"""`make demo` installs the plain package; `make test` adds the test toolchain."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _dry_run(target: str, venv: Path) -> list[str]:
    """The commands ``make TARGET`` would run for a fresh virtual environment ``venv``."""
    if shutil.which("make") is None:
        pytest.fail("make is not installed (apt-get install make)")
    out = subprocess.run(
        ["make", "-n", target, f"VENV={venv}"],
        cwd=ROOT,
        check=True,
        capture_output=True,
        text=True,
        timeout=60,
    ).stdout
    return [line.strip() for line in out.splitlines()]


def _installs(lines: list[str]) -> list[str]:
    return [line for line in lines if " -m pip install" in line and "--upgrade pip" not in line]


def test_demo_installs_only_the_package(tmp_path: Path) -> None:
    lines = _dry_run("demo", tmp_path / "venv")
    installs = _installs(lines)
    assert installs, lines
    assert all(line.endswith("-e .") for line in installs), installs
    assert not any("[test]" in line for line in lines)
    assert any("diffdrive reproduce" in line for line in lines)


def test_test_installs_the_test_extra(tmp_path: Path) -> None:
    installs = _installs(_dry_run("lint", tmp_path / "venv"))
    assert any(line.endswith('-e ".[test]"') for line in installs), installs


def test_the_install_step_compiles_ahead_of_time(tmp_path: Path) -> None:
    # `make demo` and `make test` both go through the install step: right after the package
    # is installed, `diffdrive compile` fills the numba cache, so the first run is warm
    lines = _dry_run("demo", tmp_path / "venv")
    install = next(i for i, line in enumerate(lines) if line.endswith("pip install --quiet -e ."))
    compile_at = next(i for i, line in enumerate(lines) if "/diffdrive compile" in line)
    assert (
        install
        < compile_at
        < next(i for i, line in enumerate(lines) if "diffdrive reproduce" in line)
    )

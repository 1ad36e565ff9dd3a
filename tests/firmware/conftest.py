"""The firmware extension, brought up to date once per session for the parity tests."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
BUILD_FFI = ROOT / "src" / "diffdrive" / "embedded" / "_build_ffi.py"


@pytest.fixture(scope="session")
def firmware_extension() -> str:
    """Rebuild ``diffdrive.embedded._ddc`` in place if the firmware sources changed.

    ``pip install -e .`` builds it; an edit of ``firmware/src`` since then makes the loader
    refuse the old build, so the tests rebuild it first, as ``make ffi`` does.
    """
    proc = subprocess.run(
        [sys.executable, str(BUILD_FFI), "--if-stale"], capture_output=True, text=True, check=False
    )
    if proc.returncode != 0:
        pytest.fail(f"building the firmware extension failed:\n{proc.stderr}", pytrace=False)
    return "diffdrive.embedded._ddc"


@pytest.fixture
def fw(firmware_extension: str):
    """``diffdrive.embedded.binding`` with its extension loaded and checked."""
    from diffdrive.embedded import binding as firmware

    firmware.load()
    return firmware


@pytest.fixture
def no_extension(monkeypatch: pytest.MonkeyPatch):
    """Make the firmware extension look unbuilt: its import fails, as after a failed install."""
    from diffdrive.embedded import binding as firmware

    monkeypatch.setattr(firmware, "EXTENSION", "diffdrive.embedded._ddc_not_built")
    return firmware

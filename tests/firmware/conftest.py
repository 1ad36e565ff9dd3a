"""Build the firmware's host shared library once per session for the parity tests."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FIRMWARE = ROOT / "firmware"


def _need(tool: str) -> None:
    if shutil.which(tool) is None:
        pytest.fail(
            f"{tool} is required to build the firmware host library (firmware/install-deps.sh "
            "installs the firmware toolchain)",
            pytrace=False,
        )


@pytest.fixture(scope="session")
def libddc() -> Path:
    """Path of a freshly built ``firmware/build/libddc.so``."""
    _need("make")
    _need("gcc")
    proc = subprocess.run(
        ["make", "-C", str(FIRMWARE), "shared", "CC=gcc"],
        capture_output=True,
        text=True,
        check=False,
    )
    if proc.returncode != 0:
        pytest.fail(f"make -C firmware shared failed:\n{proc.stdout}\n{proc.stderr}", pytrace=False)
    path = FIRMWARE / "build" / "libddc.so"
    assert path.is_file()
    return path


@pytest.fixture
def fw(libddc: Path, monkeypatch: pytest.MonkeyPatch):
    """``diffdrive.embedded.binding`` pointed at the freshly built library."""
    from diffdrive.embedded import binding as firmware

    monkeypatch.setenv(firmware.ENV_VAR, str(libddc))
    firmware.load()
    return firmware

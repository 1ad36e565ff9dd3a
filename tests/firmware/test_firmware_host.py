"""The C host unit tests (plain and sanitised builds) run and pass."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

FIRMWARE = Path(__file__).resolve().parents[2] / "firmware"


def test_host_unit_tests_pass():
    for tool in ("make", "gcc"):
        if shutil.which(tool) is None:
            pytest.fail(f"{tool} is required for the firmware host tests", pytrace=False)
    proc = subprocess.run(
        ["make", "-C", str(FIRMWARE), "host-test", "CC=gcc"],
        capture_output=True,
        text=True,
        check=False,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    summaries = re.findall(r"^(\d+) passed, (\d+) failed$", proc.stdout, re.MULTILINE)
    assert len(summaries) == 2, out  # plain and sanitised
    for passed, failed in summaries:
        assert int(passed) > 0
        assert int(failed) == 0

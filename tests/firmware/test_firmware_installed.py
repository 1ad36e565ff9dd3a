"""An installed copy of the package, away from the checkout: the C controllers need no repo file.

The package folder (with the extension the install compiled into it) is copied into a
temporary directory and imported from there, as from site-packages after ``pip install .``.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[2] / "src" / "diffdrive"

SCRIPT = """
import math
import diffdrive
from diffdrive.embedded import binding, hil
from diffdrive.law import command
from diffdrive.registry import make_controller

assert diffdrive.__file__.startswith({site!r}), diffdrive.__file__
assert binding.source_dir() is None
c = make_controller("firmware.cartesian", k_s=0.3, k_theta=0.8)
v, omega, _ = command(c, 0.0, [0.0, 0.0, 0.0], [1.0, 1.0], 0.01)
print(v, omega)
try:
    hil.read_sketch("go_to_point")
except hil.HILError as exc:
    print("HILError:", exc)
"""


@pytest.fixture
def installed(tmp_path, firmware_extension):
    site = tmp_path / "site"
    site.mkdir()
    shutil.copytree(PACKAGE, site / "diffdrive", ignore=shutil.ignore_patterns("__pycache__"))
    assert list((site / "diffdrive" / "embedded").glob("_ddc.*")), "the extension is not built"
    return site


def _run(site: Path, cwd: Path, env_extra: dict[str, str]) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "DIFFDRIVE_SOURCE"}
    env.update(PYTHONPATH=str(site), **env_extra)
    return subprocess.run(
        [sys.executable, "-c", SCRIPT.format(site=str(site))],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )


def test_firmware_cartesian_runs_from_an_installed_copy(installed, tmp_path):
    out = _run(installed, tmp_path, {})
    assert out.returncode == 0, out.stderr
    v, omega = (float(x) for x in out.stdout.splitlines()[0].split())
    # eq 4.23 and 4.27 at the origin facing +x, goal (1, 1): d = sqrt 2, e = pi/4, so
    # v = k_s d cos(e) = 0.3 and omega = k_theta e = 0.2 pi (float: 1e-6 relative)
    assert v == pytest.approx(0.3, rel=1e-6)
    assert omega == pytest.approx(0.2 * math.pi, rel=1e-6)


def test_hil_names_the_fix_when_the_source_tree_is_not_there(installed, tmp_path):
    out = _run(installed, tmp_path, {})
    assert out.returncode == 0, out.stderr
    assert "HILError: hardware in the loop needs the diffdrive source tree" in out.stdout
    assert "set $DIFFDRIVE_SOURCE to a checkout" in out.stdout


def test_hil_finds_the_sketches_through_diffdrive_source(installed, tmp_path):
    out = _run(installed, tmp_path, {"DIFFDRIVE_SOURCE": str(PACKAGE.parents[1])})
    assert out.returncode == 0, out.stderr
    assert "HILError" not in out.stdout

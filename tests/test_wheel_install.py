"""The package as a user gets it: ``python -m build``, then ``pip install`` of the wheel into a
fresh virtual environment outside the checkout, and the two things an installed package could
not do before: the C controllers (``firmware.cartesian``) and hardware in the loop (``hil``).

Slow (a build, an install with its dependencies, the AVR programs compiled once): the wheel
is built and installed once for the module, and every command runs from a folder outside the
checkout with no ``PYTHONPATH`` and no ``DIFFDRIVE_*`` variable, so nothing in the repo can be
found at run time.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow

#: A short run of the C cartesian law: from the origin facing +x to (0.3, 0).
SIL_SCENARIO = """\
name: wheel/firmware-cartesian
start: [0.0, 0.0, 0.0]
goal: [0.3, 0.0]
controller: {type: firmware.cartesian, k_s: 0.3, k_theta: 0.8}
simulation: {dt: 0.001, duration: 20.0}
"""


def _env(cache: Path) -> dict[str, str]:
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith("DIFFDRIVE_") and k not in ("PYTHONPATH", "VIRTUAL_ENV")
    }
    env["XDG_CACHE_HOME"] = str(cache)  # a fresh cache: the HIL build happens here
    env["MPLBACKEND"] = "Agg"
    return env


def _run(args: list[str], cwd: Path, env: dict[str, str], timeout: float = 900):
    return subprocess.run(
        args, cwd=cwd, env=env, capture_output=True, text=True, check=False, timeout=timeout
    )


@pytest.fixture(scope="module")
def wheel_env(tmp_path_factory):
    if shutil.which("make") is None:
        pytest.fail("make is not installed (make test installs it with the firmware tools)")
    root = tmp_path_factory.mktemp("wheel")
    dist = root / "dist"
    built = _run(
        [sys.executable, "-m", "build", "--outdir", str(dist), str(REPO)], root, dict(os.environ)
    )
    assert built.returncode == 0, built.stdout[-2000:] + built.stderr[-2000:]
    (wheel,) = dist.glob("diffdrive-*.whl")
    venv = root / "venv"
    made = _run([sys.executable, "-m", "venv", str(venv)], root, dict(os.environ))
    assert made.returncode == 0, made.stderr
    env = _env(root / "cache")
    installed = _run([str(venv / "bin" / "python"), "-m", "pip", "install", str(wheel)], root, env)
    assert installed.returncode == 0, installed.stdout[-2000:] + installed.stderr[-2000:]
    work = root / "work"
    work.mkdir()
    return {"wheel": wheel, "venv": venv, "env": env, "work": work, "cache": root / "cache"}


def test_the_wheel_carries_the_extension_and_the_hil_sources(wheel_env):
    names = set(zipfile.ZipFile(wheel_env["wheel"]).namelist())
    assert any(n.startswith("diffdrive/embedded/_ddc.") and n.endswith(".so") for n in names)
    # every firmware source, sketch and harness file of the checkout, under diffdrive/_native
    needed = [
        *REPO.glob("firmware/src/**/*.[ch]"),
        *REPO.glob("firmware/examples/*/*.ino"),
        REPO / "firmware/Makefile",
        REPO / "hil/Makefile",
        REPO / "hil/hil.c",
        REPO / "hil/hil.h",
    ]
    missing = [
        p.relative_to(REPO).as_posix()
        for p in needed
        if f"diffdrive/_native/{p.relative_to(REPO).as_posix()}" not in names
    ]
    assert missing == []
    assert not any(n.startswith(("tests/", "firmware/", "hil/")) for n in names)


def test_the_installed_package_is_not_the_checkout(wheel_env):
    python = wheel_env["venv"] / "bin" / "python"
    code = "import diffdrive, sys; print(diffdrive.__file__); print(sys.path)"
    out = _run([str(python), "-c", code], wheel_env["work"], wheel_env["env"])
    assert out.returncode == 0, out.stderr
    where = Path(out.stdout.splitlines()[0]).resolve()
    assert where.is_relative_to(wheel_env["venv"].resolve())
    assert str(REPO) not in out.stdout  # neither the package nor anything on sys.path


def test_firmware_cartesian_runs_from_the_installed_wheel(wheel_env):
    work = wheel_env["work"]
    (work / "sil.yaml").write_text(SIL_SCENARIO)
    diffdrive = str(wheel_env["venv"] / "bin" / "diffdrive")
    args = [diffdrive, "run", "sil.yaml", "--quiet", "--no-plot", "--out", "sil"]
    out = _run(args, work, wheel_env["env"])
    assert out.returncode == 0, out.stderr[-2000:]
    summary = json.loads((work / "sil" / "summary.json").read_text())
    assert summary["status"] == "goal"
    # a straight 0.3 m, never faster than the motor's top speed R * V * dc_gain (0.113 m/s)
    assert summary["path_length"] == pytest.approx(0.3, abs=0.03)
    assert summary["time_to_goal"] >= 0.25 / 0.1129
    # without the extension the same command must fail: no silent Python stand-in
    (ext,) = (wheel_env["venv"] / "lib").glob("python*/site-packages/diffdrive/embedded/_ddc.*")
    hidden = ext.with_name(ext.name + ".hidden")
    ext.rename(hidden)
    try:
        again = _run([*args[:-1], "sil-no-ext"], work, wheel_env["env"])
    finally:
        hidden.rename(ext)
    assert again.returncode != 0, again.stderr
    assert "firmware extension" in again.stderr


def test_hil_go_to_point_runs_from_the_installed_wheel(wheel_env):
    if shutil.which("simavr") is None or shutil.which("avr-gcc") is None:
        pytest.fail("simavr and gcc-avr are not installed (sh hil/install-deps.sh)")
    work = wheel_env["work"]
    diffdrive = str(wheel_env["venv"] / "bin" / "diffdrive")
    args = [diffdrive, "hil", "go_to_point", "--duration", "10", "--out", "hil"]
    out = _run(args, work, wheel_env["env"])
    # 10 emulated seconds are too few for the sketch's goal (1.41 m at 0.1 m/s): a timeout, 3
    assert out.returncode == 3, out.stderr[-2000:]
    summary = json.loads((work / "hil" / "summary.json").read_text())
    elf = Path(summary["hil"]["elf"]).resolve()
    assert elf.is_relative_to(wheel_env["cache"].resolve())  # built from the wheel's sources
    # the sketch's 100 ms control loop over 10 s: about 100 steps
    assert 95 <= summary["hil"]["control_steps"] <= 101
    # the firmware drove the robot: at most its 0.10 m/s cap for 10 s, and clearly moving
    assert 0.1 < summary["path_length"] <= 0.10 * 10 + 1e-3
    assert math.isfinite(summary["final_distance"])
    # without the packaged sources (and no earlier build) hil names what is missing
    native = next((wheel_env["venv"] / "lib").glob("python*/site-packages/diffdrive/_native"))
    native.rename(native.with_name("_native.hidden"))
    try:
        env = {**wheel_env["env"], "XDG_CACHE_HOME": str(work / "empty-cache")}
        again = _run([*args[:-1], "hil-no-src"], work, env)
    finally:
        native.with_name("_native.hidden").rename(native)
    assert again.returncode == 2, again.stderr
    assert "needs the diffdrive source tree" in again.stderr

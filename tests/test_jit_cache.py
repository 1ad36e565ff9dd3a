"""The compiled-code cache never runs stale machine code, and works without a writable home.

Each test copies the package into a temporary directory and runs it in fresh processes, so
the cache they use is their own and the copy can be edited.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import diffdrive

PACKAGE = Path(diffdrive.__file__).resolve().parent

# The cartesian law (controllers/cartesian.py) at pose (0, 0, 0), goal (0, 1), k_s = 1,
# k_theta = 2, no limits: the bearing is atan2(1, 0) = pi/2, so e_theta = wrap(pi/2) = pi/2,
# v = k_s d cos(e_theta) = cos(pi/2) ~ 0 and omega = k_theta e_theta = pi.
SCRIPT = """
import numpy as np, diffdrive
from diffdrive.controllers.cartesian import cartesian_command
assert diffdrive.__file__.startswith({root!r}), diffdrive.__file__
p = np.array([1.0, 2.0, np.inf, np.inf, 0.0, 0.0])
print("RESULT", repr(cartesian_command(p, 0.0, 0.0, 0.0, 0.0, 1.0)[1]))
"""


def _copy_package(tmp_path: Path) -> Path:
    root = tmp_path / "site"
    shutil.copytree(PACKAGE, root / "diffdrive", ignore=shutil.ignore_patterns("__pycache__"))
    return root


def _run(root: Path, env: dict[str, str]) -> tuple[float, str]:
    full = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_"))}
    full.update(env, PYTHONPATH=str(root), NUMBA_DEBUG_CACHE="1")
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT.format(root=str(root))],
        env=full,
        cwd=root,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr[-3000:]
    line = next(s for s in out.stdout.splitlines() if s.startswith("RESULT"))
    return float(line.split()[1]), out.stdout


def _loaded(log: str, name: str) -> bool:
    return any("data loaded" in s and f"{name}-" in s for s in log.splitlines())


def test_an_edit_to_a_callee_in_another_module_runs_at_once(tmp_path: Path) -> None:
    root = _copy_package(tmp_path)
    env = {"NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    first, _ = _run(root, env)
    assert math.isclose(first, math.pi, rel_tol=1e-15)
    # the same sources again: the machine code comes from the cache
    again, log = _run(root, env)
    assert again == first
    assert _loaded(log, "cartesian.cartesian_command")
    # edit wrap_angle (angles.py), which cartesian_command (cartesian.py) calls and numba
    # inlines into it: e_theta becomes pi/2 + 1, so omega = 2 (pi/2 + 1) = pi + 2
    angles = root / "diffdrive" / "angles.py"
    text = angles.read_text()
    edited = text.replace(
        "        w += _TWO_PI\n    return w\n", "        w += _TWO_PI\n    return w + 1.0\n"
    )
    assert edited != text
    stat = angles.stat()
    angles.write_text(edited)
    os.utime(angles, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # even with the old time
    after, log = _run(root, env)
    assert math.isclose(after, math.pi + 2.0, rel_tol=1e-15)
    assert not _loaded(log, "cartesian.cartesian_command")


def test_no_writable_home_falls_back_to_a_temporary_cache(tmp_path: Path) -> None:
    root = _copy_package(tmp_path)
    # nothing can be created under a regular file, even by root: no home, no cache dirs,
    # no in-tree __pycache__ (numba's own locators all fail; this used to raise "cannot
    # cache function")
    blocker = tmp_path / "blocker"
    blocker.write_text("")
    for d in [root / "diffdrive", *(p for p in (root / "diffdrive").rglob("*") if p.is_dir())]:
        (d / "__pycache__").write_text("")
    tmp = tmp_path / "tmp"
    tmp.mkdir()
    env = {
        "HOME": str(blocker / "home"),
        "XDG_CACHE_HOME": str(blocker / "xdg"),
        "NUMBA_CACHE_DIR": str(blocker / "numba"),
        "TMPDIR": str(tmp),
    }
    result, _ = _run(root, env)
    assert math.isclose(result, math.pi, rel_tol=1e-15)
    cached = list(tmp.glob("diffdrive-cache-*/**/cartesian.cartesian_command-*.nbi"))
    assert cached, sorted(str(p) for p in tmp.rglob("*"))
    # and it is used by the next run
    again, log = _run(root, env)
    assert again == result
    assert _loaded(log, "cartesian.cartesian_command")


def test_every_cached_function_of_the_package_uses_the_package_locator():
    import importlib
    import pkgutil

    from numba.core.registry import CPUDispatcher

    from diffdrive._jit import PackageCacheLocator

    seen = 0
    for info in pkgutil.walk_packages(diffdrive.__path__, "diffdrive."):
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if isinstance(value, CPUDispatcher) and value.__module__ == info.name:
                cache = value._cache
                if cache.cache_path is None:  # cache=False
                    continue
                assert isinstance(cache._impl.locator, PackageCacheLocator), value
                seen += 1
    assert seen > 50  # the package has about 70 cached compiled functions

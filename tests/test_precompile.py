"""``diffdrive compile``: after it, a run loads its compiled code instead of compiling it.

Each test that compiles uses its own empty cache (``NUMBA_CACHE_DIR`` in a temporary
folder) and fresh processes, so what it finds there is what ``compile`` put there.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from diffdrive.cli import main
from diffdrive.params import ParameterError
from diffdrive.precompile import precompile, unit_names

# Counts in a process of its own how many functions numba compiles: numba announces a
# "numba:compile" event only when it compiles, not when it loads a function from the cache.
LISTENER = """
from numba.core import event

count = [0]

class Count(event.Listener):
    def on_start(self, ev):
        count[0] += 1

    def on_end(self, ev):
        pass

event.register("numba:compile", Count())
"""

# `diffdrive run go-to-point`, then the count
COUNT_COMPILES = (
    LISTENER
    + """
import sys
from diffdrive.cli import main

status = main(["run", "go-to-point", "--no-plot", "--quiet", "--force", "--out", sys.argv[1]])
print("COMPILED", count[0], "STATUS", status)
"""
)

# The same count for the go-to-point law in a parallel batch stated as arrays (16 robots:
# above the 8 below which a batch runs its robots one after another)
COUNT_BATCH_COMPILES = (
    LISTENER
    + """
import numpy as np
from diffdrive.scenarios import load_scenario
from diffdrive.sim import simulate_batch

sc = load_scenario("go-to-point", ["simulation.duration=0.5"])
out = simulate_batch(sc, starts=np.zeros((16, 3)), record=False)
print("COMPILED", count[0], "ROBOTS", len(out))
"""
)


def _env(cache: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_"))}
    return {**env, "NUMBA_CACHE_DIR": str(cache), "MPLBACKEND": "Agg"}


def _compiles_of_a_run(cache: Path, out: Path) -> int:
    proc = subprocess.run(
        [sys.executable, "-c", COUNT_COMPILES, str(out)],
        env=_env(cache),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    words = proc.stdout.split()
    assert words[-1] == "0", proc.stdout  # the run reached its goal
    return int(words[words.index("COMPILED") + 1])


def _compile(cache: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "diffdrive", "compile", *args],
        env=_env(cache),
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_a_run_after_compile_compiles_nothing(tmp_path: Path) -> None:
    cold, cache = tmp_path / "cold", tmp_path / "cache"
    # without compile, the run compiles its loop (the law's copy and what it calls)
    assert _compiles_of_a_run(cold, tmp_path / "r0") > 0
    done = _compile(cache, "--jobs", "1", "--only", "go-to-point")
    assert done.returncode == 0, done.stderr[-3000:]
    line = done.stdout.strip()
    assert line.startswith("compiled "), line
    assert str(cache) in line, line
    assert int(line.split()[1]) > 0, line
    assert _compiles_of_a_run(cache, tmp_path / "r1") == 0
    batch = subprocess.run(
        [sys.executable, "-c", COUNT_BATCH_COMPILES],
        env=_env(cache),
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert batch.returncode == 0, batch.stderr[-3000:]
    assert batch.stdout.split()[-3:] == ["0", "ROBOTS", "16"], batch.stdout
    again = _compile(cache, "--jobs", "1", "--only", "go-to-point")  # all of it cached
    assert again.returncode == 0, again.stderr[-3000:]
    assert again.stdout.startswith("compiled 0 functions for 1 runs"), again.stdout


def test_compile_in_several_processes_fills_one_cache(tmp_path: Path) -> None:
    # two groups (go-to-point's cartesian loop; the posture law's, Fig 4.28): two
    # processes, one cache, and a run after it compiles nothing
    cache = tmp_path / "cache"
    done = _compile(cache, "--jobs", "2", "--only", "go-to-point", "thesis/fig4.28")
    assert done.returncode == 0, done.stderr[-3000:]
    assert "(2 processes)" in done.stdout, done.stdout
    assert _compiles_of_a_run(cache, tmp_path / "r") == 0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--jobs", "0"], "--jobs must be at least 1, got 0"),
        (["--jobs", "-3"], "--jobs must be at least 1, got -3"),
        (["--only", "go-to-pont"], "'go-to-pont' (did you mean 'go-to-point'?)"),
    ],
)
def test_bad_input_is_one_line_and_status_2(args, message, capsys) -> None:
    assert main(["compile", *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("diffdrive: error: "), err
    assert message in err, err
    assert err.count("\n") == 1, err
    assert "Traceback" not in err, err


def test_precompile_refuses_a_job_count_below_one() -> None:
    for jobs in (0, -1, True, 1.5):
        with pytest.raises(ParameterError, match="jobs must be a whole number >= 1"):
            precompile(jobs=jobs)  # type: ignore[arg-type]


def test_every_packaged_scenario_and_team_is_compiled() -> None:
    listed = subprocess.run(
        [sys.executable, "-m", "diffdrive", "scenarios"],
        capture_output=True,
        text=True,
        check=True,
        timeout=600,
    ).stdout
    names = unit_names()
    for line in listed.splitlines():
        assert line.split("\t")[0] in names, line
    assert names[0] == "go-to-point"  # compiled first, alone: what every loop shares
    assert "thesis/fig5.4:vfh" in names
    assert "wheel-steps" in names

"""Coverage-guided fuzzing of the scenario loader (``make fuzz``; needs ``diffdrive[fuzz]``).

Each input is written to a file and loaded as ``diffdrive check`` loads it. The loader may
refuse an input only with its own errors (``ScenarioError``, ``ParameterError``), in one line;
anything else (a traceback, a hang, a blow-up in memory) is a finding, which libFuzzer saves
under ``build/fuzz/``. Seeds are in ``tests/fuzz/corpus/`` (valid files and known hostile
ones); the growing working corpus is kept in ``build/fuzz/corpus/``, out of the repository.

Run by hand: ``python tests/fuzz/fuzz_loader.py build/fuzz/corpus tests/fuzz/corpus
-max_total_time=300 -rss_limit_mb=2048 -timeout=10``.
"""

from __future__ import annotations

import os
import sys
import tempfile
import warnings

import atheris

# what the loader builds on is imported first, plainly: instrumented bytecode cannot be
# compiled by numba, and the coverage that matters is the loader's and the YAML reader's
import diffdrive.controllers
import diffdrive.observation
import diffdrive.registry
import diffdrive.robot
import diffdrive.sensors
import diffdrive.sim  # noqa: F401
from diffdrive.params import ParameterError

with atheris.instrument_imports(
    include=[
        "diffdrive.scenarios",
        "diffdrive.scenarios.loader",
        "diffdrive.scenarios.guard",
        "yaml",
    ]
):
    from diffdrive.scenarios import ScenarioError, load_scenarios

_FILE = os.path.join(tempfile.mkdtemp(prefix="diffdrive-fuzz-"), "s.yaml")


def test_one_input(data: bytes) -> None:
    """Load ``data`` as a scenario file; only the loader's own one-line errors may come out."""
    with open(_FILE, "wb") as fh:
        fh.write(data)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # gains outside a stability region only warn
            load_scenarios(_FILE)
    except (ScenarioError, ParameterError) as exc:
        if "\n" in str(exc):
            raise AssertionError(f"a message of several lines: {exc!r}") from None


def main() -> None:
    """Hand the harness to libFuzzer with the command line's options and corpus folders."""
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()

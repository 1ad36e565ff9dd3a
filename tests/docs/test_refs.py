"""The site's resolution of Python cross-references (docs/_refs.py, ``nitpicky`` on).

A reference to a re-exported name must lead to the module that defines (and documents) the
object; a name that does not exist must stay unresolved, so that the build fails on it.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"


def _refs():
    spec = importlib.util.spec_from_file_location("diffdrive_docs_refs", DOCS / "_refs.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


refs = _refs()


@pytest.mark.parametrize(
    ("target", "module", "documented"),
    [
        # re-exported by the package, defined (and documented) in a module of it
        ("diffdrive.sim.Scenario", None, "diffdrive.sim.scenario.Scenario"),
        ("diffdrive.sim.simulate_batch", None, "diffdrive.sim.simulate.simulate_batch"),
        ("diffdrive.sim.Trajectory.animate", None, "diffdrive.sim.trajectory.Trajectory.animate"),
        ("diffdrive.law.Observation", None, "diffdrive.law.Observation"),
        # relative to the module whose docstring names it
        ("Trajectory", "diffdrive.sim.simulate", "diffdrive.sim.trajectory.Trajectory"),
        (
            "BOUNDARY_MODES",
            "diffdrive.behaviours.boundary",
            "diffdrive.behaviours.boundary.BOUNDARY_MODES",
        ),
        # modules, and other projects' names (not linked, but they exist)
        ("diffdrive.estimation", None, "diffdrive.estimation"),
        ("numpy.ndarray", None, "numpy.ndarray"),
    ],
)
def test_a_name_that_exists_is_found_where_it_is_defined(target, module, documented):
    assert refs.documented_name(target, module) == documented


@pytest.mark.parametrize(
    ("target", "module"),
    [
        ("diffdrive.sim.Scenaro", None),  # a typo
        ("diffdrive.controllers.base.make_controller", None),  # it lives in diffdrive.registry
        ("Controller", "diffdrive.controllers.base"),
        ("pack", "diffdrive.law"),
        ("diffdrive.nothing.here", None),
        (".leading", None),
    ],
)
def test_a_name_that_does_not_exist_stays_unresolved(target, module):
    assert refs.documented_name(target, module) is None

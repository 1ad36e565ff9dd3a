"""Shared fixtures: headless matplotlib and small scenarios."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

# the coverage-guided fuzzer (make fuzz) needs atheris, an optional extra: not a test module
collect_ignore_glob = ["fuzz/*.py"]


@pytest.fixture
def cartesian():
    from diffdrive.controllers import make_controller

    return make_controller("cartesian", k_s=0.4, k_theta=0.5)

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


def _assert_same_trajectory(a, b) -> None:
    """Two trajectories agree field by field, arrays bit for bit (shape and dtype too)."""
    import dataclasses

    import numpy as np

    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            assert isinstance(x, np.ndarray), f.name
            assert isinstance(y, np.ndarray), f.name
            assert x.shape == y.shape, f.name
            assert x.dtype == y.dtype, f.name
            assert np.array_equal(x, y, equal_nan=True), f.name
        else:
            assert x == y, f.name


@pytest.fixture
def same_trajectory():
    """``same_trajectory(a, b)`` asserts that two runs gave the same trajectory bit for bit."""
    return _assert_same_trajectory

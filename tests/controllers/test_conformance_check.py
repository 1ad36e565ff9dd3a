import math

import numpy as np
import pytest

from diffdrive.controllers import conformance, make_controller, registered
from diffdrive.controllers.conformance import ConformanceError, check_controller, check_registered
from diffdrive.law import Command

MINE = ("posture", "astolfi", "path", "pure_pursuit", "cruise")
SQUARE = [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]


def test_every_registered_controller_conforms():
    names = check_registered()
    assert set(names) == set(registered())
    assert set(MINE) <= set(names)


@pytest.mark.parametrize("name", MINE)
def test_limits_hold_over_the_grid_and_runs(name):
    extra = {"waypoints": SQUARE} if name in {"path", "pure_pursuit"} else {}
    check_controller(name, v_max=0.05, omega_max=0.3, stop_radius=0.02, **extra)


class _Broken:
    """Wraps a real controller and breaks one rule."""

    calls = 0
    observes = True

    def __init__(self, inner, how):
        self.inner, self.how = inner, how
        self.config, self.params, self.state = inner.config, inner.params, inner.state
        self.law = inner.law

    def reset(self):
        self.inner.reset()
        if self.how == "reset":
            self.state[0] = 1.0

    def __call__(self, obs):
        v, om, mode = self.inner(obs)
        if self.how == "limit":
            return Command(2.0 * self.config.v_max, om, mode)
        if self.how == "nan" and obs.pose[0] == 0.0 and obs.pose[1] == 0.0:
            return Command(math.nan, om, mode)
        if self.how == "nondeterministic":
            type(self).calls += 1
            return Command(v, om + 1e-12 * type(self).calls, mode)
        return Command(v, om, mode)


@pytest.mark.parametrize(
    ("how", "message"),
    [
        ("limit", "exceeds v_max"),
        ("nan", "non-finite command"),
        ("reset", "all-zero state"),
        ("nondeterministic", "differs"),
    ],
)
def test_the_check_catches_broken_controllers(monkeypatch, how, message):
    def broken(name, **params):
        return _Broken(make_controller(name, **params), how)

    monkeypatch.setattr(conformance, "make_controller", broken)
    with pytest.raises(ConformanceError, match=message):
        check_controller("posture", v_max=0.1)


def test_packed_params_are_flat_float64_without_nan():
    for name in MINE:
        extra = {"waypoints": SQUARE} if name in {"path", "pure_pursuit"} else {}
        p = make_controller(name, **extra).params
        assert p.ndim == 1
        assert p.dtype == np.float64
        assert not np.isnan(p).any()

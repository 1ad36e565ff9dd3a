"""The C tracking law (firmware.tracking) against the Python law it mirrors."""

import math

import numpy as np
import pytest

from diffdrive.law import Observation
from diffdrive.registry import make_controller
from diffdrive.sim import Scenario, SimConfig, simulate

PARAMS = {
    "circle": {"reference": "circle", "speed": 0.1, "size": 0.5, "k_y": 9.0, "k_theta": 6.0},
    "eight": {"reference": "eight", "speed": 0.1, "size": 0.6, "center_x": 0.2, "k_x": 2.0},
    "line": {"reference": "line", "speed": 0.15, "center_y": -0.3, "v_max": 0.2},
}


@pytest.mark.parametrize("ref", list(PARAMS))
def test_commands_match_the_python_law_open_loop(fw, ref):
    c = make_controller("firmware.tracking", **PARAMS[ref])
    py = make_controller("tracking", **PARAMS[ref])
    rng = np.random.default_rng(5)
    for _ in range(300):
        t = float(rng.uniform(0.0, 60.0))
        pose = rng.uniform([-1.0, -1.0, -math.pi], [1.0, 1.0, math.pi])
        obs = Observation(t, 0.01, pose, np.array([9.0, 9.0]), None)
        vc, wc, _ = c(obs)
        vp, wp, _ = py(obs)
        # single precision against double: the reference's phase w t is O(10) rad at 60 s
        assert vc == pytest.approx(vp, rel=1e-4, abs=1e-4)
        assert wc == pytest.approx(wp, rel=1e-4, abs=1e-4)


@pytest.mark.parametrize("ref", ["circle", "eight"])
def test_closed_loop_c_and_python_stay_within_a_millimetre(fw, ref):
    sim = SimConfig(dt=0.01, duration=40.0, stop_at_goal=False)
    runs = []
    for name in ("tracking", "firmware.tracking"):
        sc = Scenario(make_controller(name, **PARAMS[ref]), start=(0.0, -0.55, 0.0), sim=sim)
        runs.append(simulate(sc.replace(goal=(9.0, 9.0))))
    gap = np.max(np.hypot(*(runs[0].pose[:, :2] - runs[1].pose[:, :2]).T))
    assert gap < 1e-3

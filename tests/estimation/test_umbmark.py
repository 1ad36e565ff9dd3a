"""UMBmark on simulated robots with injected wheel-diameter and separation errors.

Injected: the true left and right radii ``R (1 -+ e_d / 2)`` (mean diameter unchanged, as
UMBmark cannot see the mean: a scaled square still closes) and the true separation
``L (1 + e_b)``. The odometry and the driver use the nominal ``R`` and ``L``. The expected
answer is worked out from the injection: ``E_d = D_R / D_L = (1 + e_d/2) / (1 - e_d/2)``,
``E_b = 1 + e_b``. Encoders are fine (2000 ticks per revolution, quadrature), so what is
left is the calibration's own error.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from diffdrive.cli import main
from diffdrive.estimation.umbmark import SquareDriver, SquareRun, load_square_run, umbmark
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller
from diffdrive.robot import Robot
from diffdrive.sim.config import Faults, SimConfig
from diffdrive.sim.scenario import Scenario
from diffdrive.sim.simulate import simulate


def _scenario(controller, e_d: float, e_b: float, goal: tuple[float, ...] = (5.0, 5.0)) -> Scenario:
    return Scenario(
        controller,
        start=(0.0, 0.0, 0.0),
        goal=goal,
        robot=Robot(ticks_per_rev=2000, encoder="quadrature"),
        sim=SimConfig(
            dt=0.001,
            duration=60.0,
            control_period=0.01,
            feedback="odometry",
            heading_tolerance=0.3,
            stop_at_goal=len(goal) == 3,
        ),
        faults=Faults(wheel_radius_error=(-e_d / 2, e_d / 2), wheel_separation_error=e_b),
    )


def _runs(e_d: float, e_b: float) -> list[SquareRun]:
    out = []
    for d in ("cw", "ccw"):
        tr = simulate(_scenario(SquareDriver(1.0, d, speed=0.1, turn_rate=0.5), e_d, e_b))
        out.append(SquareRun(np.asarray(tr.pose_odom), tr.final_pose[:2], d))
    return out


def _expected(e_d: float, e_b: float) -> tuple[float, float]:
    return (1 + e_d / 2) / (1 - e_d / 2), 1 + e_b


@pytest.mark.slow
@pytest.mark.parametrize(
    ("e_d", "e_b"), [(0.01, 0.0), (0.0, 0.01), (0.03, -0.02), (0.05, 0.05), (-0.05, -0.03)]
)
def test_recovers_injected_errors_within_0_2_percent(e_d: float, e_b: float) -> None:
    cal = umbmark(_runs(e_d, e_b), side=1.0)
    ed, eb = _expected(e_d, e_b)
    assert cal.diameter_ratio == pytest.approx(ed, rel=0.002)
    assert cal.separation_factor == pytest.approx(eb, rel=0.002)
    assert cal.max_error_after < 0.1 * cal.max_error_before


@pytest.mark.slow
def test_first_order_closed_form_for_small_errors() -> None:
    # 0.5 % each: the paper's small-error formulas are good to about a tenth of a percent
    # (the diameter error leaks into the turn error at second order)
    cal = umbmark(_runs(0.005, 0.005), side=1.0)
    ed, eb = _expected(0.005, 0.005)
    assert cal.first_order[0] == pytest.approx(ed, abs=1e-3)
    assert cal.first_order[1] == pytest.approx(eb, abs=1e-3)
    # the signs of the clusters: a longer right wheel curves legs left; ccw and cw differ
    assert cal.beta > 0


@pytest.mark.slow
def test_calibrate_command_on_csv_runs_with_a_corner_cutting_controller(tmp_path: Path) -> None:
    # the path controller rounds the corners (look-ahead 0.1 m): the refined fit does not
    # assume stop-and-turn, so the answer holds
    e_d, e_b = 0.02, -0.03
    files = []
    for d, sign in (("cw", -1), ("ccw", 1)):
        corners = [[1.0, 0.0], [1.0, sign * 1.0], [0.0, sign * 1.0], [0.0, 0.0]]
        ctrl = make_controller("path", waypoints=corners, lookahead=0.1, k_s=0.2, k_theta=1.0)
        # the goal is the start reached heading back along the last side: the end of the lap
        tr = simulate(_scenario(ctrl, e_d, e_b, goal=(0.0, 0.0, -sign * math.pi / 2)))
        files.append(str(tr.to_csv(tmp_path / f"{d}.csv")))
    out = tmp_path / "cal.json"
    assert main(["calibrate", *files, "--json", "--out", str(out)]) == 0
    got = json.loads(out.read_text())
    ed, eb = _expected(e_d, e_b)
    assert got["diameter_ratio"] == pytest.approx(ed, rel=0.002)
    assert got["separation_factor"] == pytest.approx(eb, rel=0.002)
    assert got["runs"] == {"cw": 1, "ccw": 1}


def test_bad_input_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x\n0,0\n1,1\n")
    assert main(["calibrate", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "missing column" in err
    assert len(err.strip().splitlines()) == 1
    assert main(["calibrate", str(tmp_path / "none.csv")]) == 2
    run = SquareRun(np.zeros((3, 3)), (0.0, 0.0), "cw")
    with pytest.raises(ParameterError, match="counter-clockwise"):
        umbmark([run])
    with pytest.raises(ParameterError, match="direction"):
        SquareDriver(1.0, "left")  # type: ignore[arg-type]
    straight = tmp_path / "straight.csv"
    straight.write_text(
        "t,x,y,theta,x_odom,y_odom,theta_odom\n0,0,0,0,0,0,0\n1,1,0,0,1,0,0\n2,2,0,0,2,0,0\n"
    )
    with pytest.raises(ParameterError, match="not a square lap"):
        load_square_run(straight)

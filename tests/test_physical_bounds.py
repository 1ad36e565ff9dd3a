"""The plant step is bounded by what the model resolves, with an error naming the bound."""

from __future__ import annotations

import re

import numpy as np
import pytest

from diffdrive.cli import main
from diffdrive.controllers import ParameterError, make_controller
from diffdrive.motors import MotorParams
from diffdrive.robot import Robot
from diffdrive.scenarios import list_packaged, load_scenarios
from diffdrive.sim import Scenario, SimConfig

# A fast small motor: L = 1 mH, R = 2 ohm, J = 2e-5, B = 1e-5, k_t = k_b = 0.05. Its slow
# pole is near -(B/J + k^2/(R J)) = -(0.5 + 62.5) rad/s: tau about 16 ms.
MOTOR = MotorParams(k_t=0.05, k_b=0.05, inductance=1e-3, resistance=2.0, inertia=2e-5, damping=1e-5)


def _tau_by_hand() -> float:
    """Slowest root of (L s + R)(J s + B) + k_t k_b = 0, as a time constant [s]."""
    den = np.polyadd(np.polymul([1e-3, 2.0], [2e-5, 1e-5]), [0.05 * 0.05])
    return float(max(-1.0 / r.real for r in np.roots(den)))


def test_sim_step_at_most_the_firmware_period() -> None:
    SimConfig(dt=0.1)  # the bound itself is allowed
    with pytest.raises(ParameterError, match=r"dt = 10 s .* 0\.1 s") as exc:
        SimConfig(dt=10.0)
    assert exc.value.field == "dt"


def test_sim_step_at_most_the_control_period() -> None:
    with pytest.raises(ParameterError, match=r"must not exceed control_period \(0\.005 s\)"):
        SimConfig(dt=0.01, control_period=0.005)


def test_mechanical_time_constant_is_the_hand_worked_root() -> None:
    r = Robot(model="dynamic", motor=MOTOR)
    tau = _tau_by_hand()
    assert r.mechanical_time_constant == pytest.approx(tau, rel=1e-9)
    assert r.max_dt == pytest.approx(tau / 10.0, rel=1e-9)
    # Table 3.1: poles -1.0101 and -999.99 (inner_loop's docstring), so tau ~ 0.990 s
    assert Robot(model="dynamic").mechanical_time_constant == pytest.approx(0.990, abs=1e-3)


def test_dynamic_step_bounded_by_the_motor() -> None:
    tau = _tau_by_hand()  # about 16 ms for this motor
    law = make_controller("cartesian", k_s=0.3, k_theta=0.5)
    dyn = Robot(model="dynamic", motor=MOTOR)
    # dt = 1 ms is 0.065 tau: fine; 2 ms is 0.13 tau: more than a tenth of it
    assert 1e-3 < tau / 10.0 < 2e-3
    Scenario(law, robot=dyn, sim=SimConfig(dt=1e-3))
    bound = re.escape(f"at most {tau / 10.0:.3g} s, the motor's mechanical")
    with pytest.raises(ParameterError, match=bound):
        Scenario(law, robot=dyn, sim=SimConfig(dt=2e-3))
    # the kinematic model has no motor to resolve
    Scenario(law, robot=Robot(model="kinematic", motor=MOTOR), sim=SimConfig(dt=2e-3))


def test_cli_refuses_a_long_step(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "go-to-point", "--set", "simulation.dt=10"]) == 2
    err = capsys.readouterr().err
    assert "0.1 s" in err
    assert "Traceback" not in err


@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # sweeps cross the stability region
def test_every_packaged_scenario_is_within_the_bounds() -> None:
    for name in list_packaged():
        assert load_scenarios(name), name

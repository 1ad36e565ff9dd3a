import math
import textwrap

import pytest

from diffdrive.scenarios import ScenarioError, list_packaged, load_scenario
from diffdrive.sim import simulate

GOOD = """\
name: my-run
robot:
  wheel_radius: 0.02
  wheel_separation: 0.1
  model: dynamic
  ticks_per_rev: 40
  motor: {supply_voltage: 5.0}
start: [0.0, 0.0, 0.5]
goal: [1.0, 0.5]
controller: {type: cartesian, k_s: 0.3, k_theta: 0.6, v_max: 0.1}
simulation:
  dt: 0.002
  duration: 50.0
  seed: 4
  control_period: 0.1
  faults: {slip: 0.05, wheel_radius_error: [0.01, -0.01]}
obstacles: []
"""


def write(tmp_path, text, name="s.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return str(path)


def test_good_file_sets_every_field(tmp_path):
    sc = load_scenario(write(tmp_path, GOOD))
    assert sc.name == "my-run"
    assert sc.robot.model == "dynamic"
    assert sc.robot.ticks_per_rev == 40
    assert sc.robot.motor.supply_voltage == 5.0
    assert sc.start == (0.0, 0.0, 0.5)
    assert sc.controller.config.v_max == 0.1
    assert sc.sim.control_every == 50
    assert sc.faults.slip == 0.05
    assert sc.faults.wheel_radius_error == (0.01, -0.01)


def test_packaged_default_scenario_reaches_the_goal():
    assert "go-to-point" in list_packaged()
    tr = simulate(load_scenario("go-to-point"))
    assert tr.reached_goal


def test_overrides(tmp_path):
    sc = load_scenario(
        write(tmp_path, GOOD), ["controller.k_s=0.2", "simulation.seed=9", "goal=[2, 2, 1.5]"]
    )
    assert sc.controller.config.k_s == 0.2
    assert sc.sim.seed == 9
    assert sc.goal == (2.0, 2.0, 1.5)


@pytest.mark.parametrize(
    ("change", "fragments"),
    [
        (
            (
                "controller: {type: cartesian, k_s: 0.3, k_theta: 0.6, v_max: 0.1}",
                "controller: {type: cartesian, ks: 0.3}",
            ),
            ["controller.ks", "did you mean 'k_s'"],
        ),
        (("obstacles: []", "obstacle: []"), ["obstacle", "did you mean 'obstacles'"]),
        (("  model: dynamic", "  model: dynamik"), ["robot.model", "'dynamik'", "'dynamic'"]),
        (("  dt: 0.002", "  dt: 0"), ["simulation.dt", "> 0"]),
        (("  dt: 0.002", "  dt: -0.1"), ["simulation.dt"]),
        (("  duration: 50.0", "  duration: 0.001"), ["simulation", "duration"]),
        (("  seed: 4", "  seed: 1.5"), ["simulation.seed", "integer"]),
        (("  wheel_radius: 0.02", "  wheel_radius: -0.02"), ["robot.wheel_radius", "> 0"]),
        (("  wheel_radius: 0.02", "  wheel_radius: .nan"), ["robot.wheel_radius", "finite"]),
        (("  wheel_radius: 0.02", "  wheel_radius: fast"), ["robot.wheel_radius", "a number"]),
        (("goal: [1.0, 0.5]", "goal: [1.0, .inf]"), ["goal[1]", "finite"]),
        (("goal: [1.0, 0.5]", "goal: [1.0]"), ["goal", "2 or 3"]),
        (("start: [0.0, 0.0, 0.5]", "start: [0, 0]"), ["start", "3"]),
        (("{slip: 0.05,", "{slipp: 0.05,"), ["simulation.faults.slipp", "did you mean 'slip'"]),
        (("type: cartesian,", "type: cartesain,"), ["controller.type", "did you mean 'cartesian'"]),
        (("  control_period: 0.1", "  control_period: 0.0031"), ["control_period", "whole"]),
        (
            ("motor: {supply_voltage: 5.0}", "motor: {supply: 5.0}"),
            ["robot.motor.supply", "did you mean"],
        ),
    ],
)
def test_bad_values_name_file_key_value_and_fix(tmp_path, change, fragments):
    old, new = change
    assert old in GOOD
    path = write(tmp_path, GOOD.replace(old, new))
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    msg = str(err.value)
    assert msg.startswith(path)
    for fragment in fragments:
        assert fragment in msg, msg


def test_duplicate_keys_are_rejected(tmp_path):
    path = write(tmp_path, GOOD + "name: again\n")
    with pytest.raises(ScenarioError, match=r"line 18: key 'name' appears twice"):
        load_scenario(path)


def test_yaml_syntax_error_names_the_line(tmp_path):
    path = write(tmp_path, "name: x\ncontroller: {type: cartesian\n")
    with pytest.raises(ScenarioError, match="not valid YAML"):
        load_scenario(path)


def test_not_a_mapping(tmp_path):
    with pytest.raises(ScenarioError, match="mapping"):
        load_scenario(write(tmp_path, "- 1\n- 2\n"))


def test_missing_controller(tmp_path):
    with pytest.raises(ScenarioError, match="controller: missing"):
        load_scenario(write(tmp_path, "name: x\n"))


def test_unknown_scenario_name_suggests():
    with pytest.raises(ScenarioError, match="did you mean 'go-to-point'"):
        load_scenario("go-to-pont")


def test_missing_file():
    with pytest.raises(ScenarioError, match="no such file"):
        load_scenario("/nonexistent/run.yaml")


def test_bad_override_syntax(tmp_path):
    with pytest.raises(ScenarioError, match=r"key\.path=value"):
        load_scenario(write(tmp_path, GOOD), ["controller.k_s"])
    with pytest.raises(ScenarioError, match="did you mean 'k_s'"):
        load_scenario(write(tmp_path, GOOD), ["controller.k_z=1"])


def test_defaults_are_the_thesis_robot(tmp_path):
    sc = load_scenario(write(tmp_path, "controller: {type: constant, v: 0.1}\n"))
    assert sc.robot.wheel_radius == 0.019
    assert sc.robot.wheel_separation == 0.099
    assert sc.robot.ticks_per_rev == 20
    assert sc.name == "s"
    assert math.isinf(sc.controller.config.omega) is False


def test_wheel_loop_types(tmp_path):
    base = "controller: {type: constant, v: 0.1}\nrobot:\n  model: dynamic\n"
    sc = load_scenario(write(tmp_path, base + "  wheel_loop: {type: firmware_pi, kp: 40}\n"))
    assert sc.robot.wheel_loop.kp == 40
    assert sc.robot.wheel_loop.signed is False  # single-channel encoders by default
    sc = load_scenario(
        write(tmp_path, base + "  encoder: quadrature\n  wheel_loop: {type: firmware_pi}\n")
    )
    assert sc.robot.wheel_loop.signed is True
    sc = load_scenario(write(tmp_path, base + "  wheel_loop: {type: continuous_pi, g: 5, z: 5}\n"))
    assert (sc.robot.wheel_loop.g, sc.robot.wheel_loop.z) == (5.0, 5.0)
    assert (
        load_scenario(write(tmp_path, base + "  wheel_loop: {type: p}\n")).robot.wheel_loop is None
    )
    with pytest.raises(ScenarioError, match="did you mean 'firmware_pi'"):
        load_scenario(write(tmp_path, base + "  wheel_loop: {type: firmware_p}\n"))
    with pytest.raises(ScenarioError, match=r"robot\.wheel_loop\.kq"):
        load_scenario(write(tmp_path, base + "  wheel_loop: {type: firmware_pi, kq: 1}\n"))


def test_sweep_expands_and_overrides_pick_one(tmp_path):
    from diffdrive.scenarios import load_scenarios

    text = GOOD + "sweep:\n  controller.k_s: [0.1, 0.2]\n  simulation.seed: [1, 2, 3]\n"
    path = write(tmp_path, text)
    scs = load_scenarios(path)
    assert len(scs) == 6  # the cartesian product, first key slowest
    assert [sc.controller.config.k_s for sc in scs] == [0.1, 0.1, 0.1, 0.2, 0.2, 0.2]
    assert [sc.sim.seed for sc in scs] == [1, 2, 3, 1, 2, 3]
    assert scs[4].name == "my-run[k_s=0.2, seed=2]"
    picked = load_scenarios(path, ["controller.k_s=0.3"])
    assert len(picked) == 3
    assert {sc.controller.config.k_s for sc in picked} == {0.3}
    one = load_scenario(path, ["controller.k_s=0.3", "simulation.seed=7"])
    assert one.sim.seed == 7
    with pytest.raises(ScenarioError, match="a sweep of 6 runs"):
        load_scenario(path)


def test_bad_sweep(tmp_path):
    with pytest.raises(ScenarioError, match=r"sweep\.controller\.k_s: expected a non-empty list"):
        load_scenario(write(tmp_path, GOOD + "sweep:\n  controller.k_s: 0.1\n"))
    with pytest.raises(ScenarioError, match="did you mean 'k_s'"):
        load_scenario(write(tmp_path, GOOD + "sweep:\n  controller.k_z: [0.1, 0.2]\n"), [])


def test_exponent_numbers_without_a_dot_are_numbers(tmp_path):
    # YAML 1.1 reads 1e-3 as text; the loader takes it as the number it plainly is
    sc = load_scenario(write(tmp_path, GOOD.replace("  dt: 0.002", "  dt: 2e-3")))
    assert sc.sim.dt == 0.002
    with pytest.raises(ScenarioError, match=r"simulation\.dt: got '2e-3x'"):
        load_scenario(write(tmp_path, GOOD.replace("  dt: 0.002", "  dt: 2e-3x")))


def test_too_many_steps_or_sensors_are_errors_with_the_key(tmp_path):
    with pytest.raises(ScenarioError, match=r"simulation\.duration: .*plant steps"):
        load_scenario(write(tmp_path, GOOD.replace("  duration: 50.0", "  duration: 1.0e9")))
    text = GOOD + "sensors: [{type: ring, count: 300000}]\n"
    msg = r"sensors\[0\]\.count: 300,000 sensors in all .*262,176"
    with pytest.raises(ScenarioError, match=msg):
        load_scenario(write(tmp_path, text))
    # a 360-beam lidar is fine
    lidar = "sensors: [{type: ring, count: 360, sensor: {type: ultrasonic, rays: 1}}]\n"
    assert len(load_scenario(write(tmp_path, GOOD + lidar)).sensors[0].mounts()) == 360

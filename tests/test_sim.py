import math

import numpy as np
import pytest

from diffdrive.controllers import ParameterError, make_controller
from diffdrive.law import command
from diffdrive.robot import Robot
from diffdrive.sim import Faults, Scenario, SimConfig, simulate, simulate_batch


def constant(v, omega):
    return make_controller("constant", v=v, omega=omega)


def test_constant_twist_drives_the_exact_circle():
    # v / omega = 0.5 m; after pi / omega seconds the robot is at the top of the circle
    v, omega = 0.1, 0.2
    sc = Scenario(
        constant(v, omega),
        goal=(10.0, 10.0),
        robot=Robot(encoder="quadrature"),
        sim=SimConfig(duration=math.pi / omega, integrator="arc", dt=0.001),
    )
    tr = simulate(sc)
    x, y, th = tr.final_pose
    t_end = tr.time[-1]
    assert t_end == pytest.approx(math.pi / omega, abs=1e-3)
    # compare with the circle at the time actually reached (whole steps)
    assert (x, y, th) == pytest.approx(
        (0.5 * math.sin(omega * t_end), 0.5 * (1 - math.cos(omega * t_end)), omega * t_end),
        abs=1e-9,
    )
    assert tr.path_length == pytest.approx(v * t_end, rel=1e-6)
    assert tr.status == "timeout"
    assert not tr.reached_goal


def test_default_scenario_reaches_the_goal(cartesian):
    tr = simulate(Scenario(cartesian, goal=(1.0, 1.0)))
    assert tr.status == "goal"
    assert tr.reached_goal
    assert tr.final_distance <= 0.01
    assert 0 < tr.time_to_goal < 100
    assert tr.path_length >= math.sqrt(2) - 0.01


def test_same_seed_same_bits_different_seed_differs(cartesian):
    faults = Faults(slip=0.1, missed_tick_prob=0.05)
    sc = Scenario(cartesian, sim=SimConfig(seed=11, feedback="odometry"), faults=faults)
    a, b = simulate(sc), simulate(sc)
    assert np.array_equal(a.to_array(), b.to_array())
    c = simulate(sc.replace(sim=SimConfig(seed=12, feedback="odometry")))
    assert not np.array_equal(a.to_array(), c.to_array())


def test_batch_equals_single_runs_bit_for_bit():
    scs = []
    for i, (ks, kt) in enumerate([(0.1, 0.4), (0.3, 0.4), (0.5, 0.9), (0.2, 2.0)]):
        scs.append(
            Scenario(
                make_controller("cartesian", k_s=ks, k_theta=kt),
                start=(0.1 * i, -0.2 * i, 0.5 * i),
                goal=(1.0, 1.0),
                robot=Robot(model="dynamic" if i % 2 else "kinematic"),
                sim=SimConfig(seed=i, duration=30.0, feedback="odometry"),
                faults=Faults(slip=0.02 * i, missed_tick_prob=0.01 * i),
            )
        )
    batch = simulate_batch(scs)
    for sc, tb in zip(scs, batch, strict=True):
        ts = simulate(sc)
        assert np.array_equal(tb.to_array(), ts.to_array())
        assert tb.final_pose == ts.final_pose
        assert tb.summary() == ts.summary()


def test_batch_rejects_mixed_timing_and_python_controllers(cartesian):
    a = Scenario(cartesian)
    with pytest.raises(ParameterError, match="dt"):
        simulate_batch([a, a.replace(sim=SimConfig(dt=0.002))])
    with pytest.raises(ParameterError, match="Python controller"):
        simulate_batch([a, a.replace(controller=lambda t, p, g: (0.0, 0.0))])


def test_batch_rejects_other_sensors_or_obstacles_and_takes_equal_ones(cartesian):
    from diffdrive.sensors import SharpGP2Y0A02, Ultrasonic

    wall = ({"segment": [[0.5, -1.0], [0.5, -0.5]]},)
    a = Scenario(cartesian, obstacles=wall, sensors=(SharpGP2Y0A02(),))
    # the same world object, other sensors: the batch would sense with scenario 0's
    with pytest.raises(ParameterError, match=r"scenario 1 .* other sensors"):
        simulate_batch([a, a.replace(sensors=(Ultrasonic(),))], record=False)
    with pytest.raises(ParameterError, match=r"scenario 2 .* other obstacles"):
        simulate_batch(
            [a, a, a.replace(obstacles=({"circle": {"center": [0.5, 0.5], "radius": 0.1}},))]
        )
    # equal obstacles and sensors built apart (other objects) make one batch
    b = Scenario(cartesian, obstacles=wall, sensors=(SharpGP2Y0A02(),), sim=SimConfig(duration=1.0))
    c = Scenario(cartesian, obstacles=wall, sensors=(SharpGP2Y0A02(),), sim=SimConfig(duration=1.0))
    assert b.world is not c.world
    out = simulate_batch([b, c], record=False)
    assert out[0].final_pose == out[1].final_pose == simulate(b, record=False).final_pose


def test_python_controller_gives_the_same_bits_as_the_builtin(cartesian):
    sc = Scenario(cartesian, sim=SimConfig(seed=5, control_period=0.01), faults=Faults(slip=0.05))
    ref = simulate(sc)

    def law(t, pose, goal):
        return command(cartesian, t, pose, goal, 0.01)[:2]

    got = simulate(sc.replace(controller=law))
    assert np.array_equal(ref.to_array(), got.to_array())


def test_python_controller_sees_time_pose_and_goal():
    seen = []

    def law(t, pose, goal):
        seen.append((t, pose.copy(), goal.copy()))
        return 0.1, 0.0

    simulate(Scenario(law, goal=(2.0, 0.0), sim=SimConfig(duration=0.05, control_period=0.01)))
    assert [round(s[0], 9) for s in seen] == [0.0, 0.01, 0.02, 0.03, 0.04]
    assert seen[-1][1][0] == pytest.approx(0.004)  # 0.1 m/s for 40 ms, true pose fed back
    assert list(seen[0][2]) == [2.0, 0.0]


def test_bad_python_controller_output_is_a_clear_error():
    with pytest.raises(ParameterError, match=r"\(v, omega\)"):
        simulate(Scenario(lambda t, p, g: None, sim=SimConfig(duration=0.1)))


def test_non_finite_command_ends_the_run_as_invalid():
    tr = simulate(Scenario(lambda t, p, g: (math.nan, 0.0), sim=SimConfig(duration=1.0)))
    assert tr.status == "invalid"
    assert tr.time[-1] < 0.01


def test_zero_order_hold_between_control_samples(cartesian):
    sc = Scenario(cartesian, sim=SimConfig(control_period=0.1, record_dt=0.001, duration=2.0))
    tr = simulate(sc)
    cmd = tr.command[:-1]
    # recorded every plant step: the command changes only at multiples of 100 steps
    changes = np.nonzero(np.any(np.diff(cmd, axis=0) != 0, axis=1))[0] + 1
    assert len(changes) > 5
    assert np.all(np.round(tr.time[changes] / 0.1, 6) % 1 == 0)


def test_control_period_must_be_whole_steps():
    with pytest.raises(ParameterError, match="whole number"):
        SimConfig(dt=0.001, control_period=0.0015)


def test_dynamic_model_follows_a_speed_step():
    # feed-forward + P loop: the wheel settles on its reference (5 cm/s) within PWM resolution,
    # with the mechanical lag of about 1 s: after 0.3 s it is still clearly below
    v = 0.05
    sc = Scenario(
        constant(v, 0.0),
        goal=(10.0, 0.0),
        robot=Robot(model="dynamic"),
        sim=SimConfig(duration=8.0, record_dt=0.001),
    )
    tr = simulate(sc)
    ref = v / 0.019
    assert tr.wheel_speed[-1] == pytest.approx([ref, ref], rel=0.01)
    i = np.searchsorted(tr.time, 0.3)
    assert tr.wheel_speed[i, 0] < 0.9 * ref
    assert np.all(np.abs(tr.pwm) <= 255)


def test_dynamic_model_saturates_at_the_supply():
    # 1 m/s needs 52.6 rad/s; the motor reaches at most 6 V x 0.99 = 5.94 rad/s
    sc = Scenario(
        constant(1.0, 0.0),
        goal=(10.0, 0.0),
        robot=Robot(model="dynamic"),
        sim=SimConfig(duration=10.0),
    )
    tr = simulate(sc)
    assert np.all(tr.pwm[1:] == 255)
    assert tr.wheel_speed[-1, 0] == pytest.approx(
        6.0 * 0.01 / 0.0101 * (1 - math.exp(-10.09)), rel=1e-3
    )


def test_wheel_radius_error_curves_the_true_path_not_the_odometry():
    # right wheel 2 % larger: the true path turns left; odometry (nominal radius) sees straight
    sc = Scenario(
        constant(0.1, 0.0),
        goal=(10.0, 0.0),
        sim=SimConfig(duration=10.0),
        faults=Faults(wheel_radius_error=(0.0, 0.02)),
    )
    tr = simulate(sc)
    assert tr.final_pose[1] > 0.01
    assert tr.final_pose_odom[1] == 0.0
    # the true heading rate is (R_r - R_l) w / L = 0.02 R w / L with w = v / R
    assert tr.final_pose[2] == pytest.approx(0.02 * 0.1 / 0.099 * tr.time[-1], rel=1e-3)


def test_slip_makes_odometry_over_estimate_travel():
    sc = Scenario(
        constant(0.1, 0.0),
        goal=(10.0, 0.0),
        sim=SimConfig(duration=10.0),
        faults=Faults(slip=0.1),
    )
    tr = simulate(sc)
    # mean slip 10 %: the robot covers about 0.9 m, the encoders count about 1 m
    assert tr.final_pose[0] == pytest.approx(0.9, rel=0.01)
    assert tr.final_pose_odom[0] == pytest.approx(1.0, abs=0.01)


def test_missed_ticks_make_odometry_under_estimate_travel():
    sc = Scenario(
        constant(0.1, 0.0),
        goal=(10.0, 0.0),
        sim=SimConfig(duration=20.0),
        faults=Faults(missed_tick_prob=0.2),
    )
    tr = simulate(sc)
    assert tr.final_pose[0] == pytest.approx(2.0, abs=1e-6)
    # 2 m is 335 ticks per wheel; 20 % lost leaves about 268 (binomial sd ~7), so the odometry
    # path is about 1.6 m long (the two wheels lose different ticks, so it also curves)
    odom_length = np.sum(np.hypot(*np.diff(tr.pose_odom[:, :2], axis=0).T))
    assert odom_length == pytest.approx(0.8 * 2.0, abs=0.1)


def test_single_channel_odometry_uses_the_commanded_sign():
    sc = Scenario(constant(-0.1, 0.0), goal=(10.0, 0.0), sim=SimConfig(duration=5.0))
    tr = simulate(sc)
    assert tr.final_pose[0] == pytest.approx(-0.5)
    assert tr.final_pose_odom[0] == pytest.approx(-0.5, abs=2 * 2 * math.pi * 0.019 / 20)


def test_heading_tolerance_is_required_when_the_goal_has_a_heading():
    # the cartesian law ignores the goal heading: with a tight heading tolerance the goal
    # position is reached but the run only ends at the timeout
    sc = Scenario(
        make_controller("cartesian", k_s=0.4, k_theta=0.5, stop_radius=0.005),
        goal=(1.0, 1.0, -math.pi / 2),
        sim=SimConfig(duration=60.0, heading_tolerance=0.01),  # at 0.113 m/s: about 25 s
    )
    tr = simulate(sc)
    assert tr.status == "timeout"
    assert tr.final_distance < 0.01
    free = simulate(sc.replace(sim=SimConfig(duration=60.0)))
    assert free.status == "goal"


def test_stop_at_goal_false_runs_the_whole_duration(cartesian):
    tr = simulate(Scenario(cartesian, sim=SimConfig(duration=40.0, stop_at_goal=False)))
    assert tr.time[-1] == pytest.approx(40.0)
    assert tr.reached_goal
    assert tr.status == "goal"
    assert tr.time_to_goal < 40.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"dt": 0.0}, "dt"),
        ({"dt": -1e-3}, "dt"),
        ({"duration": 1e-4}, "duration"),
        ({"seed": -1}, "seed"),
        ({"integrator": "heun"}, "integrator"),
        ({"goal_tolerance": float("nan")}, "goal_tolerance"),
        ({"feedback": "gps"}, "feedback"),
    ],
)
def test_bad_sim_config(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        SimConfig(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"slip": 1.0}, "slip"),
        ({"missed_tick_prob": -0.1}, "missed_tick_prob"),
        ({"wheel_radius_error": (0.0, -1.0)}, "wheel_radius_error"),
    ],
)
def test_bad_faults(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        Faults(**kwargs)


def test_bad_scenario_fields(cartesian):
    with pytest.raises(ParameterError, match="start"):
        Scenario(cartesian, start=(0.0, 0.0))
    with pytest.raises(ParameterError, match="goal"):
        Scenario(cartesian, goal=(0.0, math.inf))
    with pytest.raises(ParameterError, match="controller"):
        Scenario(42)  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="Scenario"):
        simulate("go-to-point")  # type: ignore[arg-type]


def _step_response(wheel_loop, duration=6.0, control_period=None):
    from diffdrive.controllers.wheel_pi import ContinuousPIConfig, FirmwarePIConfig  # noqa: F401

    sc = Scenario(
        constant(0.05, 0.0),
        goal=(10.0, 0.0),
        robot=Robot(model="dynamic", wheel_loop=wheel_loop, encoder="quadrature"),
        sim=SimConfig(
            duration=duration,
            record_dt=0.001 if control_period is None else None,
            control_period=control_period,
        ),
    )
    return simulate(sc)


def test_firmware_wheel_pi_holds_integer_pwm_between_samples():
    from diffdrive.controllers.wheel_pi import FirmwarePIConfig

    tr = _step_response(FirmwarePIConfig(signed=True), duration=20.0, control_period=0.1)
    pwm = tr.pwm[1:-1]
    assert np.all(pwm == np.round(pwm))
    # 0.05 m/s = 2.63 rad/s = 0.84 ticks per 100 ms sample: the loop settles around it
    assert np.mean(tr.wheel_speed[-50:, 0]) == pytest.approx(0.05 / 0.019, rel=0.15)


def test_single_channel_firmware_pi_cannot_reverse():
    from diffdrive.controllers.wheel_pi import FirmwarePIConfig

    sc = Scenario(
        constant(-0.05, 0.0),
        goal=(10.0, 0.0),
        robot=Robot(model="dynamic", wheel_loop=FirmwarePIConfig(signed=False)),
        sim=SimConfig(duration=5.0, control_period=0.1),
    )
    tr = simulate(sc)
    assert np.all(tr.pwm >= 0)
    assert tr.final_pose[0] == pytest.approx(0.0, abs=1e-9)


def test_continuous_wheel_pi_removes_the_steady_state_error():
    from diffdrive.controllers.wheel_pi import ContinuousPIConfig

    tr = _step_response(ContinuousPIConfig(g=7.5, z=1.0), duration=15.0)
    assert tr.wheel_speed[-1, 0] == pytest.approx(0.05 / 0.019, rel=0.01)


def test_plant_stepper_follows_the_motor_equations_under_constant_pwm():
    # Constant duties 255 and 127 for 3 s on a motor with k_t = k_b = 0.5, R_a = 1 ohm,
    # L_a = 0.1 mH, J = 0.1, B = 0, gear 1 (eqs 3.5-3.8): x = (omega, i),
    # x' = A x + b e_a with A = [[-B/J, k_t/J], [-k_b/L_a, -R_a/L_a]], b = [0, 1/L_a] and
    # e_a = duty / 255 * 6 V. From rest the exact solution is x(t) = x_ss + e^{At} (0 - x_ss),
    # x_ss = -A^-1 b e_a (omega_ss = e_a / k_b when B = 0), and the wheel turns by
    # int_0^T omega = [x_ss T + A^-1 (e^{AT} - I)(0 - x_ss)]_0. The plant steps the motor
    # exactly (zero-order hold), so the speeds at T agree to rounding; the angle is summed
    # per step, so it agrees to within omega * dt / 2 of the integral.
    from scipy.linalg import expm

    from diffdrive.motors import MotorParams
    from diffdrive.sim.stepper import PlantStepper

    motor = MotorParams(k_t=0.5, k_b=0.5, resistance=1.0, inductance=1e-4, inertia=0.1, damping=0.0)
    radius, sep, tpr, duration = 0.02, 0.1, 20, 3.0
    robot = Robot(
        model="dynamic",
        encoder="quadrature",
        wheel_radius=radius,
        wheel_separation=sep,
        ticks_per_rev=tpr,
        motor=motor,
    )
    a = np.array([[0.0, 0.5 / 0.1], [-0.5 / 1e-4, -1.0 / 1e-4]])
    b = np.array([0.0, 1.0 / 1e-4])
    speed, angle = [], []
    for duty in (255, 127):
        x_ss = -np.linalg.solve(a, b * duty / 255.0 * 6.0)
        speed.append((x_ss + expm(a * duration) @ (-x_ss))[0])
        integral = x_ss * duration + np.linalg.solve(a, (expm(a * duration) - np.eye(2)) @ -x_ss)
        angle.append(integral[0])
    # mechanical time constant J R_a / (k_t k_b) = 0.4 s (the electrical pole is 250x faster):
    # about 6 V / k_b (1 - e^{-T / 0.4 s}) = 12 (1 - e^{-7.5}) rad/s
    assert speed[0] == pytest.approx(12.0 * (1.0 - math.exp(-7.5)), rel=1e-4)
    stepper = PlantStepper(robot, (0.0, 0.0, 0.0))
    edges = np.array([stepper.step(255, 127) for _ in range(3000)])
    assert stepper.time == pytest.approx(duration)
    np.testing.assert_allclose(stepper.wheel_speed, speed, rtol=1e-9)
    # encoder edges: whole ticks of the wheel angle, tpr / (2 pi) per radian
    total = edges.sum(axis=0)
    for side in range(2):
        assert abs(total[side] - math.floor(angle[side] * tpr / (2.0 * math.pi))) <= 1
    # the right wheel is slower: the robot turns right by R (angle_r - angle_l) / L
    heading = radius * (angle[1] - angle[0]) / sep
    assert heading < -1.0
    assert stepper.pose[2] == pytest.approx(heading, abs=radius * 12.0 * 0.001 / sep)
    with pytest.raises(ParameterError, match="dynamic"):
        PlantStepper(Robot(), (0.0, 0.0, 0.0))


def test_a_recording_too_large_for_memory_is_refused(cartesian):
    sc = Scenario(cartesian, sim=SimConfig(duration=2.0e5, record_dt=0.001))
    with pytest.raises(ParameterError, match="record_dt"):
        simulate(sc)
    assert simulate(sc.replace(sim=SimConfig(duration=10.0)), record=False).time.size == 2


def test_continuous_wheel_loop_must_suit_the_plant_step(cartesian):
    from diffdrive.controllers.wheel_pi import ContinuousPIConfig

    robot = Robot(model="dynamic", wheel_loop=ContinuousPIConfig(g=7.5, z=1.0))
    # eq 4.2's filter pole at 100 rad/s cannot run at a 10 ms step: refused when built
    with pytest.raises(ParameterError, match=r"robot\.wheel_loop at the plant step"):
        Scenario(cartesian, robot=robot, sim=SimConfig(dt=0.01))
    assert Scenario(cartesian, robot=robot, sim=SimConfig(dt=0.001)).robot is robot


def test_replacing_obstacles_builds_a_new_world(cartesian):
    # a world is built from the obstacles; a copy with other obstacles must not keep the old one
    sc = Scenario(cartesian, goal=(2.0, 0.0))
    assert sc.world is not None
    assert sc.world.arrays.circles.shape[0] == 0
    one = sc.replace(obstacles=({"circle": {"center": [1.0, 0.5], "radius": 0.2}},))
    assert one.world is not None
    assert one.world.arrays.circles.shape[0] == 1
    assert one.world.arrays.circles[0].tolist() == [1.0, 0.5, 0.2]
    walled = sc.replace(bounds=(-1.0, -1.0, 3.0, 1.0))
    assert walled.world is not None
    assert walled.world.arrays.bounds.tolist() == [-1, -1, 3, 1]
    # and back to free space: the shared empty world, which nothing can write to
    free = one.replace(obstacles=())
    assert free.world is not None
    assert free.world.arrays.circles.shape[0] == 0
    assert not free.world.arrays.segments.flags.writeable


def test_batch_of_shared_defaults_keeps_its_own_parameters(cartesian):
    # robots that share the default configs but not their own: packing is remembered per
    # (robot, sim, faults), so a changed robot must still get its own numbers
    from diffdrive.sim.simulate import pack_params

    a = Scenario(cartesian)
    b = Scenario(cartesian, robot=Robot(wheel_radius=0.05))
    pa, pb = pack_params(a), pack_params(b)
    assert pa is not pack_params(a)  # a fresh array each time: a caller may write to it
    pa[:] = -1.0
    assert pack_params(a)[0] != -1.0
    assert pb.tolist() != pack_params(a).tolist()

"""Analysis of one robot as a scenario describes it: its motor, wheel loop and heading loop.

Where :func:`diffdrive.analysis.report.analyze` reproduces the thesis's Chapter 4 on the
thesis's plant, :func:`analyze_robot` applies the same steps to a given robot:

* **Motor.** The voltage-to-wheel-speed plant of eq 3.15 for ``robot.motor``
  (:func:`diffdrive.motors.motor_transfer_function`), its poles, time constants, DC gain and
  top speed at the supply voltage.
* **Wheel loop.** Whichever loop ``robot.wheel_loop`` selects, closed around that plant:

  - ``None`` (the dynamic model's default): the feed-forward ``r / dc_gain`` plus the
    proportional ``wheel_kp (r - w)`` in volts, ``W/R = P (1/dc + k_p) / (1 + k_p P)``;
    margins of the feedback part ``k_p P``.
  - ``continuous_pi``: eq 4.2, ``K = g (s + z)/s (p/(s + p))^2`` in volts, ``H = PK/(1 + PK)``.
  - ``firmware_pi``: the velocity-form PI on ticks per sample. Its difference equation
    ``u_k = u_{k-1} + K_p (e_k - e_{k-1}) + K_i e_{k-1}`` is ``C(z) = K_p + K_i / (z - 1)``;
    the plant seen at the controller period ``T`` is eq 3.15 from PWM counts
    (``supply / 255`` V each) to ticks per sample (``ticks_per_rev T / 2 pi`` per rad/s),
    discretised with a zero-order hold. The loop is analysed as linear: the PWM limits, the
    one-tick quantisation and the count's averaging over the sample are left out.

  For each: closed-loop step metrics (2 % settling time, overshoot), gain and phase margins.
* **Heading loop.** ``P_theta = H / s`` (eq 4.9; a discrete integrator ``T / (z - 1)`` for
  the firmware loop) under the proportional gains of eqs 4.10-4.12: margins and step metrics.

Non-finite numbers become ``None`` in :func:`diffdrive.analysis.report.analyze_scenario`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..controllers.wheel_pi import ContinuousPIConfig, FirmwarePIConfig
from ..motors import PWM_MAX, motor_transfer_function
from ..params import ParameterError
from ..robot import Robot
from .heading import HEADING_GAINS
from .inner_loop import controller
from .metrics import SETTLING_BAND, step_metrics

__all__ = ["FIRMWARE_PERIOD_S", "analyze_robot", "motor_section", "wheel_loop_system"]

#: Controller period assumed for the firmware loop when the scenario sets none [s].
FIRMWARE_PERIOD_S = 0.1


def _coeffs(tf: Any) -> tuple[list[float], list[float]]:
    return [float(x) for x in np.ravel(tf.num[0][0])], [float(x) for x in np.ravel(tf.den[0][0])]


def _poles(sys: Any) -> list[list[float]]:
    p = np.asarray(sys.poles(), dtype=complex)
    p = p[np.lexsort((p.imag, -p.real))]
    return [[float(x.real), float(x.imag)] for x in p]


def motor_section(robot: Robot) -> dict[str, Any]:
    """Return the robot's motor plant (eq 3.15) and its figures of merit.

    Parameters
    ----------
    robot : Robot
        The robot; its ``motor`` block is used.

    Returns
    -------
    dict
        ``params`` (the motor block); ``numerator`` and ``denominator`` of the wheel-speed
        plant [rad/s per V], highest power first; ``poles_rad_s`` as ``[re, im]``;
        ``time_constants_s`` (``-1/re`` of each real pole, slowest first); ``dc_gain``
        [rad/s per V]; ``top_wheel_speed_rad_s`` and ``top_speed_m_s`` at the supply.
    """
    import control

    m = robot.motor
    tf = motor_transfer_function(m)
    num, den = _coeffs(tf)
    poles = np.asarray(tf.poles(), dtype=complex)
    taus = sorted((-1.0 / float(p.real) for p in poles if p.real < 0), reverse=True)
    dc = float(control.dcgain(tf))
    return {
        "params": dict(m.__dict__),
        "numerator": num,
        "denominator": den,
        "poles_rad_s": _poles(tf),
        "time_constants_s": taus,
        "dc_gain": dc,
        "top_wheel_speed_rad_s": dc * m.supply_voltage,
        "top_speed_m_s": dc * m.supply_voltage * robot.wheel_radius,
    }


def wheel_loop_system(robot: Robot, control_period: float | None = None) -> dict[str, Any]:
    """Return the wheel loop's open and closed loop as ``control`` systems.

    Parameters
    ----------
    robot : Robot
        The robot; ``motor``, ``wheel_loop``, ``wheel_kp`` and ``ticks_per_rev`` are used.
    control_period : float, optional
        The firmware PI's sample time [s] (default :data:`FIRMWARE_PERIOD_S`).

    Returns
    -------
    dict
        ``kind`` (``proportional``, ``continuous_pi`` or ``firmware_pi``), ``open_loop`` (the
        loop gain whose margins are taken), ``closed_loop`` (reference to wheel speed, or to
        ticks per sample for the firmware loop), ``sample_time_s`` (``None`` if continuous)
        and ``gains``.
    """
    import control

    plant = motor_transfer_function(robot.motor)
    wl = robot.wheel_loop
    if isinstance(wl, FirmwarePIConfig):
        t = FIRMWARE_PERIOD_S if control_period is None else float(control_period)
        if not (math.isfinite(t) and t > 0):
            raise ParameterError(f"control_period must be a positive number of seconds, got {t}")
        counts = robot.motor.supply_voltage / PWM_MAX  # volts per PWM count
        ticks = robot.ticks_per_rev * t / (2.0 * math.pi)  # ticks per sample per rad/s
        plant_d = control.sample_system(counts * ticks * plant, t, method="zoh")
        pi = control.tf([wl.kp, wl.ki - wl.kp], [1.0, -1.0], t)
        open_loop = pi * plant_d
        return {
            "kind": "firmware_pi",
            "open_loop": open_loop,
            "closed_loop": control.feedback(open_loop, 1),
            "sample_time_s": t,
            "gains": {"kp": wl.kp, "ki": wl.ki},
        }
    if isinstance(wl, ContinuousPIConfig):
        open_loop = plant * controller(wl.g, wl.z, wl.filter_pole)
        return {
            "kind": "continuous_pi",
            "open_loop": open_loop,
            "closed_loop": control.feedback(open_loop, 1),
            "sample_time_s": None,
            "gains": {"g": wl.g, "z": wl.z, "filter_pole": wl.filter_pole},
        }
    kp = robot.wheel_kp
    dc = robot.motor.dc_gain
    closed = control.feedback(plant, kp) * (1.0 / dc + kp)
    return {
        "kind": "proportional",
        "open_loop": kp * plant,
        "closed_loop": closed,
        "sample_time_s": None,
        "gains": {"wheel_kp": kp, "feed_forward": 1.0 / dc},
    }


def _discrete_step(sys: Any, dt: float) -> dict[str, float]:
    import control

    poles = np.asarray(sys.poles(), dtype=complex)
    keys = ("settling_time_s", "overshoot_pct", "rise_time_s", "peak", "peak_time_s")
    radius = float(np.abs(poles).max()) if poles.size else 0.0
    if radius >= 1.0:
        return {**dict.fromkeys(keys, math.nan), "final_value": math.nan}
    # 15 time constants of the slowest pole, at least 100 samples
    slowest = -math.log(max(radius, 1e-12)) / dt
    n = max(100, min(200_000, int(15.0 / (slowest * dt)) + 1))
    t = np.arange(n) * dt
    info = control.step_info(sys, T=t, SettlingTimeThreshold=SETTLING_BAND)
    return {
        "settling_time_s": float(info["SettlingTime"]),
        "overshoot_pct": float(info["Overshoot"]),
        "rise_time_s": float(info["RiseTime"]),
        "peak": float(info["Peak"]),
        "peak_time_s": float(info["PeakTime"]),
        "final_value": float(info["SteadyStateValue"]),
    }


def _margins(open_loop: Any) -> dict[str, float]:
    import control

    # a discrete loop is judged on its sampled frequency response (the polynomial method
    # is ill-conditioned at the firmware's slow sampling)
    method = "best" if open_loop.isctime() else "frd"
    gm, pm, _sm, wcg, wcp, _wms = control.stability_margins(open_loop, method=method)
    gm = float(gm)
    return {
        "gain_margin": gm,
        "gain_margin_db": float(20.0 * math.log10(gm)) if math.isfinite(gm) and gm > 0 else gm,
        "phase_crossover_rad_s": float(wcg),
        "phase_margin_deg": float(pm),
        "gain_crossover_rad_s": float(wcp),
    }


def _metrics(sys: Any, dt: float | None) -> dict[str, float]:
    return step_metrics(sys) if dt is None else _discrete_step(sys, dt)


def analyze_robot(
    robot: Robot,
    control_period: float | None = None,
    heading_gains: tuple[float, ...] = HEADING_GAINS,
) -> dict[str, Any]:
    """Analyse a robot's motor, wheel loop and heading loop.

    Parameters
    ----------
    robot : Robot
        The robot (a scenario's ``robot``).
    control_period : float, optional
        Controller sample time [s] for the firmware PI (a scenario's
        ``simulation.control_period``); default :data:`FIRMWARE_PERIOD_S`.
    heading_gains : tuple of float
        Proportional heading gains [rad/s per rad] (default: those of eqs 4.10-4.12).

    Returns
    -------
    dict
        ``motor`` (:func:`motor_section`); ``wheel_loop`` with ``kind``, ``gains``,
        ``sample_time_s``, the closed loop's ``numerator``/``denominator``/``poles``,
        margins and step metrics; ``heading_loop``, one entry per gain with margins and step
        metrics. Times in seconds, overshoot in percent, phase in degrees, margins as a
        factor and in dB. Values may be ``inf``/``nan`` (an unstable loop has ``nan``
        metrics).

    Raises
    ------
    ParameterError
        If ``robot`` is not a :class:`~diffdrive.robot.Robot`.
    """
    import control

    if not isinstance(robot, Robot):
        raise ParameterError(f"robot must be a diffdrive Robot, got {type(robot).__name__}")
    loop = wheel_loop_system(robot, control_period)
    dt = loop["sample_time_s"]
    closed = loop["closed_loop"]
    num, den = _coeffs(closed)
    wheel = {
        "kind": loop["kind"],
        "gains": loop["gains"],
        "sample_time_s": dt,
        "closed_loop_numerator": num,
        "closed_loop_denominator": den,
        "closed_loop_poles": _poles(closed),
        "stable": bool(
            np.all(np.abs(closed.poles()) < 1.0)
            if dt is not None
            else np.all(np.real(closed.poles()) < 0.0)
        ),
        **_margins(loop["open_loop"]),
        **_metrics(closed, dt),
    }
    if dt is None:
        integrator = control.tf([1.0], [1.0, 0.0])
    else:
        # ticks per sample of the wheel difference -> heading: the integrator over samples
        integrator = control.tf([dt], [1.0, -1.0], dt)
    p_theta = closed * integrator
    heading = []
    for g in heading_gains:
        heading.append(
            {
                "g": float(g),
                **_margins(g * p_theta),
                **_metrics(control.feedback(g * p_theta, 1), dt),
            }
        )
    return {"motor": motor_section(robot), "wheel_loop": wheel, "heading_loop": heading}

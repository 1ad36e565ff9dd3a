"""The robot's physical description: wheels, encoders, footprint, drive and plant model.

Defaults are the thesis robot in SI units (THESIS-NOTES: R = 1.9 cm, L = 9.9 cm, 20-tick
single-channel encoders, Table 3.1 motors).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

from .controllers.wheel_pi import ContinuousPIConfig, FirmwarePIConfig
from .motors import MotorParams
from .params import ParameterError, check_nonnegative, check_positive

__all__ = ["DT_FACTOR", "PLANT_MODELS", "PlantModel", "Robot"]

PlantModel = Literal["kinematic", "dynamic"]
#: Plant model names and the integer codes the compiled kernels use.
PLANT_MODELS: dict[str, int] = {"kinematic": 0, "dynamic": 1}

#: The dynamic model's plant step must be this many times shorter than the motor's mechanical
#: (slowest) time constant: its wheel loop runs once a step, and a loop sampled at a tenth of
#: the time constant or slower no longer follows the continuous motor. (The electrical pole
#: need not be resolved: the motor is discretised exactly over the step.)
DT_FACTOR = 10.0


@dataclass(frozen=True)
class Robot:
    """A differential-drive robot.

    Attributes
    ----------
    wheel_radius : float
        Wheel radius R [m], > 0 (thesis: 0.019). Odometry and the controllers' wheel map use
        this nominal value; a calibration fault makes the true wheels differ.
    wheel_separation : float
        Distance between the wheels' contact points L [m], > 0 (thesis: 0.099). Too small a
        value makes odometry over-estimate every turn.
    model : {"kinematic", "dynamic"}
        ``kinematic``: the commanded (v, omega) become the wheel speeds at once, each clipped
        to ``max_wheel_speed``.
        ``dynamic``: wheel-speed references go through a proportional wheel loop, PWM and the
        DC motor model, so the wheels lag and saturate.
    ticks_per_rev : int
        Encoder ticks per wheel revolution, >= 1 (thesis: 20). Fewer ticks, coarser odometry.
    encoder : {"single", "quadrature"}
        ``single``: counts without direction (the thesis robot); odometry gives each count
        the direction the wheel is driven in (the sign of its PWM duty, or of its speed
        reference at zero duty). ``quadrature``: signed counts.
    radius : float or None
        Footprint radius for collisions [m], > 0; default half the wheel separation plus 1 cm.
    wheel_kp : float
        Proportional gain of the dynamic model's wheel-speed loop [V per rad/s], >= 0. The
        loop adds a feed-forward ``reference / dc_gain``, so 0 runs it open loop.
    motor : MotorParams
        The drive motors (both the same), Table 3.1 by default.
    wheel_loop : FirmwarePIConfig or ContinuousPIConfig or None
        The dynamic model's wheel-speed loop. ``None``: feed-forward plus ``wheel_kp``.
        ``{type: firmware_pi, kp, ki}``: the firmware's velocity-form PI on ticks per control
        sample, its PWM held between samples (unsigned on single-channel encoders, so the
        wheels never reverse). ``{type: continuous_pi, g, z}``: eq 4.2 discretised at the
        plant step, volts out, limited to the supply.
    max_wheel_speed : float or None
        The kinematic model's wheel-speed limit [rad/s], > 0 (``.inf``: none): each wheel's
        speed is clipped to it, as a motor cannot turn faster than its no-load speed.
        ``None`` (the default): the motor's top speed, ``motor.dc_gain`` times its supply
        voltage (Table 3.1: 5.95 rad/s, 0.113 m/s on 1.9 cm wheels). The dynamic model's
        wheels are limited by the motor model itself and ignore it.
    """

    wheel_radius: float = 0.019
    wheel_separation: float = 0.099
    model: PlantModel = "kinematic"
    ticks_per_rev: int = 20
    encoder: Literal["single", "quadrature"] = "single"
    radius: float | None = None
    wheel_kp: float = 2.0
    motor: MotorParams = field(default_factory=MotorParams)
    wheel_loop: FirmwarePIConfig | ContinuousPIConfig | None = None
    max_wheel_speed: float | None = None

    def __post_init__(self) -> None:
        check_positive(self, "wheel_radius", "wheel_separation")
        check_nonnegative(self, "wheel_kp")
        if self.model not in PLANT_MODELS:
            raise ParameterError(f"model must be one of {sorted(PLANT_MODELS)}, got {self.model!r}")
        if self.encoder not in ("single", "quadrature"):
            raise ParameterError(f"encoder must be 'single' or 'quadrature', got {self.encoder!r}")
        tpr = self.ticks_per_rev
        if isinstance(tpr, bool) or not isinstance(tpr, int) or tpr < 1:
            raise ParameterError(f"ticks_per_rev must be an integer >= 1, got {tpr!r}")
        if self.radius is not None:
            check_positive(self, "radius")
        if not isinstance(self.motor, MotorParams):
            raise ParameterError("motor must be a MotorParams")
        if self.wheel_loop is not None and not isinstance(
            self.wheel_loop, FirmwarePIConfig | ContinuousPIConfig
        ):
            raise ParameterError("wheel_loop must be a FirmwarePIConfig or ContinuousPIConfig")
        if self.max_wheel_speed is not None:
            w = self.max_wheel_speed
            if isinstance(w, bool) or not isinstance(w, int | float) or not w > 0:
                raise ParameterError(
                    f"max_wheel_speed must be a number > 0 [rad/s] (.inf for none), got {w!r}",
                    field="max_wheel_speed",
                )

    @property
    def wheel_speed_limit(self) -> float:
        """The kinematic model's wheel-speed limit [rad/s]: ``max_wheel_speed`` or the motor's."""
        if self.max_wheel_speed is not None:
            return float(self.max_wheel_speed)
        return self.motor.dc_gain * self.motor.supply_voltage

    @property
    def mechanical_time_constant(self) -> float:
        """The motor's slowest time constant [s]: ``-1 / p`` of its slower pole (eq 3.15)."""
        m = self.motor
        j, b = m.shaft_inertia, m.shaft_damping
        # (L s + R)(J s + B) + k_t k_b = 0: the slower root of a L J s^2 + (L B + R J) s + c
        a2, a1 = m.inductance * j, m.inductance * b + m.resistance * j
        a0 = m.resistance * b + m.k_t * m.k_b
        disc = a1 * a1 - 4.0 * a2 * a0
        if disc >= 0.0:  # two real poles; the slower one, written to avoid cancellation
            slow = -2.0 * a0 / (a1 + math.sqrt(disc))
        else:  # complex pair: its decay rate
            slow = -a1 / (2.0 * a2)
        return -1.0 / slow

    @property
    def max_dt(self) -> float:
        """Longest plant step [s] the model resolves: ``inf`` kinematic, else tau / DT_FACTOR."""
        if self.model == "kinematic":
            return math.inf
        return self.mechanical_time_constant / DT_FACTOR

    def check_step(self, dt: float) -> None:
        """Raise :class:`ParameterError` if the plant step ``dt`` [s] exceeds :attr:`max_dt`."""
        if dt > self.max_dt:
            raise ParameterError(
                f"dt = {dt:g} s is too long for the dynamic model: it must be at most "
                f"{self.max_dt:.3g} s, the motor's mechanical time constant "
                f"({self.mechanical_time_constant:.3g} s) over {DT_FACTOR:g}",
                field="dt",
            )

    @property
    def footprint_radius(self) -> float:
        """Collision radius [m]: ``radius`` or half the wheel separation plus 1 cm."""
        return self.radius if self.radius is not None else 0.5 * self.wheel_separation + 0.01

    @property
    def metres_per_tick(self) -> float:
        """Wheel travel per encoder tick [m]."""
        return 2.0 * math.pi * self.wheel_radius / self.ticks_per_rev

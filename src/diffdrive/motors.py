"""The brushed DC motor of the thesis (eqs 3.5-3.15, Table 3.1) and its PWM drive.

State ``x = (omega_m, i)``: motor shaft speed [rad/s] and armature current [A]; input the
armature voltage ``e_a`` [V]:

    J domega/dt = k_t i - B omega          (eqs 3.6, 3.7)
    L_a di/dt   = e_a - k_b omega - R_a i  (eqs 3.5, 3.8)

so ``A = [[-B/J, k_t/J], [-k_b/L_a, -R_a/L_a]]`` and ``B = [0, 1/L_a]``. (Eq 3.14 prints
``-k/J`` in the top right; the torque ``k_t i`` accelerates the shaft, so the sign is ``+``.
Eq 3.15 is consistent with ``+``.) The transfer function from voltage to shaft speed is
eq 3.15, ``k_t / (k_t k_b + (L_a s + R_a)(J s + B))``.

The wheel turns at ``gear_ratio * omega_m``. A load at the wheel (inertia, viscous
damping) is reflected onto the shaft as ``gear_ratio**2`` times itself.

The simulator steps the motor with the exact zero-order-hold discretisation (matrix
exponential), so the fast electrical pole (about -1000 rad/s with Table 3.1's values) does
not limit the plant step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import expm

__all__ = [
    "PWM_MAX",
    "MotorParams",
    "motor_discrete",
    "motor_state_space",
    "motor_transfer_function",
    "pwm_to_voltage",
]

#: Full-scale PWM duty (8-bit ``analogWrite``).
PWM_MAX = 255


@dataclass(frozen=True)
class MotorParams:
    """Parameters of one drive motor (defaults: Table 3.1 and Chapter 2).

    Attributes
    ----------
    k_t : float
        Torque constant [N m / A], > 0. Too large makes the motor unrealistically strong.
    k_b : float
        Back-EMF constant [V s / rad], > 0. Sets the top speed: about ``e_a / k_b``.
    inductance : float
        Armature inductance L_a [H], > 0 (Table 3.1: 0.1 mH). Sets the electrical pole.
    resistance : float
        Armature resistance R_a [ohm], > 0.
    inertia : float
        Rotor inertia J [kg m^2], > 0. With ``damping`` sets the mechanical time constant.
    damping : float
        Viscous friction B [N m s], >= 0.
    gear_ratio : float
        Wheel turns per motor turn, > 0. Table 3.1's constants are taken as already referred
        to the wheel (1.0): with the robot's 8:100 reduction (0.08) that motor would move
        the robot at under 1 cm/s at 6 V, far below the 10 cm/s the firmware caps at.
    load_inertia : float
        Extra inertia at the wheel [kg m^2], >= 0 (a share of the robot's mass).
    load_damping : float
        Extra viscous friction at the wheel [N m s], >= 0 (rolling resistance).
    supply_voltage : float
        Battery voltage behind the H-bridge [V], > 0 (4.8-6 V on the thesis robot).
    """

    k_t: float = 0.01
    k_b: float = 0.01
    inductance: float = 1e-4
    resistance: float = 0.1
    inertia: float = 0.1
    damping: float = 0.1
    gear_ratio: float = 1.0
    load_inertia: float = 0.0
    load_damping: float = 0.0
    supply_voltage: float = 6.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not isinstance(value, int | float) or not math.isfinite(value):
                raise ValueError(f"motor.{f.name} must be a finite number, got {value!r}")
            nonneg = f.name in {"damping", "load_inertia", "load_damping"}
            if value < 0 or (value == 0 and not nonneg):
                need = ">= 0" if nonneg else "> 0"
                raise ValueError(f"motor.{f.name} must be {need}, got {value!r}")

    @property
    def shaft_inertia(self) -> float:
        """Total inertia seen by the shaft [kg m^2]."""
        return self.inertia + self.gear_ratio**2 * self.load_inertia

    @property
    def shaft_damping(self) -> float:
        """Total viscous friction seen by the shaft [N m s]."""
        return self.damping + self.gear_ratio**2 * self.load_damping

    @property
    def dc_gain(self) -> float:
        """Steady wheel speed per armature volt [rad/s/V] (eq 3.15 at s = 0, times the gear)."""
        den = self.k_t * self.k_b + self.resistance * self.shaft_damping
        return self.gear_ratio * self.k_t / den


def motor_state_space(
    params: MotorParams | None = None,
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Return ``(A, B)`` of the motor, state ``(omega_m, i)``, input ``e_a`` (eq 3.14)."""
    p = params or MotorParams()
    j, b = p.shaft_inertia, p.shaft_damping
    a = np.array([[-b / j, p.k_t / j], [-p.k_b / p.inductance, -p.resistance / p.inductance]])
    bb = np.array([0.0, 1.0 / p.inductance])
    return a, bb


def motor_discrete(
    params: MotorParams | None, dt: float
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Exact zero-order-hold discretisation ``x[k+1] = Ad x[k] + Bd e_a[k]`` over ``dt`` [s]."""
    if not (math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be a positive number of seconds, got {dt!r}")
    a, b = motor_state_space(params)
    m = np.zeros((3, 3))
    m[:2, :2] = a
    m[:2, 2] = b
    e = expm(m * dt)
    return np.ascontiguousarray(e[:2, :2]), np.ascontiguousarray(e[:2, 2])


def motor_transfer_function(params: MotorParams | None = None, *, at_wheel: bool = True) -> Any:
    """Voltage-to-speed transfer function (eq 3.15) as a ``control.TransferFunction``.

    ``at_wheel=True`` includes the gear ratio (wheel speed); ``False`` gives shaft speed.
    """
    import control  # local: keeps `import diffdrive` light

    p = params or MotorParams()
    j, b = p.shaft_inertia, p.shaft_damping
    num = [p.k_t * (p.gear_ratio if at_wheel else 1.0)]
    den = [p.inductance * j, p.inductance * b + p.resistance * j, p.resistance * b + p.k_t * p.k_b]
    return control.tf(num, den)


def pwm_to_voltage(pwm: ArrayLike, supply_voltage: float = 6.0) -> NDArray[np.float64]:
    """Armature voltage [V] for a signed PWM duty in -255..255 (clipped), ideal H-bridge.

    Examples
    --------
    >>> float(pwm_to_voltage(255, 6.0)), float(pwm_to_voltage(-510, 5.0))
    (6.0, -5.0)
    """
    duty = np.clip(np.asarray(pwm, dtype=float), -PWM_MAX, PWM_MAX)
    return duty / PWM_MAX * supply_voltage

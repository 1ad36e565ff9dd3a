"""The wheel-speed loop of thesis section 4.1.1 (eqs 3.15, 4.1-4.4, Table 4.1).

Plant, from the controller's output to wheel speed [rad/s]: ``P = k_pwm * W(s)`` with
``W`` the motor transfer function of eq 3.15 (:func:`diffdrive.motors.motor_transfer_function`).
The thesis quotes the plant as ``3300 / ((s + 1.02)(s + 5000))`` (eq 4.1) without stating
``k_pwm``. Controller (eq 4.2)::

    K(s) = g (s + z) / s * (100 / (s + 100))**2

a PI with its zero at ``-z`` and a second-order low-pass filter at 100 rad/s. Loop
``G = P K`` (4.3) and closed loop ``H = G / (1 + G)`` (4.4). Table 4.1 lists three
``(g, z)`` designs with a settling time and an overshoot each; :func:`table_4_1` computes
them for any plant.

Why our plant differs from eq 4.1
---------------------------------
With Table 3.1 (``k = 0.01``, ``L_a = 0.1 mH``, ``R_a = 0.1 ohm``, ``J = B = 0.1``) eq 3.15
is ``1000 / (s^2 + 1001 s + 1010)``, poles ``-1.010`` and ``-1000``: the fast (electrical)
pole sits near ``-R_a / L_a = -1000``. The thesis's ``-5000`` needs ``R_a / L_a`` five times
larger. Holding ``k``, ``J``, ``B`` at Table 3.1, eq 4.1 is matched exactly, and uniquely, by
``L_a = 0.01 mH``, ``R_a = 0.05 ohm`` and ``k_pwm = 0.33`` (:func:`fit_thesis_plant`).
Keeping all of Table 3.1 instead, the ``k_pwm`` that eq 4.1's numerator implies is 3.3 and
the one that its DC gain implies is 0.654 (:func:`implied_k_pwm`). The closed-loop step is
governed by the slow pole and the loop's DC gain, so the fast pole's position hardly matters;
the DC gain does.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..motors import MotorParams, motor_transfer_function
from .metrics import (
    OVERSHOOT_ABS_TOL_PCT,
    SETTLING_ABS_TOL_S,
    step_metrics,
    verdict,
)

__all__ = [
    "FILTER_POLE",
    "THESIS_PLANT_GAIN",
    "THESIS_PLANT_POLES",
    "THESIS_TABLE_4_1",
    "Design",
    "closed_loop",
    "control_action",
    "controller",
    "fit_thesis_plant",
    "implied_k_pwm",
    "loop",
    "our_plant",
    "plant_comparison",
    "table_4_1",
    "thesis_plant",
]

#: Numerator of eq 4.1 [rad/s per unit command, times s^2].
THESIS_PLANT_GAIN = 3300.0

#: Poles of eq 4.1 [rad/s].
THESIS_PLANT_POLES = (-1.02, -5000.0)

#: Corner of the second-order low-pass filter in eq 4.2 [rad/s].
FILTER_POLE = 100.0


@dataclass(frozen=True)
class Design:
    """One row of Table 4.1: a PI design and the thesis's claims for it.

    Attributes
    ----------
    g : float
        Controller gain [command per rad/s].
    z : float
        PI zero [rad/s] (the zero sits at ``s = -z``).
    settling_time_s : float
        Settling time the thesis claims [s] (row 2 is printed as the fraction 5/3).
    overshoot_pct : float
        Peak overshoot the thesis claims [%].
    """

    g: float
    z: float
    settling_time_s: float
    overshoot_pct: float


#: Table 4.1 as printed in the thesis.
THESIS_TABLE_4_1: tuple[Design, ...] = (
    Design(g=7.5, z=1.0, settling_time_s=1.0, overshoot_pct=0.0),
    Design(g=5.0, z=5.0, settling_time_s=5.0 / 3.0, overshoot_pct=10.0),
    Design(g=9.0, z=5.5, settling_time_s=1.0, overshoot_pct=5.0),
)


def thesis_plant() -> Any:
    """Return the plant the thesis quotes in eq 4.1, ``3300 / ((s + 1.02)(s + 5000))``."""
    import control

    den = np.poly(THESIS_PLANT_POLES)
    return control.tf([THESIS_PLANT_GAIN], den)


def _motor_coefficients(p: MotorParams) -> tuple[float, float, float, float]:
    """Monic coefficients ``(b0, a1, a0)`` of eq 3.15 plus ``L_a J`` for ``p``."""
    tf = motor_transfer_function(p)
    num = np.ravel(tf.num[0][0])
    den = np.ravel(tf.den[0][0])
    lead = float(den[0])
    return float(num[-1]) / lead, float(den[1]) / lead, float(den[2]) / lead, lead


def implied_k_pwm(params: MotorParams | None = None) -> dict[str, float]:
    """Return the ``k_pwm`` values eq 4.1 implies when the motor is Table 3.1's.

    Parameters
    ----------
    params : MotorParams, optional
        Motor (default: Table 3.1).

    Returns
    -------
    dict
        ``from_numerator``: equates eq 4.1's 3300 with ``k_pwm k / (L_a J)``;
        ``from_dc_gain``: equates the DC gains ``3300 / (1.02 * 5000)`` and
        ``k_pwm k / (k^2 + R_a B)`` [command-to-volt factor, dimensionless if the command is
        in volts].

    Examples
    --------
    >>> k = implied_k_pwm()
    >>> round(k["from_numerator"], 6), round(k["from_dc_gain"], 4)
    (3.3, 0.6535)
    """
    p = params or MotorParams()
    b0, _a1, a0, _lead = _motor_coefficients(p)
    thesis_dc = THESIS_PLANT_GAIN / float(np.prod(np.abs(THESIS_PLANT_POLES)))
    return {
        "from_numerator": THESIS_PLANT_GAIN / b0,
        "from_dc_gain": thesis_dc / (b0 / a0),
    }


def fit_thesis_plant(params: MotorParams | None = None) -> dict[str, float]:
    """Solve for ``L_a``, ``R_a`` and ``k_pwm`` that reproduce eq 4.1 exactly.

    ``k``, ``J`` and ``B`` are held at ``params``. In monic form eq 3.15 times ``k_pwm`` is
    ``k k_pwm/(L_a J) / (s^2 + (B/J + R_a/L_a) s + (R_a B + k^2)/(L_a J))``; matching the
    three coefficients of eq 4.1 gives one linear equation each for ``1/L_a``, ``R_a/L_a``
    and ``k_pwm``.

    Parameters
    ----------
    params : MotorParams, optional
        Motor whose ``k_t`` (taken equal to ``k_b``), inertia and damping are kept.

    Returns
    -------
    dict
        ``inductance_h`` [H], ``resistance_ohm`` [ohm], ``k_pwm`` [-].

    Examples
    --------
    >>> f = fit_thesis_plant()
    >>> round(f["inductance_h"] * 1e3, 4), round(f["resistance_ohm"], 4), round(f["k_pwm"], 3)
    (0.01, 0.05, 0.33)
    """
    p = params or MotorParams()
    k, j, b = p.k_t, p.shaft_inertia, p.shaft_damping
    den = np.poly(THESIS_PLANT_POLES)
    a1, a0 = float(den[1]), float(den[2])
    # a1 = B/J + R_a/L_a and a0 = (R_a B + k^2)/(L_a J) give L_a (a0 J - (a1 - B/J) B) = k^2.
    inductance = k**2 / (a0 * j - (a1 - b / j) * b)
    resistance = inductance * (a1 - b / j)
    k_pwm = THESIS_PLANT_GAIN * inductance * j / (k * p.gear_ratio)
    return {"inductance_h": inductance, "resistance_ohm": resistance, "k_pwm": k_pwm}


def our_plant(params: MotorParams | None = None, k_pwm: float | None = None) -> Any:
    """Return ``k_pwm`` times eq 3.15 for ``params`` (wheel speed per unit command).

    Parameters
    ----------
    params : MotorParams, optional
        Motor (default: Table 3.1).
    k_pwm : float, optional
        Command-to-armature-voltage factor; default the value eq 4.1's numerator implies
        (``implied_k_pwm(params)["from_numerator"]``, 3.3 for Table 3.1).

    Returns
    -------
    control.TransferFunction
        Plant [rad/s per unit command].
    """
    p = params or MotorParams()
    kp = implied_k_pwm(p)["from_numerator"] if k_pwm is None else k_pwm
    return kp * motor_transfer_function(p)


def _poles_sorted(sys: Any) -> list[float]:
    poles = np.asarray(sys.poles(), dtype=complex)
    return [float(x) for x in sorted(poles.real, reverse=True)]


def plant_comparison(params: MotorParams | None = None) -> dict[str, Any]:
    """Set our inner-loop plant next to eq 4.1.

    Parameters
    ----------
    params : MotorParams, optional
        Motor (default: Table 3.1).

    Returns
    -------
    dict
        JSON-serialisable: monic numerator and poles [rad/s] and DC gains of the thesis's
        plant and of ours (with the numerator-implied ``k_pwm``), the implied ``k_pwm``
        values, the exact parameter fit, and an ``explanation`` string.
    """
    import control

    p = params or MotorParams()
    ks = implied_k_pwm(p)
    fit = fit_thesis_plant(p)
    ours = our_plant(p)
    thesis = thesis_plant()
    b0, a1, a0, _ = _motor_coefficients(p)
    explanation = (
        "Eq 3.15 with Table 3.1 gives poles at "
        f"{_poles_sorted(ours)[0]:.3f} and {_poles_sorted(ours)[1]:.1f} rad/s; eq 4.1 has "
        "-1.02 and -5000. The fast pole is about -R_a/L_a, which Table 3.1 puts at -1000, so "
        "eq 4.1 cannot come from Table 3.1 as printed. Keeping k, J and B, eq 4.1 is matched "
        f"exactly by L_a = {fit['inductance_h'] * 1e3:.4f} mH (Table 3.1: "
        f"{p.inductance * 1e3:.2f} mH), R_a = {fit['resistance_ohm']:.4f} ohm (Table 3.1: "
        f"{p.resistance:.2f} ohm) and k_pwm = {fit['k_pwm']:.3f}. With Table 3.1 as printed, "
        f"eq 4.1's numerator implies k_pwm = {ks['from_numerator']:.3f} and its DC gain "
        f"implies k_pwm = {ks['from_dc_gain']:.4f}; the two cannot both hold. The thesis "
        "does not state k_pwm. The fast pole lies far above the loop's bandwidth, so the "
        "closed-loop step depends mainly on the DC gain: with the DC-gain k_pwm our plant "
        "reproduces the thesis plant's step metrics closely; with the numerator k_pwm its "
        "loop gain is five times larger."
    )
    return {
        "thesis": {
            "numerator": THESIS_PLANT_GAIN,
            "poles_rad_s": list(THESIS_PLANT_POLES),
            "dc_gain": float(control.dcgain(thesis)),
        },
        "ours": {
            "motor_numerator": b0,
            "motor_denominator_monic": [1.0, a1, a0],
            "k_pwm": ks["from_numerator"],
            "numerator": b0 * ks["from_numerator"],
            "poles_rad_s": _poles_sorted(ours),
            "dc_gain": float(control.dcgain(ours)),
        },
        "implied_k_pwm": ks,
        "exact_fit_keeping_k_J_B": fit,
        "explanation": explanation,
    }


def controller(g: float, z: float, filter_pole: float = FILTER_POLE) -> Any:
    """Return the PI-with-filter controller of eq 4.2.

    Parameters
    ----------
    g : float
        Gain [command per rad/s of speed error].
    z : float
        PI zero [rad/s].
    filter_pole : float
        Corner of the double low-pass filter [rad/s].

    Returns
    -------
    control.TransferFunction
        ``g (s + z) / s * (filter_pole / (s + filter_pole))**2``.
    """
    import control

    pi = control.tf([g, g * z], [1.0, 0.0])
    lowpass = control.tf([filter_pole**2], [1.0, 2.0 * filter_pole, filter_pole**2])
    return pi * lowpass


def loop(plant: Any, g: float, z: float) -> Any:
    """Return the open loop ``G = P K`` of eq 4.3."""
    return plant * controller(g, z)


def closed_loop(plant: Any, g: float, z: float) -> Any:
    """Return the reference-to-speed closed loop ``H = G / (1 + G)`` of eq 4.4."""
    import control

    return control.feedback(loop(plant, g, z), 1)


def control_action(plant: Any, g: float, z: float) -> Any:
    """Return the reference-to-command transfer function ``K / (1 + P K)``."""
    import control

    return control.feedback(controller(g, z), plant)


def table_4_1(plant: Any, designs: tuple[Design, ...] = THESIS_TABLE_4_1) -> list[dict[str, Any]]:
    """Compute Table 4.1 on ``plant`` and set it next to the thesis's claims.

    Parameters
    ----------
    plant : control.TransferFunction
        Inner-loop plant, e.g. :func:`thesis_plant` or :func:`our_plant`.
    designs : tuple of Design
        Rows to compute (default: Table 4.1).

    Returns
    -------
    list of dict
        One dict per design with ``g``, ``z``, ``settling_time_s`` [s, 2 % band],
        ``overshoot_pct`` [%], ``thesis_settling_time_s``, ``thesis_overshoot_pct``,
        ``settling_verdict``, ``overshoot_verdict`` and ``meets_claim_as_bound`` (both
        computed values at or below the claims, reading them as specifications).
    """
    rows = []
    for d in designs:
        m = step_metrics(closed_loop(plant, d.g, d.z))
        ts, os_ = m["settling_time_s"], m["overshoot_pct"]
        rows.append(
            {
                "g": d.g,
                "z": d.z,
                "settling_time_s": ts,
                "overshoot_pct": os_,
                "thesis_settling_time_s": d.settling_time_s,
                "thesis_overshoot_pct": d.overshoot_pct,
                "settling_verdict": verdict(ts, d.settling_time_s, SETTLING_ABS_TOL_S),
                "overshoot_verdict": verdict(os_, d.overshoot_pct, OVERSHOOT_ABS_TOL_PCT),
                "meets_claim_as_bound": bool(
                    ts <= d.settling_time_s + SETTLING_ABS_TOL_S
                    and os_ <= d.overshoot_pct + OVERSHOOT_ABS_TOL_PCT
                ),
            }
        )
    return rows

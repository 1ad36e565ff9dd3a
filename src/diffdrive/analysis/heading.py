"""The heading loop of thesis section 4.1.3 (eqs 4.9-4.12).

The heading plant is the inner speed loop followed by an integrator, ``P_theta = H / s``
(eq 4.9), under a proportional controller ``k_theta = g`` (4.10): ``G_theta = g P_theta``
(4.11), ``H_theta = G_theta / (1 + G_theta)`` (4.12), for ``g`` in 0.5, 1 and 2.

Eq 4.9 prints ``P_theta = 24570 / ((s + 4995)(s + 4.957) s)``, a third-order plant. The
loop of eqs 4.2-4.4 gives a sixth-order one (the double filter adds two poles, the PI one
pole and a zero). :func:`check_eq_4_9` shows that the printed form is design 1 of
Table 4.1 (``g = 7.5, z = 1``) on the eq 4.1 plant *without* the filter, with the PI zero
taken as cancelling the slow plant pole: ``7.5 * 3300 = 24750`` over
``s^2 + 5000 s + 24750``, whose roots are ``-4.955`` and ``-4995.0``. The printed numerator
24570 looks like 24750 with two digits swapped.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .inner_loop import FILTER_POLE, THESIS_TABLE_4_1, closed_loop, thesis_plant
from .metrics import step_metrics

__all__ = [
    "EQ_4_9_NUMERATOR",
    "EQ_4_9_POLES",
    "HEADING_GAINS",
    "check_eq_4_9",
    "heading_closed_loop",
    "heading_control_action",
    "heading_loop_metrics",
    "heading_plant",
    "printed_heading_plant",
]

#: Proportional heading gains of Figs 4.9-4.12 [rad/s per rad].
HEADING_GAINS = (0.5, 1.0, 2.0)

#: Numerator printed in eq 4.9.
EQ_4_9_NUMERATOR = 24570.0

#: Poles printed in eq 4.9 [rad/s].
EQ_4_9_POLES = (0.0, -4.957, -4995.0)


def heading_plant(inner_closed_loop: Any | None = None) -> Any:
    """Return ``P_theta = H / s`` (eq 4.9) from an inner closed loop ``H``.

    Parameters
    ----------
    inner_closed_loop : control.TransferFunction, optional
        Reference-to-speed loop; default design 1 of Table 4.1 on the eq 4.1 plant.

    Returns
    -------
    control.TransferFunction
        Heading [rad] per angular-rate reference [rad/s].
    """
    import control

    if inner_closed_loop is None:
        d = THESIS_TABLE_4_1[0]
        inner_closed_loop = closed_loop(thesis_plant(), d.g, d.z)
    return inner_closed_loop * control.tf([1.0], [1.0, 0.0])


def printed_heading_plant() -> Any:
    """Return eq 4.9 exactly as printed, ``24570 / ((s + 4995)(s + 4.957) s)``."""
    import control

    return control.tf([EQ_4_9_NUMERATOR], np.poly(EQ_4_9_POLES))


def heading_closed_loop(plant: Any, g: float) -> Any:
    """Return ``H_theta = g P / (1 + g P)`` (eq 4.12)."""
    import control

    return control.feedback(g * plant, 1)


def heading_control_action(plant: Any, g: float) -> Any:
    """Return the heading-reference-to-rate-command transfer function ``g / (1 + g P)``."""
    import control

    return control.feedback(control.tf([g], [1.0]), plant)


def heading_loop_metrics(plant: Any, g: float) -> dict[str, float]:
    """Return margins and step metrics of the heading loop with gain ``g``.

    Parameters
    ----------
    plant : control.TransferFunction
        Heading plant ``P_theta``.
    g : float
        Proportional gain [rad/s per rad].

    Returns
    -------
    dict
        ``g``; ``gain_margin`` (factor) and ``gain_margin_db`` [dB] at the phase crossover
        ``phase_crossover_rad_s``; ``phase_margin_deg`` [deg] at the gain crossover
        ``gain_crossover_rad_s``; ``settling_time_s`` (2 % band) [s]; ``overshoot_pct`` [%].
        An infinite margin is returned as ``inf``.
    """
    import control

    gm, pm, wcg, wcp = control.margin(g * plant)
    m = step_metrics(heading_closed_loop(plant, g))
    gm = float(gm)
    return {
        "g": float(g),
        "gain_margin": gm,
        "gain_margin_db": float(20.0 * np.log10(gm)) if np.isfinite(gm) and gm > 0 else gm,
        "phase_crossover_rad_s": float(wcg),
        "phase_margin_deg": float(pm),
        "gain_crossover_rad_s": float(wcp),
        "settling_time_s": m["settling_time_s"],
        "overshoot_pct": m["overshoot_pct"],
    }


def _real_poles(sys: Any) -> list[float]:
    poles = np.asarray(sys.poles(), dtype=complex)
    return [float(p) for p in sorted(poles.real, reverse=True)]


def check_eq_4_9() -> dict[str, Any]:
    """Check the transfer function printed in eq 4.9 against the loop it should come from.

    Returns
    -------
    dict
        JSON-serialisable: the printed numerator and poles; the poles, zeros and order of
        ``H/s`` with the loop as eqs 4.2-4.4 define it (design 1, eq 4.1 plant, with the
        filter); the same without the filter and after cancelling the PI zero against the
        slow plant pole (the reconstruction); relative differences; a ``conclusion`` string.
    """
    import control

    d = THESIS_TABLE_4_1[0]
    plant = thesis_plant()
    with_filter = heading_plant(closed_loop(plant, d.g, d.z))

    # Without the filter: K = g (s + z) / s.
    pi = control.tf([d.g, d.g * d.z], [1.0, 0.0])
    no_filter = heading_plant(control.feedback(plant * pi, 1))

    # Reconstruction: zero at -z cancels the plant pole at -1.02, leaving g*3300/(s(s+5000))
    # in the loop, so H = g*3300/(s^2 + 5000 s + g*3300).
    num = d.g * 3300.0
    recon_den = [1.0, 5000.0, num]
    recon_poles = sorted(np.roots(recon_den).real, reverse=True)
    printed = sorted(EQ_4_9_POLES[1:], reverse=True)
    filter_poles = [p for p in _real_poles(with_filter) if 10.0 < -p < 1000.0]
    filter_text = " and ".join(f"{p:.0f}" for p in filter_poles)
    return {
        "design": {"g": d.g, "z": d.z},
        "printed": {"numerator": EQ_4_9_NUMERATOR, "poles_rad_s": list(EQ_4_9_POLES)},
        "loop_with_filter": {
            "order": len(with_filter.poles()),
            "poles_rad_s": _real_poles(with_filter),
            "zeros_rad_s": [float(z) for z in np.real(with_filter.zeros())],
            "filter_pole_rad_s": FILTER_POLE,
        },
        "loop_without_filter": {
            "order": len(no_filter.poles()),
            "poles_rad_s": _real_poles(no_filter),
            "zeros_rad_s": [float(z) for z in np.real(no_filter.zeros())],
        },
        "reconstruction": {
            "numerator": num,
            "poles_rad_s": [0.0, *(float(p) for p in recon_poles)],
            "numerator_rel_diff": (EQ_4_9_NUMERATOR - num) / num,
            "pole_rel_diff": [
                float((a - b) / b) for a, b in zip(printed, recon_poles, strict=True)
            ],
        },
        "conclusion": (
            "Eq 4.9 is not H/s of the loop in eqs 4.2-4.4: that is of order "
            f"{len(with_filter.poles())} (the double filter at {FILTER_POLE:g} rad/s brings "
            f"closed-loop poles near {filter_text} rad/s). It matches design 1 (g = 7.5, "
            "z = 1) on the eq 4.1 plant without the filter, with the PI zero cancelling "
            "the pole at -1.02: numerator "
            f"7.5 * 3300 = {num:.0f} (printed {EQ_4_9_NUMERATOR:.0f}, "
            f"{100 * (EQ_4_9_NUMERATOR - num) / num:+.2f} %, two digits swapped) and poles "
            f"{recon_poles[0]:.3f}, {recon_poles[1]:.1f} (printed -4.957, -4995)."
        ),
    }

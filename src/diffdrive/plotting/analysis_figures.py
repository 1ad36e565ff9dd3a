"""Figures of the Chapter 4 loop analysis: Figs 4.3-4.6 and 4.9-4.12.

Figs 4.3-4.6 are the wheel-speed loop (the three designs of Table 4.1), Figs 4.9-4.12 the
heading loop (gains 0.5, 1 and 2). Each function returns a
:class:`matplotlib.figure.Figure` built without pyplot, so it works headless; matplotlib is
imported only when a figure is drawn. Every function takes the plant to use (default: the
plant quoted in eq 4.1, or ``H/s`` of design 1 on it for the heading loop).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

__all__ = [
    "FIGURES",
    "fig_4_3",
    "fig_4_4",
    "fig_4_5",
    "fig_4_6",
    "fig_4_9",
    "fig_4_10",
    "fig_4_11",
    "fig_4_12",
]

_OMEGA = np.logspace(-2, 4, 600)


def _figure(rows: int = 1) -> tuple[Any, list[Any]]:
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 2.6 + 2.0 * rows), layout="constrained")
    axes = fig.subplots(rows, 1, sharex=True, squeeze=False)[:, 0]
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    return fig, list(axes)


def _inner_plant(plant: Any) -> Any:
    from ..analysis.inner_loop import thesis_plant

    return thesis_plant() if plant is None else plant


def _heading_plant(plant: Any) -> Any:
    from ..analysis.heading import heading_plant

    return heading_plant() if plant is None else plant


def _designs() -> list[tuple[str, float, float]]:
    from ..analysis.inner_loop import THESIS_TABLE_4_1

    return [(f"g = {d.g:g}, z = {d.z:g}", d.g, d.z) for d in THESIS_TABLE_4_1]


def _bode(systems: list[tuple[str, Any]], title: str, phase: bool) -> Any:
    from ..analysis.responses import bode_arrays

    fig, axes = _figure(2 if phase else 1)
    for label, sys in systems:
        mag, ph = bode_arrays(sys, _OMEGA)
        axes[0].semilogx(_OMEGA, mag, label=label)
        if phase:
            axes[1].semilogx(_OMEGA, ph, label=label)
    axes[0].set_ylabel("magnitude [dB]")
    if phase:
        axes[1].set_ylabel("phase [deg]")
    axes[-1].set_xlabel("frequency [rad/s]")
    axes[0].set_title(title)
    axes[0].legend(loc="best", fontsize="small")
    return fig


def _steps(systems: list[tuple[str, Any]], t_final: float, title: str, ylabel: str) -> Any:
    from ..analysis.responses import step_arrays

    t = np.linspace(0.0, t_final, 2001)
    fig, axes = _figure(1)
    for label, sys in systems:
        axes[0].plot(t, step_arrays(sys, t), label=label)
    axes[0].set_xlabel("time [s]")
    axes[0].set_ylabel(ylabel)
    axes[0].set_title(title)
    axes[0].legend(loc="best", fontsize="small")
    return fig


def fig_4_3(plant: Any = None) -> Any:
    """Fig 4.3: Bode magnitude and phase of the loop ``G = P K`` for the Table 4.1 designs."""
    from ..analysis.inner_loop import loop

    p = _inner_plant(plant)
    systems = [(label, loop(p, g, z)) for label, g, z in _designs()]
    return _bode(systems, "Wheel-speed loop G (eq 4.3)", phase=True)


def fig_4_4(plant: Any = None) -> Any:
    """Fig 4.4: Bode magnitude of the closed loop ``H`` for the Table 4.1 designs."""
    from ..analysis.inner_loop import closed_loop

    p = _inner_plant(plant)
    systems = [(label, closed_loop(p, g, z)) for label, g, z in _designs()]
    return _bode(systems, "Wheel-speed closed loop H (eq 4.4)", phase=False)


def fig_4_5(plant: Any = None, t_final: float = 4.0) -> Any:
    """Fig 4.5: unit-step response of wheel speed [per unit reference], ``t_final`` [s]."""
    from ..analysis.inner_loop import closed_loop

    p = _inner_plant(plant)
    systems = [(label, closed_loop(p, g, z)) for label, g, z in _designs()]
    return _steps(systems, t_final, "Wheel-speed step response", "speed / reference")


def fig_4_6(plant: Any = None, t_final: float = 4.0) -> Any:
    """Fig 4.6: controller output for a unit speed-reference step, ``t_final`` [s]."""
    from ..analysis.inner_loop import control_action

    p = _inner_plant(plant)
    systems = [(label, control_action(p, g, z)) for label, g, z in _designs()]
    return _steps(systems, t_final, "Wheel-speed control action", "command per unit reference")


def _gains() -> tuple[float, ...]:
    from ..analysis.heading import HEADING_GAINS

    return HEADING_GAINS


def fig_4_9(plant: Any = None) -> Any:
    """Fig 4.9: Bode magnitude and phase of the heading loop ``G_theta = g P_theta``."""
    p = _heading_plant(plant)
    systems = [(f"g = {g:g}", g * p) for g in _gains()]
    return _bode(systems, "Heading loop G_theta (eq 4.11)", phase=True)


def fig_4_10(plant: Any = None) -> Any:
    """Fig 4.10: Bode magnitude of the heading closed loop ``H_theta``."""
    from ..analysis.heading import heading_closed_loop

    p = _heading_plant(plant)
    systems = [(f"g = {g:g}", heading_closed_loop(p, g)) for g in _gains()]
    return _bode(systems, "Heading closed loop H_theta (eq 4.12)", phase=False)


def fig_4_11(plant: Any = None, t_final: float = 10.0) -> Any:
    """Fig 4.11: heading response to a unit heading-reference step, ``t_final`` [s]."""
    from ..analysis.heading import heading_closed_loop

    p = _heading_plant(plant)
    systems = [(f"g = {g:g}", heading_closed_loop(p, g)) for g in _gains()]
    return _steps(systems, t_final, "Heading step response", "theta / theta_ref")


def fig_4_12(plant: Any = None, t_final: float = 10.0) -> Any:
    """Fig 4.12: turn-rate command [rad/s per rad of reference step], ``t_final`` [s]."""
    from ..analysis.heading import heading_control_action

    p = _heading_plant(plant)
    systems = [(f"g = {g:g}", heading_control_action(p, g)) for g in _gains()]
    return _steps(systems, t_final, "Heading control action", "omega_ref [rad/s per rad]")


#: Thesis figure number -> function.
FIGURES: dict[str, Callable[..., Any]] = {
    "4.3": fig_4_3,
    "4.4": fig_4_4,
    "4.5": fig_4_5,
    "4.6": fig_4_6,
    "4.9": fig_4_9,
    "4.10": fig_4_10,
    "4.11": fig_4_11,
    "4.12": fig_4_12,
}

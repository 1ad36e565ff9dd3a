"""Simulation settings and injected faults."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from ..kinematics import INTEGRATORS, Integrator
from ..params import ParameterError, check_nonnegative, check_positive

__all__ = ["MAX_DT", "MAX_STEPS", "Faults", "SimConfig"]

#: Most plant steps one run may take (a day of simulated time at 1 ms is 8.6e7).
MAX_STEPS = 1e9

#: Longest plant step [s]: the thesis firmware's control period (100 ms), the slowest sample
#: the thesis robot runs at. The pose, the encoder edges and collisions are resolved once a
#: plant step, and the controller at most once, so a longer step resolves nothing the robot
#: does (at its 0.11 m/s top speed it crosses half its 6 cm footprint in 0.27 s).
MAX_DT = 0.1


@dataclass(frozen=True)
class SimConfig:
    """How a run is integrated, sampled, recorded and ended.

    Attributes
    ----------
    dt : float
        Plant step [s], > 0 and at most 0.1 (default 1 ms), and at most ``control_period``.
        The motor model is discretised exactly, so the step limits only how finely wheel
        speeds and encoder edges are resolved; the dynamic model also needs it ten times
        below the motor's mechanical time constant (``Robot.max_dt``).
    duration : float
        Longest run [s], >= dt; a run that has not ended by then ends as a timeout.
    integrator : {"euler", "arc", "rk4", "semi_implicit"}
        How the true pose is advanced each plant step: Euler (eqs 3.16-3.18, along the old
        heading), the exact arc (3.19-3.21), classical RK4, or ``semi_implicit`` (the heading
        first, then the position along the new heading, as listings A.6-A.8 update).
    seed : int
        Seed of the run's random generator (faults, sensor noise), >= 0.
    control_period : float or None
        Controller sample time [s]: ``None`` samples every plant step; 0.1 is the thesis
        firmware. Must be a whole number of plant steps; the command is held in between.
    record_dt : float or None
        Time between recorded rows [s]; ``None`` records every control sample (at most
        every 10 ms). Summaries are computed at the full plant rate either way.
    goal_tolerance : float
        Distance [m] within which the goal counts as reached, > 0.
    heading_tolerance : float or None
        Heading error [rad] also required when the goal has a heading; ``None`` ignores it.
    stop_at_goal : bool
        End the run when the goal is reached (otherwise run the full duration).
    feedback : {"truth", "odometry", "estimate"}
        Which pose the controller sees: the true pose (as the thesis's simulations), the
        odometry estimate (as the robot's firmware), or the pose filter's estimate (needs
        an ``estimator`` and ``beacons`` in the scenario, :mod:`diffdrive.estimation`).
    odometry : {"euler", "arc"}
        How the odometry integrates each sample's ticks (eqs 3.16-3.18 or 3.19-3.21).
    """

    dt: float = 0.001
    duration: float = 100.0
    integrator: Integrator = "euler"
    seed: int = 0
    control_period: float | None = None
    record_dt: float | None = None
    goal_tolerance: float = 0.01
    heading_tolerance: float | None = None
    stop_at_goal: bool = True
    feedback: Literal["truth", "odometry", "estimate"] = "truth"
    odometry: Literal["euler", "arc"] = "arc"

    def __post_init__(self) -> None:
        check_positive(self, "dt", "duration", "goal_tolerance")
        if self.dt > MAX_DT:
            raise ParameterError(
                f"dt = {self.dt:g} s is longer than the longest plant step the model resolves, "
                f"{MAX_DT:g} s (the thesis firmware's control period)",
                field="dt",
            )
        if self.duration < self.dt:
            raise ParameterError(
                f"duration ({self.duration} s) must be at least one step dt ({self.dt} s)"
            )
        if self.duration / self.dt > MAX_STEPS:
            raise ParameterError(
                f"duration / dt = {self.duration / self.dt:.3g} plant steps is more than "
                f"{MAX_STEPS:.0e}; shorten the duration or raise dt"
            )
        if self.integrator not in INTEGRATORS:
            raise ParameterError(
                f"integrator must be one of {sorted(INTEGRATORS)}, got {self.integrator!r}"
            )
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ParameterError(f"seed must be an integer >= 0, got {self.seed!r}")
        for name in ("control_period", "record_dt", "heading_tolerance"):
            if getattr(self, name) is not None:
                check_positive(self, name)
        if self.control_period is not None:
            ratio = self.control_period / self.dt
            if ratio < 1.0 - 1e-9:
                raise ParameterError(
                    f"dt ({self.dt:g} s) must not exceed control_period "
                    f"({self.control_period:g} s): the controller cannot sample faster than "
                    "the plant steps",
                    field="dt",
                )
            if abs(ratio - round(ratio)) > 1e-6:
                raise ParameterError(
                    f"control_period ({self.control_period} s) must be a whole number of "
                    f"plant steps dt ({self.dt} s)"
                )
        if self.feedback not in ("truth", "odometry", "estimate"):
            raise ParameterError(
                f"feedback must be 'truth', 'odometry' or 'estimate', got {self.feedback!r}"
            )
        if self.odometry not in ("euler", "arc"):
            raise ParameterError(f"odometry must be 'euler' or 'arc', got {self.odometry!r}")
        if not isinstance(self.stop_at_goal, bool):
            raise ParameterError(f"stop_at_goal must be true or false, got {self.stop_at_goal!r}")

    @property
    def n_steps(self) -> int:
        """Plant steps in the full duration."""
        return math.floor(self.duration / self.dt + 1e-9)

    @property
    def control_every(self) -> int:
        """Plant steps per controller sample."""
        if self.control_period is None:
            return 1
        return round(self.control_period / self.dt)

    @property
    def record_every(self) -> int:
        """Plant steps per recorded row (a multiple of the control sample)."""
        c = self.control_every
        if self.record_dt is None:
            per = max(c, round(0.01 / self.dt))
        else:
            per = max(1, round(self.record_dt / self.dt))
        return max(c, (per // c) * c)


@dataclass(frozen=True)
class Faults:
    """Faults injected into a run; all off by default, all drawn from the run's seed.

    Attributes
    ----------
    slip : float
        Mean wheel slip, a fraction in [0, 1): each plant step each wheel's ground speed is
        its rim speed times ``1 - s``, with ``s`` uniform on ``[0, 2 slip]`` (capped at 1).
        The encoders still see the full wheel rotation, so odometry over-estimates travel.
    missed_tick_prob : float
        Probability in [0, 1) that an encoder edge is lost.
    wheel_radius_error : tuple of float
        Relative error of the true ``(left, right)`` wheel radii: the plant uses
        ``R * (1 + e)``, odometry and controllers the nominal ``R``. Each > -1.
    wheel_separation_error : float
        Relative error of the true wheel separation, > -1: the plant turns with
        ``L * (1 + e)``, odometry and controllers use the nominal ``L``.
    """

    slip: float = 0.0
    missed_tick_prob: float = 0.0
    wheel_radius_error: tuple[float, float] = (0.0, 0.0)
    wheel_separation_error: float = 0.0

    def __post_init__(self) -> None:
        check_nonnegative(self, "slip", "missed_tick_prob")
        if self.slip >= 1.0:
            raise ParameterError(f"slip must be a fraction in [0, 1), got {self.slip}")
        if self.missed_tick_prob >= 1.0:
            raise ParameterError(
                f"missed_tick_prob must be a probability in [0, 1), got {self.missed_tick_prob}"
            )
        err = self.wheel_radius_error
        if isinstance(err, int | float) and not isinstance(err, bool):
            object.__setattr__(self, "wheel_radius_error", (float(err), float(err)))
            err = self.wheel_radius_error
        if (
            not isinstance(err, tuple | list)
            or len(err) != 2
            or not all(isinstance(e, int | float) and math.isfinite(e) and e > -1 for e in err)
        ):
            raise ParameterError(
                f"wheel_radius_error must be [left, right] relative errors > -1, got {err!r}"
            )
        object.__setattr__(self, "wheel_radius_error", (float(err[0]), float(err[1])))
        sep = self.wheel_separation_error
        if isinstance(sep, bool) or not isinstance(sep, int | float) or not -1.0 < sep < math.inf:
            raise ParameterError(
                f"wheel_separation_error must be a relative error > -1, got {sep!r}"
            )

    @property
    def any(self) -> bool:
        """Whether any fault is on."""
        return bool(
            self.slip
            or self.missed_tick_prob
            or any(self.wheel_radius_error)
            or self.wheel_separation_error
        )

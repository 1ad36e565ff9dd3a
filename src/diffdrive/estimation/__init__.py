"""Localisation: beacon sensors, pose filters (EKF, particle filter), odometry calibration.

* :mod:`.beacons`: landmarks and the range-bearing, range-only and bearing-only sensors
  that measure them, with field of view, maximum range, noise, dropouts and unknown
  association, drawn from the run's seed.
* :mod:`.filters`: the compiled EKF and particle filter on wheel ticks and beacon readings.
* :mod:`.config`: their configurations and packing.
* :mod:`.run`: :func:`run_estimated`, a scenario run with a filter in the loop.
* :mod:`.umbmark`: UMBmark odometry calibration (Borenstein and Feng, 1996).
"""

from typing import Any

# the simulator's kernel compiles the filters in: load it first, so that it finds this
# package being initialised (importing the filters' noise from the simulator goes smoothly)
from .. import sim as _sim  # noqa: F401
from .beacons import BeaconMap, BeaconSensor
from .config import (
    EKF,
    ESTIMATORS,
    Estimation,
    ParticleFilter,
    estimator_from_spec,
    pack_estimator,
)

__all__ = [
    "EKF",
    "ESTIMATORS",
    "BeaconMap",
    "BeaconSensor",
    "EstimatedRun",
    "Estimation",
    "ParticleFilter",
    "estimator_from_spec",
    "nees",
    "pack_estimator",
    "run_estimated",
]


def __getattr__(name: str) -> Any:
    # the run driver imports the simulator, whose kernel imports the filters from here:
    # load it on first use so that either side may be imported first
    if name in ("EstimatedRun", "nees", "run_estimated"):
        from . import run

        return getattr(run, name)
    raise AttributeError(f"module 'diffdrive.estimation' has no attribute {name!r}")

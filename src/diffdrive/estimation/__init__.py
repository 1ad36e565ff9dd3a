"""Localisation: beacon sensors, pose filters (EKF, particle filter), odometry calibration.

* :mod:`.beacons`: landmarks and the range-bearing, range-only and bearing-only sensors
  that measure them, with field of view, maximum range, noise, dropouts and unknown
  association, drawn from the run's seed.
* :mod:`.filters`: the compiled EKF and particle filter on wheel ticks and beacon readings.
* :mod:`.config`: their configurations and packing.
* :mod:`.run`: :func:`run_estimated`, a scenario run with a filter in the loop.
* :mod:`.umbmark`: UMBmark odometry calibration (Borenstein and Feng, 1996).
"""

from .beacons import BeaconMap, BeaconSensor
from .config import EKF, ESTIMATORS, ParticleFilter, estimator_from_spec, pack_estimator
from .run import EstimatedRun, nees, run_estimated

__all__ = [
    "EKF",
    "ESTIMATORS",
    "BeaconMap",
    "BeaconSensor",
    "EstimatedRun",
    "ParticleFilter",
    "estimator_from_spec",
    "nees",
    "pack_estimator",
    "run_estimated",
]

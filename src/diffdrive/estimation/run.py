"""Run a scenario with a pose filter in the loop and record what it believed.

:func:`run_estimated` steps the simulator's compiled plant one control sample at a time
(the same ``kernel.advance`` the simulator runs, with the command set from here, as for a
Python controller) and at each sample hands the filter the sample's signed ticks and the
beacon readings taken from the true pose, then lets the controller drive on the filter's
estimate (``feedback="estimate"``), on the odometry or on the truth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from ..angles import wrap_to_pi
from ..law import Observation, as_controller, goal_vector
from ..observation import OBS_HEADER, obs_size
from ..params import ParameterError
from ..sim import kernel as K
from ..sim.scenario import Scenario
from ..sim.sensing import pack_sensors, sense_all
from ..sim.simulate import pack_params, run_key
from ..sim.trajectory import Trajectory
from . import filters as F
from .beacons import Z_FIELDS, BeaconMap, BeaconSensor
from .config import EKF, Estimator, ParticleFilter, pack_estimator

__all__ = ["EstimatedRun", "nees", "run_estimated"]

Feedback = Literal["estimate", "odometry", "truth"]


def nees(
    truth: NDArray[np.float64], estimate: NDArray[np.float64], cov: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Normalised estimation error squared ``e^T P^-1 e`` per row (heading error wrapped).

    ``truth`` and ``estimate`` are ``(n, 3)``, ``cov`` is ``(n, 3, 3)``.
    """
    e = np.asarray(truth, dtype=float) - np.asarray(estimate, dtype=float)
    e[:, 2] = np.asarray(wrap_to_pi(e[:, 2]))
    sol = np.linalg.solve(np.asarray(cov, dtype=float), e[..., None])[..., 0]
    return np.asarray(np.einsum("ni,ni->n", e, sol))


@dataclass(frozen=True, eq=False)
class EstimatedRun:
    """A run with a filter: the simulator's trajectory and the filter's record.

    Attributes
    ----------
    trajectory : Trajectory
        The run as :func:`diffdrive.sim.simulate` records it.
    time : ndarray (n,)
        Control sample times [s] (one row per sample, after the filter's update).
    truth, estimate, odometry : ndarray (n, 3)
        True pose, filter estimate and odometry pose at each sample [m, m, rad].
    covariance : ndarray (n, 3, 3)
        The filter's covariance of ``x, y, theta``.
    nis : ndarray (n,)
        Normalised innovation squared of the sample's readings (EKF; 0 without readings).
    nis_dof : ndarray (n,)
        Its degrees of freedom (scalar readings fused in the sample).
    readings : ndarray (n, n_beacons, 4)
        The sample's beacon readings ``[index or -1, range, bearing, valid]``.
    beacons : BeaconMap
        The beacons.
    """

    trajectory: Trajectory
    time: NDArray[np.float64]
    truth: NDArray[np.float64]
    estimate: NDArray[np.float64]
    odometry: NDArray[np.float64]
    covariance: NDArray[np.float64]
    nis: NDArray[np.float64]
    nis_dof: NDArray[np.float64]
    readings: NDArray[np.float64]
    beacons: BeaconMap

    @property
    def nees(self) -> NDArray[np.float64]:
        """NEES of each sample (3 degrees of freedom)."""
        return nees(self.truth, self.estimate, self.covariance)

    @property
    def position_error(self) -> NDArray[np.float64]:
        """Distance between estimated and true position at each sample [m]."""
        d = self.estimate[:, :2] - self.truth[:, :2]
        return np.asarray(np.hypot(d[:, 0], d[:, 1]))

    @property
    def odometry_error(self) -> NDArray[np.float64]:
        """Distance between odometry and true position at each sample [m]."""
        d = self.odometry[:, :2] - self.truth[:, :2]
        return np.asarray(np.hypot(d[:, 0], d[:, 1]))

    def summary(self) -> dict[str, Any]:
        """The trajectory's summary plus the filter's final and largest errors."""
        out = self.trajectory.summary()
        pe, oe = self.position_error, self.odometry_error
        out["estimate_error_final"] = float(pe[-1])
        out["estimate_error_max"] = float(pe.max())
        out["odometry_error_final"] = float(oe[-1])
        return out


def run_estimated(
    scenario: Scenario,
    estimator: Estimator,
    beacons: BeaconMap,
    sensor: BeaconSensor,
    *,
    feedback: Feedback = "estimate",
    kidnap: tuple[float, tuple[float, float, float]] | None = None,
) -> EstimatedRun:
    """Run ``scenario`` with ``estimator`` fusing its ticks and the beacon readings.

    Parameters
    ----------
    scenario : Scenario
        What to run (its ``sim.feedback`` is replaced by ``feedback``).
    estimator : EKF or ParticleFilter
        The filter (prior: ``estimator.initial_pose`` or the scenario's start).
    beacons : BeaconMap
        The landmarks.
    sensor : BeaconSensor
        What measures them (from the true pose, every control sample).
    feedback : {"estimate", "odometry", "truth"}
        The pose the controller drives on.
    kidnap : (float, (float, float, float)) or None
        ``(t, pose)``: at time ``t`` [s] the robot is carried to ``pose`` without the
        filter or the odometry noticing.

    Returns
    -------
    EstimatedRun
    """
    if not isinstance(scenario, Scenario):
        raise ParameterError(f"run_estimated() takes a Scenario, got {type(scenario).__name__}")
    if not isinstance(estimator, EKF | ParticleFilter):
        raise ParameterError(
            f"estimator must be an EKF or a ParticleFilter, got {type(estimator).__name__}"
        )
    if feedback not in ("estimate", "odometry", "truth"):
        raise ParameterError(f"feedback must be estimate, odometry or truth, got {feedback!r}")
    kid_k = -1
    kid_pose = np.zeros(3)
    if kidnap is not None:
        try:
            t_k, pose_k = float(kidnap[0]), np.array(kidnap[1], dtype=float)
        except (TypeError, ValueError, IndexError):
            raise ParameterError(f"kidnap must be (t, [x, y, theta]), got {kidnap!r}") from None
        if pose_k.shape != (3,) or not np.isfinite(pose_k).all() or not t_k >= 0:
            raise ParameterError(f"kidnap must be (t >= 0, [x, y, theta]), got {kidnap!r}")
        kid_k, kid_pose = math.ceil(t_k / scenario.sim.dt - 1e-9), pose_k
    s = scenario.sim
    p = pack_params(scenario)
    n_steps, ce, re = s.n_steps, s.control_every, s.record_every
    assert scenario.world is not None
    w, sensors = scenario.world.arrays, pack_sensors(scenario.sensors)
    width = K.N_REC + sensors.shape[0]
    rows = n_steps // re + 2
    rec = np.zeros((rows, width))
    events = np.zeros((K.MAX_EVENTS, 3))
    obs = np.zeros(obs_size(sensors.shape[0]))
    st = np.zeros(K.STATE_SIZE)
    goal = goal_vector(scenario.goal)
    g_user = np.array(scenario.goal)
    start = np.array(scenario.start, dtype=float)
    key = run_key(s.seed)
    ep = pack_estimator(estimator, beacons, sensor, scenario.robot, scenario.start)
    nb = len(beacons)
    ex = np.zeros(F.state_size(int(ep[F.E_KIND]), int(ep[F.E_NPART])))
    F.estimator_init(ex, ep, key)
    ctrl = as_controller(scenario.controller)
    ctrl.reset()
    n_samples = -(-n_steps // ce) + 1
    out_t = np.zeros(n_samples)
    out_truth = np.zeros((n_samples, 3))
    out_est = np.zeros((n_samples, 3))
    out_odo = np.zeros((n_samples, 3))
    out_cov = np.zeros((n_samples, 3, 3))
    out_nis = np.zeros(n_samples)
    out_dof = np.zeros(n_samples)
    out_z = np.zeros((n_samples, nb, Z_FIELDS))
    dt = s.dt
    empty = np.zeros(1)
    none, no_rec = np.zeros(0), np.zeros((0, len(F.EST_COLUMNS)))  # the kernel's own filter: off
    K.init_state(st, start)
    k, row, i = 0, 0, 0
    step, sample, set_command = F.estimator_step, K.sample_odometry, K.set_command
    block = obs[OBS_HEADER:]
    from ..sim.simulate import _command

    while k < n_steps:
        if sensors.shape[0] > 0:
            sense_all(
                w, sensors, st[K.S_X], st[K.S_Y], st[K.S_TH], key, K.SENSE_COUNTER + k * 128, block
            )
        sample(st, p)
        step(ex, ep, st[K.S_SAMPLE_TL], st[K.S_SAMPLE_TR], st[K.S_X], st[K.S_Y], st[K.S_TH], key, k)
        out_t[i] = k * dt
        out_truth[i] = st[K.S_X : K.S_TH + 1]
        out_odo[i] = st[K.S_XO : K.S_THO + 1]
        out_est[i] = ex[F.X_MEAN : F.X_MEAN + 3]
        out_cov[i] = ex[F.X_COV : F.X_COV + 9].reshape(3, 3)
        out_nis[i] = ex[F.X_NIS]
        out_dof[i] = ex[F.X_NIS_DOF]
        out_z[i] = ex[F.X_Z : F.X_Z + Z_FIELDS * nb].reshape(nb, Z_FIELDS)
        i += 1
        if feedback == "estimate":
            pose = ex[F.X_MEAN : F.X_MEAN + 3].copy()
        elif feedback == "odometry":
            pose = st[K.S_XO : K.S_THO + 1].copy()
        else:
            pose = st[K.S_X : K.S_TH + 1].copy()
        v, om, mode = _command(ctrl(Observation(k * dt, dt * ce, pose, g_user, block.copy())))
        set_command(st, p, v, om)
        K.note_mode(st, events, k * dt, float(mode))
        k_end = min(k + ce, n_steps)
        if k < kid_k <= k_end:
            k_end = kid_k
        k, row = K.advance(
            st,
            p,
            0,
            empty,
            empty,
            goal,
            k,
            k_end,
            ce,
            re,
            key,
            rec,
            row,
            events,
            w,
            sensors,
            obs,
            none,
            none,
            no_rec,
        )
        if k == kid_k:
            st[K.S_X : K.S_TH + 1] = kid_pose
        if st[K.S_STATUS] != K.STATUS_RUNNING:
            break
    rows_used = int(K.finish(st, n_steps, k, rec, row, obs))
    from ..sim.simulate import _trajectory

    traj = _trajectory(scenario, st, rec, rows_used, events)
    return EstimatedRun(
        trajectory=traj,
        time=out_t[:i],
        truth=out_truth[:i],
        estimate=out_est[:i],
        odometry=out_odo[:i],
        covariance=out_cov[:i],
        nis=out_nis[:i],
        nis_dof=out_dof[:i],
        readings=out_z[:i],
        beacons=beacons,
    )

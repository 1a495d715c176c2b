"""The offline engine: scenario → truth → sensors (→ estimator → detector) in one loop, no ROS.

The ROS engine moves the same values through topics; both call the same core, so for a given
scenario they produce the same numbers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from rail_adhesion.detection.detector import AdhesionEvent, detect_batch
from rail_adhesion.estimation.estimator import CreepForceEstimate, TrackInputs
from rail_adhesion.estimation.response_bank import BANK_SENSORS
from rail_adhesion.io.stamps import seconds_to_ns_array
from rail_adhesion.pipeline.stages import (
    BOGIE_IMU,
    DEFLECTION,
    POSITION,
    WHEELSET_IMU,
    DetectorStage,
    EstimatorStage,
    SensorMessage,
)
from rail_adhesion.scenario.loader import Scenario
from rail_adhesion.sim.dynamics import Simulator, TruthRecord
from rail_adhesion.sim.sensors import SensorSuite


@dataclass
class SimulationRun:
    """Truth and sensor readings of one scenario at the sensor rate."""

    scenario: Scenario
    truth: TruthRecord
    readings: dict[str, np.ndarray]
    sensor_variances: dict[str, float] = field(default_factory=dict)
    _stamps_ns: list[int] | None = field(default=None, init=False, repr=False, compare=False)


def simulate(scenario: Scenario, progress: Callable[[float], None] | None = None
             ) -> SimulationRun:
    """Integrate the scenario's route and read every sensor at every sample.

    ``progress`` is called with the fraction done (0..1) as the simulator finishes each chunk.
    """
    simulator = Simulator.from_scenario(scenario)
    sensors = SensorSuite.from_scenario(scenario)
    truth = simulator.run(progress)
    readings = sensors.measure(truth)
    variances = {name: spec.white_std**2 for name, spec in sensors.specs.items()}
    if progress is not None:
        progress(1.0)
    return SimulationRun(scenario, truth, readings, variances)


def sample_stamps_ns(run: SimulationRun) -> list[int]:
    """Header stamps of the run's samples [ns] (the nodes' rounding rule), computed once."""

    if run._stamps_ns is None or len(run._stamps_ns) != len(run.truth.t_s):
        run._stamps_ns = seconds_to_ns_array(run.truth.t_s).tolist()
    return run._stamps_ns


def _sensor_columns(run: SimulationRun) -> dict:
    """The two readings of each sensor topic kind, in the pipeline's kind order."""

    r = run.readings
    return {
        POSITION: (r["odometry_chainage"], r["odometry_speed"]),
        WHEELSET_IMU: (r["wheelset_gyro"], r["wheelset_accelerometer"]),
        BOGIE_IMU: (r["bogie_gyro"], r["bogie_accelerometer"]),
        DEFLECTION: (r["suspension_lateral_deflection"], r["suspension_yaw_deflection"]),
    }


def sensor_messages(run: SimulationRun):
    """The run's sensor messages in the pipeline's canonical order (time, then kind)."""

    stamps = sample_stamps_ns(run)
    lists = [(kind, a.tolist(), b.tolist()) for kind, (a, b) in _sensor_columns(run).items()]
    for k, t_ns in enumerate(stamps):
        yield [SensorMessage(kind, t_ns, a[k], b[k]) for kind, a, b in lists]


@dataclass
class EstimateRecord:
    """One creep-force estimate per sample time (after all of its sensor messages), as columns.

    ``estimates`` gives the same values as
    :class:`~rail_adhesion.estimation.estimator.CreepForceEstimate`
    objects (the message path keeps them; the batch path builds them only when asked, since
    nothing on the offline path needs them: the detector and the recorder read the columns).
    """

    t_ns: np.ndarray
    chainage_m: np.ndarray
    lateral_force_n: np.ndarray
    yaw_moment_nm: np.ndarray
    force_covariance: np.ndarray  # (n, 2, 2)
    creepage_lateral: np.ndarray
    creepage_longitudinal_left: np.ndarray
    state: np.ndarray  # (n, 8)
    state_variance: np.ndarray  # (n, 8)
    nis: np.ndarray
    nis_dof: np.ndarray
    response_log_likelihood: np.ndarray  # (n, 4), NaN where the bank gave none
    response_nis: np.ndarray  # (n, 4)
    calibrated: np.ndarray  # (n,) bool
    sensor: list[str]  # the last message's sensor name(s) of each estimate
    _estimates: list | None = field(default=None, repr=False, compare=False)
    _build: Callable[[int, int], list] | None = field(default=None, repr=False,
                                                       compare=False)

    def __len__(self) -> int:
        return int(self.t_ns.size)

    @property
    def estimates(self) -> list:
        """Every estimate as a ``CreepForceEstimate`` (built on first use by a batch record)."""
        if self._estimates is None:
            self._estimates = self._build(0, len(self)) if self._build is not None else []
        return self._estimates

    def estimate_at(self, k: int):
        """Estimate ``k`` as a ``CreepForceEstimate``, without building the others."""
        if self._estimates is not None or self._build is None:
            return self.estimates[k]
        return self._build(k, k + 1)[0]

    @classmethod
    def from_estimates(cls, t_ns: list[int], estimates: list) -> EstimateRecord:
        def col(name):
            return np.array([getattr(e, name) for e in estimates], dtype=float)

        return cls(
            t_ns=np.asarray(t_ns, dtype=np.int64), chainage_m=col("chainage_m"),
            lateral_force_n=col("lateral_force_n"), yaw_moment_nm=col("yaw_moment_nm"),
            force_covariance=np.array([e.force_covariance for e in estimates]).reshape(-1, 2, 2),
            creepage_lateral=col("creepage_lateral"),
            creepage_longitudinal_left=col("creepage_longitudinal_left"),
            state=np.array([e.state for e in estimates]).reshape(-1, 8),
            state_variance=np.array([e.state_variance for e in estimates]).reshape(-1, 8),
            nis=col("nis"), nis_dof=col("nis_dof"),
            response_log_likelihood=np.array(
                [e.response_log_likelihood for e in estimates], float).reshape(-1, 4),
            response_nis=np.array([e.response_nis for e in estimates], float).reshape(-1, 4),
            calibrated=np.array([bool(e.calibrated) for e in estimates], dtype=bool),
            sensor=[e.sensor for e in estimates], _estimates=list(estimates))


def estimate(run: SimulationRun, config=None, progress: Callable[[float], None] | None = None,
             batch: bool | None = None) -> EstimateRecord:
    """Run the estimator stage over the run's sensor messages (the ROS node's code path).

    ``batch`` (default: with the numpy backend) runs the filter over the whole run at once —
    :meth:`~rail_adhesion.estimation.estimator.CreepForceEstimator.run_sampled_data_batch`
    (compiled) in
    ``mode: sampled_data``, :meth:`~rail_adhesion.estimation.estimator.CreepForceEstimator.
    run_steady_state_batch` in ``mode: steady_state`` — when the run allows it: every message
    accepted by the fault guard as it is, uniform stamps (steady_state: no divergence reset).
    It gives the estimates of the message-by-message path — sampled_data bit for bit,
    steady_state to rounding — and the same counters (tests/test_engine_batch.py); otherwise
    that path runs.
    """

    scenario = run.scenario
    stage = EstimatorStage(scenario.vehicle, scenario.track, config, scenario.sensors.rate_hz)
    cfg = stage.estimator.config
    if batch is None:
        batch = cfg.backend == "numpy"
    if batch:
        record = _estimate_batch(run, stage)
        if record is not None:
            if progress is not None:
                progress(1.0)
            return record
        stage = EstimatorStage(scenario.vehicle, scenario.track, config,
                               scenario.sensors.rate_hz)
    stamps, outs = [], []
    n = len(run.truth)
    every = max(1, n // 50)
    for k, group in enumerate(sensor_messages(run)):
        out = stage.feed_group(group)
        if out is not None:
            stamps.append(group[0].t_ns)
            outs.append(out)
        if progress is not None and k % every == 0:
            progress(k / n)
    return EstimateRecord.from_estimates(stamps, outs)


def _estimate_batch(run: SimulationRun, stage) -> EstimateRecord | None:
    """The batch path of :func:`estimate`, or None when the run needs the message-by-message
    path (a fault-guard verdict other than "accept as is", a block the stage would not apply,
    non-uniform stamps; steady_state: a divergence reset)."""

    est = stage.estimator
    t_ns = sample_stamps_ns(run)
    if not stage.guard.accepts_unchanged(t_ns, _sensor_columns(run)):
        return None
    r = run.readings
    names = [s for s in est.sensors if s != "lateral_pseudo"]
    if any(s not in stage.enabled or s not in r for s in names):
        return None
    t_s = np.array([k * 1e-9 for k in t_ns])
    run_batch = (est.run_steady_state_batch if est.config.mode == "steady_state"
                 else est.run_sampled_data_batch)
    try:
        b = run_batch(t_s, r["odometry_chainage"], r["odometry_speed"], {s: r[s] for s in names})
    except ValueError:
        return None
    if not (np.isfinite(b.state).all() and np.isfinite(b.force_covariance).all()
            and np.isfinite(b.state_variance).all()):
        return None  # the stage would restart the filter there: the message path handles it
    n = t_s.size
    # the message-by-message path keeps the estimate after each stamp's last message: the
    # deflection message, whose blocks give its innovation, NIS and sensor name
    last = [s for s in ("suspension_lateral_deflection", "suspension_yaw_deflection")
            if s in names]
    cols = [names.index(s) for s in last]
    sensor = "+".join(last)
    ll = np.full((n, 4), np.nan)
    q = np.full((n, 4), np.nan)
    bank = est.response_bank
    if bank is not None:

        bcols = [names.index(s) for s in BANK_SENSORS]
        a_nc, vk, dvk, kappa, cant = b.inputs_now
        batch = bank.run_batch(t_s, b.corrected[:, bcols], a_nc, vk, dvk, cant,
                               r["odometry_speed"])
        if batch is not None:
            ll, q = batch
        else:  # restarts inside the run (speed model, gaps): sample by sample
            zc = b.corrected[:, bcols].tolist()
            a_nc, vk, dvk, kappa, cant = (a.tolist() for a in b.inputs_now)
            speed = np.asarray(r["odometry_speed"], float).tolist()
            for k, tk in enumerate(t_s.tolist()):
                inp = TrackInputs(a_nc[k], vk[k], dvk[k], kappa[k], cant[k], speed[k])
                res = bank.update(tk, zc[k], inp)
                if res is not None:
                    ll[k], q[k] = res
    xc = np.asarray(r["odometry_chainage"], dtype=float)
    fc = np.asarray(b.force_covariance, dtype=float).reshape(n, 2, 2)
    var = np.asarray(b.state_variance, dtype=float).reshape(n, 8)
    innov = b.innovation[:, cols]
    nis = b.nis[:, cols].sum(axis=1)
    sy = np.where(np.isfinite(b.creepage_lateral), b.creepage_lateral, 0.0)
    sx = np.where(np.isfinite(b.creepage_longitudinal_left), b.creepage_longitudinal_left, 0.0)
    # the message path reports a bank output only when all four are finite, else NaN
    ll[~np.isfinite(ll[:, 0])] = np.nan
    q[~np.isfinite(q[:, 0])] = np.nan
    # the output's degrees of freedom: the deflection blocks applied (all, without a gate)
    dof = (b.applied[:, cols].sum(axis=1) if b.applied is not None
           else np.full(n, len(cols))).astype(np.int64)
    zeros = np.zeros(n, dtype=np.int64)
    rejected = b.rejected_updates if b.rejected_updates is not None else zeros
    repairs = b.covariance_repairs if b.covariance_repairs is not None else zeros
    resets = b.resets if b.resets is not None else zeros
    reset = b.reset if b.reset is not None else np.zeros(n, dtype=bool)
    cal = np.asarray(b.calibrated, dtype=bool)

    def build(lo: int, hi: int) -> list:
        """CreepForceEstimate objects lo..hi-1, as the message path would have made them."""
        ts, xk, fy = t_s[lo:hi].tolist(), xc[lo:hi].tolist(), b.lateral_force_n[lo:hi].tolist()
        mz, nk = b.yaw_moment_nm[lo:hi].tolist(), nis[lo:hi].tolist()
        syk, sxk, calk = sy[lo:hi].tolist(), sx[lo:hi].tolist(), cal[lo:hi].tolist()
        dofk, rejk = dof[lo:hi].tolist(), rejected[lo:hi].tolist()
        repk, resk, rk = repairs[lo:hi].tolist(), resets[lo:hi].tolist(), reset[lo:hi].tolist()
        rates = b.force_rate[lo:hi].tolist()
        llk = [tuple(row) for row in ll[lo:hi].tolist()]
        qk = [tuple(row) for row in q[lo:hi].tolist()]
        return [CreepForceEstimate(ts[i], xk[i], sensor, fy[i], mz[i], fc[lo + i],
                                   b.state[lo + i], var[lo + i], syk[i], sxk[i], innov[lo + i],
                                   nk[i], dofk[i], repk[i], calk[i], b.sensor_offsets(lo + i),
                                   rejk[i], 0, resk[i], rk[i], (rates[i][0], rates[i][1]),
                                   llk[i], qk[i])
                for i in range(hi - lo)]

    return EstimateRecord(
        t_ns=np.asarray(t_ns, dtype=np.int64), chainage_m=xc,
        lateral_force_n=np.asarray(b.lateral_force_n, dtype=float),
        yaw_moment_nm=np.asarray(b.yaw_moment_nm, dtype=float),
        force_covariance=fc.copy(), creepage_lateral=sy, creepage_longitudinal_left=sx,
        state=np.asarray(b.state, dtype=float).reshape(-1, 8), state_variance=var.copy(),
        nis=nis, nis_dof=dof.astype(float),
        response_log_likelihood=ll, response_nis=q, calibrated=cal, sensor=[sensor] * n,
        _build=build)


def detect(run: SimulationRun, estimates: EstimateRecord, config=None) -> list:
    """Run the detector over the estimates; the outputs (AdhesionState and AdhesionEvent, in
    publication order). The whole record at once
    (:func:`~rail_adhesion.detection.detector.detect_batch`
    — the same additions in the same order as the detector node's message-by-message
    ``DetectorStage.feed``, so the same outputs; tests/test_engine_batch.py)."""

    scenario = run.scenario
    return detect_batch(scenario.vehicle, scenario.track, config, estimates.t_ns * 1e-9,
                        estimates.chainage_m, estimates.lateral_force_n,
                        estimates.yaw_moment_nm, estimates.creepage_lateral,
                        estimates.creepage_longitudinal_left, estimates.force_covariance,
                        response_log_likelihood=estimates.response_log_likelihood,
                        response_nis=estimates.response_nis)


def detect_per_estimate(run: SimulationRun, estimates: EstimateRecord, config=None) -> list:
    """:func:`detect` one estimate at a time through the detector node's ``DetectorStage``."""

    scenario = run.scenario
    stage = DetectorStage(scenario.vehicle, scenario.track, config)
    outputs = []
    cov = estimates.force_covariance.tolist()
    ll = [tuple(row) for row in estimates.response_log_likelihood.tolist()]
    q = [tuple(row) for row in estimates.response_nis.tolist()]
    for k, (t_ns, x, fy, mz, sy, sx) in enumerate(zip(
            estimates.t_ns.tolist(), estimates.chainage_m.tolist(),
            estimates.lateral_force_n.tolist(), estimates.yaw_moment_nm.tolist(),
            estimates.creepage_lateral.tolist(), estimates.creepage_longitudinal_left.tolist(),
            strict=True)):
        outputs += stage.feed(t_ns * 1e-9, x, fy, mz, sy, sx, cov[k], ll[k], q[k])
    outputs += stage.finish()
    return outputs


@dataclass
class PipelineRun:
    """Everything one offline run produced."""

    simulation: SimulationRun
    estimates: EstimateRecord
    detections: list

    @property
    def events(self) -> list:

        return [d for d in self.detections if isinstance(d, AdhesionEvent)]


def run_offline(scenario: Scenario, estimator_config=None, detector_config=None,
                progress: Callable[[float], None] | None = None) -> PipelineRun:
    """Simulate, estimate and detect in one process (no ROS)."""

    def part(lo, hi):
        return None if progress is None else (lambda f: progress(lo + (hi - lo) * f))

    simulation = simulate(scenario, part(0.0, 0.3))
    estimates = estimate(simulation, estimator_config, part(0.3, 0.95))
    detections = detect(simulation, estimates, detector_config)
    if progress is not None:
        progress(1.0)
    return PipelineRun(simulation, estimates, detections)

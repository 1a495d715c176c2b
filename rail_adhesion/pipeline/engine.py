"""The offline engine: scenario → truth → sensors (→ estimator → detector) in one loop, no ROS.

The ROS engine moves the same values through topics; both call the same core, so for a given
scenario they produce the same numbers.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from rail_adhesion.detection.detector import AdhesionEvent, detect_batch
from rail_adhesion.estimation.estimator import TrackInputs
from rail_adhesion.estimation.load_weigh import vehicle_with_load
from rail_adhesion.estimation.positioning import PositioningConfig
from rail_adhesion.estimation.records import Health, make_estimate
from rail_adhesion.estimation.response_bank import BANK_SENSORS
from rail_adhesion.estimation.track_matching import (
    SOURCES,
    grid_track,
    load_track_match_config,
    onboard_profile,
)
from rail_adhesion.io.stamps import seconds_to_ns_array
from rail_adhesion.pipeline.positioning import place_run_outputs, run_readings, train_position
from rail_adhesion.pipeline.stages import (
    BOGIE_IMU,
    DEFLECTION,
    DEMAND,
    POSITION,
    REFERENCE_SPEED,
    TACHO,
    WHEELSET_IMU,
    DetectorStage,
    EstimatorStage,
    SensorMessage,
)
from rail_adhesion.scenario.loader import Scenario
from rail_adhesion.sim.dynamics import TruthRecord
from rail_adhesion.sim.longitudinal import simulator_for
from rail_adhesion.sim.sensors import LoadWeigh, SensorSuite, load_weigh


@dataclass
class SimulationRun:
    """Truth and sensor readings of one scenario at the sensor rate (a replayed bag's
    readings have no truth: their stamps are given)."""

    scenario: Scenario
    truth: TruthRecord
    readings: dict[str, np.ndarray]
    sensor_variances: dict[str, float] = field(default_factory=dict)
    load_weigh: LoadWeigh | None = None  # /vehicle/axle_load (None: the train has none)
    track_source: str = "database"  # track_matching.SOURCES: where κ, θ_c are read from
    #: the train's position (estimator.md §7.14; None: config/positioning.yaml)
    positioning: PositioningConfig | None = None
    _track: tuple | None = field(default=None, init=False, repr=False, compare=False)
    _stamps_ns: list[int] | None = field(default=None, init=False, repr=False, compare=False)


def simulate(scenario: Scenario, progress: Callable[[float], None] | None = None
             ) -> SimulationRun:
    """Integrate the scenario's route and read every sensor at every sample.

    ``progress`` is called with the fraction done (0..1) as the simulator finishes each chunk.
    """
    simulator = simulator_for(scenario)
    sensors = SensorSuite.from_scenario(scenario)
    truth = simulator.run(progress)
    readings = sensors.measure(truth)
    variances = {name: spec.white_std**2 for name, spec in sensors.specs.items()}
    if scenario.varying_speed:  # tachometer and reference speed (physics.md §4.6)
        readings.update(longitudinal_readings(sensors, truth))
        variances.update({name: spec.white_std**2
                          for name, spec in sensors.longitudinal_specs.items()})
    if progress is not None:
        progress(1.0)
    return SimulationRun(scenario, truth, readings, variances, load_weigh(scenario))


def longitudinal_readings(sensors: SensorSuite, truth: TruthRecord) -> dict[str, np.ndarray]:
    """The tachometer and the reference speed (noisy, their streams going on), and the control
    system's demand and WSP state as /vehicle/demand carries them (physics.md §4.6)."""
    out = sensors.measure_longitudinal(truth)
    out["traction_demand"] = np.asarray(truth.traction_demand_n, dtype=float)
    out["wsp_active"] = (np.asarray(truth.wsp_active) != 0).astype(float)
    return out


#: the readings of the longitudinal kinds, (a, b) as the stage takes them
LONGITUDINAL_READINGS = {TACHO: ("axle_tacho", "axle_tacho"),
                         REFERENCE_SPEED: ("reference_speed", "reference_speed"),
                         DEMAND: ("traction_demand", "wsp_active")}


def measured_vehicle(run: SimulationRun):
    """The nominal vehicle with the run's load-weigh reading, what the estimator and the
    detector use (estimation/load_weigh.py)."""
    lw = run.load_weigh
    return vehicle_with_load(run.scenario.vehicle, None if lw is None else lw.load_n)


def track_in_use(run: SimulationRun):
    """(track, on-board profile, match) the estimator and detector read κ and θ_c from: the
    database as stored, the database map-matched to the on-board profile, or the on-board
    profile alone (estimation/track_matching.py; computed once per run)."""
    if run._track is None or run._track[0] != run.track_source:
        if run.track_source not in SOURCES:
            raise ValueError(f"track source must be one of {SOURCES} (got {run.track_source!r})")
        if run.track_source == "database":
            run._track = ("database", run.scenario.database_track, None, None)
            return run._track[1:]
        cfg = load_track_match_config()
        r = run.readings
        profile = onboard_profile(r["odometry_chainage"], r["odometry_speed"], r["bogie_gyro"],
                                  r["bogie_accelerometer"], cfg,
                                  float(run.scenario.vehicle.gravity_mps2))
        track, match = grid_track(run.track_source, profile, run.scenario.database_track, cfg)
        run._track = (run.track_source, track, profile, match)
    return run._track[1:]


def _estimator_stage(run: SimulationRun, config) -> EstimatorStage:
    """The estimator stage of a run: nominal vehicle, database track, the load-weigh reading
    published at the first stamp (applied before the first sensor message, as the node does)."""
    scenario = run.scenario
    stage = EstimatorStage(scenario.vehicle, track_in_use(run)[0], config,
                           scenario.sensors.rate_hz)
    if run.load_weigh is not None:
        stage.set_axle_load(run.load_weigh.load_n, run.load_weigh.variance_n2)
    return stage


def sample_stamps_ns(run: SimulationRun) -> list[int]:
    """Header stamps of the run's samples [ns] (the nodes' rounding rule), computed once."""

    if run._stamps_ns is None or (run.truth is not None
                                  and len(run._stamps_ns) != len(run.truth.t_s)):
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
    r, var = run.readings, run.sensor_variances
    if "axle_tacho" in r:  # the message's variance with each tachometer / reference reading
        n = len(stamps)
        for kind, (a, b) in LONGITUDINAL_READINGS.items():
            second = r[b].tolist() if kind == DEMAND else [var.get(b, 0.0)] * n
            lists.append((kind, r[a].tolist(), second))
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
    #: (n, 6) the longitudinal channel (LongitudinalOutput fields, WSP as 1/0), None without it
    longitudinal: np.ndarray | None = None
    #: (n,) bool, whether each estimate may be judged (CreepForceEstimate.valid; None: all)
    valid: np.ndarray | None = None
    #: the identification per closed block, (stamp [s], Identification, in use), when the
    #: estimator ran one (docs/estimator.md §7.12): of the run, not a per-estimate column
    _identification: list | None = field(default=None, repr=False, compare=False)
    _estimates: list | None = field(default=None, repr=False, compare=False)
    _build: Callable[[int, int], list] | None = field(default=None, repr=False,
                                                       compare=False)

    def __len__(self) -> int:
        return int(self.t_ns.size)

    @property
    def identification(self) -> list | None:
        """The run's identification snapshots (stamp [s], Identification, in use), or None."""
        return self._identification

    @identification.setter
    def identification(self, snapshots: list | None) -> None:
        self._identification = snapshots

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
            sensor=[e.sensor for e in estimates], _estimates=list(estimates),
            longitudinal=longitudinal_array([e.longitudinal for e in estimates]),
            valid=np.array([e.valid for e in estimates], dtype=bool))


def estimate(run: SimulationRun, config=None, progress: Callable[[float], None] | None = None,
             batch: bool | None = None) -> EstimateRecord:
    """Run the estimator stage over the run's sensor messages (the ROS node's code path).

    ``batch`` (default: with the numpy backend) runs the filter over the whole run at once —
    :meth:`~rail_adhesion.estimation.estimator.CreepForceEstimator.run_batch`, the compiled
    step of the message path over the run — when the run allows it: every message accepted by
    the fault guard as it is, uniform stamps. It gives the estimates and counters of the
    message-by-message path bit for bit (tests/test_engine_batch.py); otherwise that path
    runs.
    """

    # the nominal vehicle and the database track: what the train knows (never the truth)
    stage = _estimator_stage(run, config)
    cfg = stage.estimator.config
    if batch is None:
        batch = cfg.backend == "numpy"
    if batch:
        record = _estimate_batch(run, stage)
        if record is not None:
            if progress is not None:
                progress(1.0)
            record.identification = _identification_of(stage)
            return record
        stage = _estimator_stage(run, config)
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
    record = EstimateRecord.from_estimates(stamps, outs)
    record.identification = _identification_of(stage)
    return record


def _identification_of(stage) -> list | None:
    """The stage's identification snapshots so far (None: it runs none)."""
    return stage.identification.drain() if stage.identification is not None else None


def _estimate_batch(run: SimulationRun, stage, resume: bool = False,
                    checked: bool = False) -> EstimateRecord | None:
    """The batch path of :func:`estimate`, or None when the run needs the message-by-message
    path (a fault-guard verdict other than "accept as is", a block the stage would not apply,
    non-uniform stamps, a non-finite estimate). ``resume``: ``run`` is the next part of the
    run the stage's estimator has been running on (:mod:`rail_adhesion.pipeline.stream`);
    ``checked``: the caller has put the samples through the guard's predicate."""

    est = stage.estimator
    t_ns = sample_stamps_ns(run)
    if not checked and not stage.guard.accepts_unchanged(t_ns, _sensor_columns(run)):
        return None
    r = run.readings
    names = [s for s in est.sensors if s != "lateral_pseudo"]
    if any(s not in stage.enabled or s not in r for s in names):
        return None
    stamps_ns = np.asarray(t_ns, dtype=np.int64)  # once: the record's stamps and the seconds
    t_s = stamps_ns * 1e-9  # each k * 1e-9 (k < 2**53: an exact cast)
    xc, v = np.asarray(r["odometry_chainage"], float), np.asarray(r["odometry_speed"], float)
    readings = {s: np.asarray(r[s], float) for s in names}
    ident = stage.identification
    split = None
    if ident is not None:
        split = ident.feed(t_s, r["bogie_accelerometer"], r["suspension_lateral_deflection"], v,
                           est.track_inputs.over(xc, v)[3] if ident.pending else None)
    if split is None:
        record = _batch_part(stage, stamps_ns, t_s, xc, v, readings, resume)
    else:
        z3_z4 = (r["bogie_accelerometer"], r["suspension_lateral_deflection"])
        record = _batch_parts_at_switch(stage, split, stamps_ns, t_s, xc, v, readings, z3_z4,
                                        resume)
    if record is not None and "axle_tacho" in r:
        _add_longitudinal(record, run, stage, t_ns)
    return record


def _batch_parts_at_switch(stage, split: int, t_ns, t_s, xc, v, readings, z3_z4,
                           resume: bool) -> EstimateRecord | None:
    """:func:`_batch_part` before the stamp ``split`` where the estimator changes to the
    identified model (§7.12) and after it, as one record (``z3_z4``: the identifier's two
    readings over the run)."""
    ident = stage.identification
    first = _batch_part(stage, t_ns[:split], t_s[:split], xc[:split], v[:split],
                        {s: z[:split] for s, z in readings.items()}, resume)
    if first is None:
        return None
    stage.switch_model()  # §7.12: the identified stiffness from the next stamp on
    if split == t_s.size:
        return first
    ident.feed(t_s[split:], z3_z4[0][split:], z3_z4[1][split:], v[split:], None)
    rest = _batch_part(stage, t_ns[split:], t_s[split:], xc[split:], v[split:],
                       {s: z[split:] for s, z in readings.items()}, True)
    return None if rest is None else concat_records(first, rest)


def _batch_part(stage, t_ns, t_s, xc, v, readings, resume: bool) -> EstimateRecord | None:
    """The compiled batch over samples that the estimator's model holds for."""
    est = stage.estimator
    try:
        b = est.run_batch(t_s, xc, v, readings, resume)
    except ValueError:
        return None
    if not (np.isfinite(b.state).all() and np.isfinite(b.force_covariance).all()
            and np.isfinite(b.state_variance).all()):
        return None  # the stage would restart the filter there: the message path handles it
    ll, q = _batch_response(est, b, t_s, v, resume)
    valid = stage.validity.many(xc, b.reset, b.calibrated)
    return _batch_record(b, np.asarray(t_ns, dtype=np.int64), xc, ll, q, valid)


def longitudinal_array(outputs) -> np.ndarray | None:
    """The (n, 6) column block of longitudinal outputs (None where a stamp had none: NaN, no
    WSP); None when no estimate carries one."""
    if all(o is None for o in outputs):
        return None
    nan = (np.nan,) * 5 + (0.0,)
    return np.array([nan if o is None else tuple(o) for o in outputs], dtype=float
                    ).reshape(-1, 6)


def _add_longitudinal(record: EstimateRecord, run: SimulationRun, stage, t_ns: list) -> None:
    """The batch path's longitudinal channel: the stage's, over the part's stamps in order
    (the message path's numbers), attached to the record and to its estimates."""
    r = run.readings
    channel = stage.longitudinal_channel(run.sensor_variances.get("reference_speed", 0.0))
    outs = channel.run(t_ns, r["reference_speed"], r["axle_tacho"], r["traction_demand"],
                       (np.asarray(r["wsp_active"]) != 0.0).tolist())
    stage.longitudinal_received += 3 * len(outs)
    if outs:
        stage._lon = (t_ns[-1], outs[-1])
    record.longitudinal = longitudinal_array(outs)
    build = record._build

    def with_longitudinal(lo: int, hi: int) -> list:
        return [dataclasses.replace(e, longitudinal=outs[lo + i])
                for i, e in enumerate(build(lo, hi))]

    record._build = with_longitudinal


def concat_records(first: EstimateRecord, rest: EstimateRecord) -> EstimateRecord:
    """Two records of successive stamps as one."""
    n = len(first)
    cat = {f: np.concatenate([getattr(first, f), getattr(rest, f)]) for f in (
        "t_ns", "chainage_m", "lateral_force_n", "yaw_moment_nm", "force_covariance",
        "creepage_lateral", "creepage_longitudinal_left", "state", "state_variance", "nis",
        "nis_dof", "response_log_likelihood", "response_nis", "calibrated", "valid")}

    def part(record: EstimateRecord, lo: int, hi: int) -> list:
        if hi <= lo:
            return []
        if record._estimates is not None or record._build is None:
            return record.estimates[lo:hi]
        return record._build(lo, hi)

    def build(lo: int, hi: int) -> list:
        return part(first, lo, min(hi, n)) + part(rest, max(lo, n) - n, hi - n)

    return EstimateRecord(**cat, sensor=first.sensor + rest.sensor, _build=build)


def _batch_response(est, b, t_s, speed, resume: bool = False
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The response bank's log-likelihoods and NIS per sample (NaN where it gives none, or
    where not all four are finite, as the message path reports them); ``resume``: going on
    from the bank's state (a run in parts)."""
    n = t_s.size
    ll = np.full((n, 4), np.nan)
    q = np.full((n, 4), np.nan)
    bank = est.response_bank
    if bank is not None:
        zc = b.corrected[:, [list(b.sensors).index(s) for s in BANK_SENSORS]]
        a_nc, vk, dvk, _, cant = b.inputs_now
        whole = bank.run_batch(t_s, zc, a_nc, vk, dvk, cant, speed, resume)
        if whole is not None:
            ll, q = whole
        else:  # restarts inside the run (speed model, gaps): sample by sample
            rows, inputs = zc.tolist(), zip(*(a.tolist() for a in b.inputs_now),
                                            speed.tolist(), strict=True)
            for k, (tk, inp) in enumerate(zip(t_s.tolist(), inputs, strict=True)):
                res = bank.update(tk, rows[k], TrackInputs(*inp))
                if res is not None:
                    ll[k], q[k] = res
    ll[~np.isfinite(ll[:, 0])] = np.nan
    q[~np.isfinite(q[:, 0])] = np.nan
    return ll, q


def _batch_record(b, t_ns: np.ndarray, xc: np.ndarray, ll: np.ndarray, q: np.ndarray,
                  valid: np.ndarray) -> EstimateRecord:
    """The record of a batch run; the message-by-message path keeps the estimate after each
    stamp's last message, the deflection message, whose blocks give its innovation, NIS,
    degrees of freedom (the blocks applied) and sensor name."""
    n = t_ns.size
    last = [s for s in ("suspension_lateral_deflection", "suspension_yaw_deflection")
            if s in b.sensors]
    cols = [b.sensors.index(s) for s in last]
    sensor = "+".join(last)
    fc = np.asarray(b.force_covariance, dtype=float).reshape(n, 2, 2)
    var = np.asarray(b.state_variance, dtype=float).reshape(n, 8)
    innov = b.innovation[:, cols]
    nis = b.nis[:, cols].sum(axis=1)
    sy = np.where(np.isfinite(b.creepage_lateral), b.creepage_lateral, 0.0)
    sx = np.where(np.isfinite(b.creepage_longitudinal_left), b.creepage_longitudinal_left, 0.0)
    dof = b.applied[:, cols].sum(axis=1).astype(np.int64)
    cal = np.asarray(b.calibrated, dtype=bool)

    def build(lo: int, hi: int) -> list:
        """CreepForceEstimate objects lo..hi-1, as the message path would have made them."""
        cols = [a[lo:hi].tolist() for a in (
            b.t_s, xc, nis, sy, sx, cal, dof, b.rejected_updates, b.covariance_repairs,
            b.resets, b.reset)]
        rates = b.force_rate[lo:hi].tolist()
        llk, qk = ll[lo:hi].tolist(), q[lo:hi].tolist()
        out = []
        for i, (ts, xk, nk, syk, sxk, calk, dofk, rejk, repk, resk, rk) in enumerate(
                zip(*cols, strict=True)):
            k = lo + i
            health = Health(repk, rejk, 0, resk, rk)
            e = make_estimate(ts, xk, sensor, b.state[k], var[k], fc[k], (syk, sxk),
                              (rates[i][0], rates[i][1]), innov[k], nk, dofk, health, calk,
                              b.sensor_offsets(k), (tuple(llk[i]), tuple(qk[i])))
            e.valid = bool(valid[k])
            out.append(e)
        return out

    return EstimateRecord(
        t_ns=t_ns, chainage_m=xc,
        lateral_force_n=np.asarray(b.lateral_force_n, dtype=float),
        yaw_moment_nm=np.asarray(b.yaw_moment_nm, dtype=float),
        force_covariance=fc.copy(), creepage_lateral=sy, creepage_longitudinal_left=sx,
        state=np.asarray(b.state, dtype=float).reshape(-1, 8), state_variance=var.copy(),
        nis=nis, nis_dof=dof.astype(float),
        response_log_likelihood=ll, response_nis=q, calibrated=cal, sensor=[sensor] * n,
        _build=build, valid=np.asarray(valid, dtype=bool))


def detect(run: SimulationRun, estimates: EstimateRecord, config=None) -> list:
    """Run the detector over the estimates; the outputs (AdhesionState and AdhesionEvent, in
    publication order). The whole record at once
    (:func:`~rail_adhesion.detection.detector.detect_batch`
    — the same additions in the same order as the detector node's message-by-message
    ``DetectorStage.feed``, so the same outputs; tests/test_engine_batch.py)."""

    outputs = detect_batch(measured_vehicle(run), track_in_use(run)[0], config,
                           estimates.t_ns * 1e-9,
                           estimates.chainage_m, estimates.lateral_force_n,
                           estimates.yaw_moment_nm, estimates.creepage_lateral,
                           estimates.creepage_longitudinal_left, estimates.force_covariance,
                           response_log_likelihood=estimates.response_log_likelihood,
                           response_nis=estimates.response_nis,
                           longitudinal=estimates.longitudinal, valid=estimates.valid)
    # the reported chainage is the train's position (§7.14), the detector's own the odometry's
    return place_run_outputs(outputs, run, sample_stamps_ns(run), run.positioning)


def detect_per_estimate(run: SimulationRun, estimates: EstimateRecord, config=None) -> list:
    """:func:`detect` one estimate at a time through the detector node's ``DetectorStage``."""

    stage = DetectorStage(measured_vehicle(run), track_in_use(run)[0], config,
                          train_position(run.scenario.database_track, run.track_source,
                                         run.positioning))
    readings = zip(*(a.tolist() for a in run_readings(run, sample_stamps_ns(run))), strict=True)
    pending = next(readings, None)
    outputs = []
    cov = estimates.force_covariance.tolist()
    ll = [tuple(row) for row in estimates.response_log_likelihood.tolist()]
    q = [tuple(row) for row in estimates.response_nis.tolist()]
    lon = (estimates.longitudinal.tolist() if estimates.longitudinal is not None
           else [None] * len(estimates))
    valid = (np.ones(len(estimates), bool) if estimates.valid is None
             else estimates.valid).tolist()
    for k, (t_ns, x, fy, mz, sy, sx) in enumerate(zip(
            estimates.t_ns.tolist(), estimates.chainage_m.tolist(),
            estimates.lateral_force_n.tolist(), estimates.yaw_moment_nm.tolist(),
            estimates.creepage_lateral.tolist(), estimates.creepage_longitudinal_left.tolist(),
            strict=True)):
        while pending is not None and pending[0] <= t_ns:  # /train/position of the stamp first
            outputs += stage.add_position(*pending)
            pending = next(readings, None)
        outputs += stage.feed(t_ns * 1e-9, x, fy, mz, sy, sx, cov[k], ll[k], q[k], lon[k],
                              valid[k])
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
                progress: Callable[[float], None] | None = None,
                track_source: str | None = None) -> PipelineRun:
    """Simulate, estimate and detect in one process (no ROS). ``track_source`` (default: that
    of config/track_matching.yaml) is where the track inputs come from
    (:func:`track_in_use`)."""

    def part(lo, hi):
        return None if progress is None else (lambda f: progress(lo + (hi - lo) * f))

    simulation = simulate(scenario, part(0.0, 0.3))
    simulation.track_source = track_source or load_track_match_config().source
    estimates = estimate(simulation, estimator_config, part(0.3, 0.95))
    detections = detect(simulation, estimates, detector_config)
    if progress is not None:
        progress(1.0)
    return PipelineRun(simulation, estimates, detections)

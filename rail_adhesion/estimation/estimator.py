"""Creep-force estimator: sampled-data Kalman–Bucy filter on the §7.2 augmented model.

docs/estimator.md §7. The continuous filter of §7.4 (x̂̇ = A x̂ + B u + K(z − C x̂ − D u)) is run as its
exact sampled-data equivalent (§7.5b): between measurements the state and covariance are
propagated with Φ = expm(AΔt), Γ (zero-order-hold input) and the Van Loan Q_d; each sensor block
is applied on its own at its own time stamp with R_d = R_v/Δt_s, so asynchronous, multi-rate
and missing sensors need no special handling. ``mode: steady_state`` replaces the covariance
recursion by the CARE solution (§7.5a) and a constant gain per block.

:class:`CreepForceEstimator` keeps the clock, the track inputs (:mod:`.track_inputs`), the
auto-zero (:mod:`.calibration`) and the response bank (:mod:`.response_bank`), and hands every
time stamp to one filter: the compiled step (:mod:`.kalman_kernel`, ``backend: numpy``), or the
textbook reference on filterpy (:mod:`.filter`, ``backend: filterpy``). Offline,
:meth:`CreepForceEstimator.run_batch` runs the compiled step over a whole run at once
(:mod:`.batch`). Model and measurement blocks: :mod:`.model`; configuration:
``config/estimator.yaml``, loaded by :func:`load_estimator_config` (:mod:`.settings`).

Typical use (one call per sensor message, times in seconds, chainage and speed from odometry)::

    est = CreepForceEstimator(load_vehicle(), track=scenario.track)
    out = est.process_many({"wheelset_gyro": z1, "wheelset_accelerometer": z2}, t_s,
                           chainage_m, speed_mps)
    out.lateral_force_n, out.yaw_moment_nm, out.force_covariance
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rail_adhesion.config import ConfigError
from rail_adhesion.estimation.batch import run as run_batch
from rail_adhesion.estimation.calibration import OffsetCalibrator
from rail_adhesion.estimation.discrete import (
    Discrete,
    Discretisation,
    nonzero_pattern,
    steady_state_gains,
)
from rail_adhesion.estimation.model import (
    ANC_ERROR_NAME,
    FY,
    MZ,
    N_STATE,
    NOISE_NAMES,
    PSI,
    PSID,
    RATE_STATE_NAMES,
    SENSOR_BLOCKS,
    YD,
    AugmentedModel,
    ObservabilityReport,
    Y,
    augmented_model,
    creepages,
    observability_report,
)
from rail_adhesion.estimation.records import (
    BatchEstimate,
    CreepForceEstimate,
    Health,
    TrackInputs,
    make_estimate,
)
from rail_adhesion.estimation.response_bank import BANK_SENSORS, ResponseBank
from rail_adhesion.estimation.settings import (
    MODES,
    EstimatorConfig,
    SensorConfig,
    estimator_config_from_dict,
    load_estimator_config,
)
from rail_adhesion.estimation.track_inputs import TrackInputSource

__all__ = [
    "MODES",
    "BatchEstimate",
    "CreepForceEstimate",
    "CreepForceEstimator",
    "EstimatorConfig",
    "SensorConfig",
    "TrackInputs",
    "UnobservableSensorSetError",
    "estimator_config_from_dict",
    "load_estimator_config",
]


class UnobservableSensorSetError(ConfigError):
    """The configured sensor set cannot observe F_y and M_z (§7.3); ``modes`` lists why."""

    def __init__(self, source: str, report: ObservabilityReport) -> None:
        self.report = report
        modes = "; ".join(m.description for m in report.modes)
        super().__init__(
            source, "sensors",
            f"sensor set [{', '.join(report.sensors)}] cannot observe the creep forces: "
            f"unobservable mode {modes}",
        )


def _minus_d_u(z: float, cos_cant: bool, d_row: tuple | None, inputs: TrackInputs) -> float:
    """z − D(θ_c) u of one block, written out: D has at most one non-zero entry per block
    (the gyro's −cos θ_c on the track yaw rate, or a constant row)."""
    if cos_cant:
        return z - (-math.cos(inputs.cant_rad)) * inputs.track_yaw_rate_radps
    if d_row is not None:
        return z - (d_row[0] * inputs.cant_deficiency_mps2 + d_row[1] * inputs.track_yaw_rate_radps
                    + d_row[2] * inputs.track_yaw_accel_radps2)
    return z


def _counter(name: str, doc: str):
    """A property over one of the filter's health counters."""

    def get(self) -> int:
        return self.filter.count(name)

    def set(self, value: int) -> None:
        self.filter.set_count(name, value)

    return property(get, set, doc=doc)


class EstimatorSetup:
    """What :class:`CreepForceEstimator` is built of — the augmented model, the measurement
    blocks, the filter of its backend, the auto-zero, the response bank, the compiled stamp,
    the discretisation and the track inputs — and its reset; :class:`CreepForceEstimator`
    runs the stamps on them (its parameters are this class's)."""

    #: the reading blocks of a full stamp, grouped by message (wheelset IMU, suspended-mass
    #: IMU, deflection): the order the stage feeds them and the batch runs them
    STAMP_GROUPS = (("wheelset_gyro", "wheelset_accelerometer"), ("bogie_accelerometer",),
                    ("suspension_lateral_deflection", "suspension_yaw_deflection"))

    def __init__(self, vehicle, config: EstimatorConfig | None = None, track=None,
                 sensor_rates_hz: Mapping[str, float] | None = None) -> None:
        self.config = cfg = config if config is not None else load_estimator_config()
        self.vehicle = vehicle
        self.track = track
        self.model: AugmentedModel = augmented_model(
            vehicle, cfg.accel_roll_term, cfg.force_model.kinds, cfg.force_model.decays,
            # δa is seen through the lateral deflection (§7.2): without z4 it is left out
            cfg.force_model.cant_deficiency_error
            and "suspension_lateral_deflection" in cfg.enabled_sensors)
        self._n = self.model.n_state
        self._rate_index = {name: i for i, name in enumerate(self.model.state_names)
                            if name in RATE_STATE_NAMES}
        self._out_rate = tuple(self._rate_index.get(n) for n in RATE_STATE_NAMES)
        self.sensors = cfg.enabled_sensors
        self.observability = observability_report(self.model, self.sensors,
                                                   bias_robust=cfg.bias_robust_observability)
        if not self.observability.forces_observable:
            raise UnobservableSensorSetError(cfg.source, self.observability)
        self._gravity = float(vehicle.gravity_mps2)
        self._scales = self.model.scales
        self._scales_sq = self._scales[:N_STATE] ** 2
        self._force_scale_sq = np.outer(self._scales[FY:MZ + 1], self._scales[FY:MZ + 1])
        self._a_s, self._b_s, self._g_s = self.model.scaled()
        qw = np.array([cfg.process_noise.get(n, 0.0) for n in NOISE_NAMES])
        self._gqg_s = (self._g_s * qw) @ self._g_s.T
        self._setup_blocks(dict(sensor_rates_hz or {}))
        self.track_inputs = TrackInputSource(track, cfg.use_curve_inputs, self._gravity)
        self.discretisation = Discretisation(self._a_s, self._b_s, self._gqg_s,
                                             cfg.dt_relative_tolerance, cfg.dt_cache_size,
                                             cfg.max_predict_step_s)
        self.steady = self._steady_state() if cfg.mode == "steady_state" else None
        self.filter = self._make_filter()
        self.calibration = OffsetCalibrator(cfg.calibration, track, self.sensors)
        self.response_bank = self._make_response_bank(vehicle)
        self._compiled = None  # the fast backend's stamp as one compiled call
        self._whole = None
        if isinstance(self.filter, self._kk.FastFilter):
            from rail_adhesion.estimation import compiled_stamp as cs  # deferred: numba

            self._cs = cs
            self._compiled = cs.CompiledStamp(self._stamp_model(cs.StampModel))
            # the layout of a whole stamp (STAMP_GROUPS, every block enabled), else None
            whole = [dict.fromkeys(g, 0.0) for g in self.STAMP_GROUPS]
            self._whole = (self._compiled.layout(whole)
                           if all(s in self._block for g in self.STAMP_GROUPS for s in g)
                           else None)
        self.reset()

    def _stamp_model(self, stamp_model):
        """The :class:`~rail_adhesion.estimation.compiled_stamp.StampModel` of this estimator
        (``stamp_model`` the class: its module is loaded with numba)."""
        blocks = {s: (self._index[s], cos_cant, d_row)
                  for s, (_, cos_cant, d_row) in self._block.items()}
        m = self.model
        return stamp_model(
            self.filter, tuple(self.sensors), blocks,
            blocks.get("lateral_pseudo", (-1, False, None)),
            (m.half_spacing_m * m.rolling_radius_m, m.conicity), self._scales,
            self._force_scale_sq, self._out_rate, self.track_inputs.table,
            self.track_inputs.gravity_mps2, m, self.config.min_speed_mps, self.calibration,
            self.discretisation, self.response_bank)

    # -- set-up ----------------------------------------------------------------------------
    def _setup_blocks(self, rates: dict[str, float]) -> None:
        """Per enabled block: C̃ row, R_v, R_d at its rate, and what z − D u needs."""
        bad = set(rates) - set(SENSOR_BLOCKS)
        if bad:
            raise ValueError(f"sensor_rates_hz: unknown block(s) {sorted(bad)}")
        self._rate, self._rv, self._rd, self._c_s = {}, {}, {}, {}
        # per block: (pseudo, gyro cos θ_c term, constant D row as floats or None when zero)
        self._block: dict[str, tuple] = {}
        for name in self.sensors:
            sc = self.config.sensors[name]
            rate = float(rates.get(name, sc.rate_hz))
            if not rate > 0:
                raise ValueError(f"sensor_rates_hz[{name!r}] must be > 0")
            b = self.model.blocks[name]
            d = tuple(float(v) for v in b.d)
            self._rate[name] = rate
            self._rv[name] = sc.intensity
            self._rd[name] = sc.intensity * rate
            self._c_s[name] = b.c * self._scales
            self._block[name] = (b.pseudo, b.cos_cant_input, d if any(d) else None)
        self._index = {name: i for i, name in enumerate(self.sensors)}  # the filter's rows
        self._pseudo_row = self._index.get("lateral_pseudo", -1)

    def _steady_state(self):
        """CARE gains (:func:`~rail_adhesion.estimation.discrete.steady_state_gains`) for the
        enabled blocks at their configured intensities."""
        try:
            return steady_state_gains(self._a_s, self._gqg_s,
                                      np.array([self._c_s[n] for n in self.sensors]),
                                      [self._rv[n] for n in self.sensors],
                                      [self._rd[n] for n in self.sensors])
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ConfigError(self.config.source, "mode",
                              f"steady_state: no stabilising CARE solution ({exc})") from None

    def _kept_at_reset(self) -> int:
        """First state a divergence reset keeps: δa (its index), or the state count."""
        names = self.model.state_names
        return names.index(ANC_ERROR_NAME) if ANC_ERROR_NAME in names else len(names)

    def _make_filter(self):
        """The filter of ``backend``, with its gate settings and measurement blocks."""
        from rail_adhesion.estimation import kalman_kernel as kk  # deferred: numba ≈ 0.6 s

        cfg, gate, n, nb = self.config, self.config.gating, self._n, len(self.sensors)
        p0_force_var = np.diag(self._initial_p())[[FY, MZ]]
        steady = self.steady
        settings = kk.Gate(
            np.ascontiguousarray(steady.p if steady is not None else self._initial_p()),
            np.ascontiguousarray(gate.divergence_std_factor**2 * p0_force_var), FY, MZ,
            bool(gate.enabled), float(gate.nis_threshold), int(gate.max_consecutive_rejections),
            int(gate.divergence_window_updates), float(gate.divergence_nis_ratio),
            int(cfg.covariance_check_interval), steady is not None, self._kept_at_reset())
        c_rows = np.ascontiguousarray([self._c_s[s] for s in self.sensors], dtype=np.float64)
        blocks = kk.Blocks(
            c_rows, np.array([self._rd[s] for s in self.sensors], dtype=np.float64),
            steady.gain if steady is not None else np.zeros((nb, n)),
            steady.s if steady is not None else np.zeros(nb), nonzero_pattern(c_rows))
        nu = self._b_s.shape[1]
        self._no_predict = kk.Predict(np.zeros((n, n)), np.zeros((n, nu)), np.zeros((n, n)),
                                      np.zeros(nu), 0, np.zeros((n, n + 1), dtype=np.int64))
        self._kk = kk
        self._out = (np.empty(2 * nb), np.empty(2 * nb), np.empty(2 * nb, dtype=np.bool_))
        if cfg.backend == "filterpy":
            from rail_adhesion.estimation import filter as reference  # deferred: filterpy ≈ 2.2 s

            return reference.ReferenceFilter(n, settings, blocks)
        return kk.FastFilter(n, settings, blocks)

    def _make_response_bank(self, vehicle) -> ResponseBank | None:
        """The dynamic-response bank (:mod:`rail_adhesion.estimation.response_bank`) when enabled
        and its five blocks are enabled at one rate; its noise is the filter's R_d per block."""
        rb = self.config.response_bank
        if not rb.enabled or any(s not in self.sensors for s in BANK_SENSORS):
            return None
        rates = {self._rate[s] for s in BANK_SENSORS}
        if len(rates) != 1:
            return None
        return ResponseBank(vehicle, rb, {s: self._rd[s] for s in BANK_SENSORS}, rates.pop())

    def _initial_p(self) -> NDArray[np.float64]:
        """Scaled P0 = diag(initial_std²) over the internal states."""
        s = self._scales
        return np.diag([(self.config.initial_std[n] / s[i]) ** 2
                        for i, n in enumerate(self.model.state_names)])

    def reset(self, x0: NDArray | None = None, p0: NDArray | None = None,
              t_s: float | None = None) -> None:
        """Back to x̂0 (default 0, §7.4) and P0 (default diag(initial_std²)); clears every
        counter and the auto-zero. ``x0``/``p0`` are in physical units, for the 8 public
        states or all internal ones (rate states otherwise start at 0 with their initial_std)."""
        s = self._scales
        x = np.zeros(self._n)
        if x0 is not None:
            x0 = np.asarray(x0, float)
            x[: x0.size] = x0
        p = self._initial_p()
        if p0 is not None:
            p0 = np.asarray(p0, float)
            k = p0.shape[0]
            p[:k, :k] = p0 / np.outer(s[:k], s[:k])
        self.filter.install(x / s, p)
        self.filter.clear()
        self.nonfinite_readings = 0
        self.t_s = t_s
        self._chainage_m: float | None = None
        self._speed_mps: float | None = None
        self._t_pseudo: float | None = None
        self.batch_discrete = None  # the interval's Φ, Γ, Q_d of the batch run in progress
        self._inputs: TrackInputs | None = None
        self.late_measurements = 0
        self.calibration.reset()
        if self.response_bank is not None:
            self.response_bank.reset()
        #: whether the last stamp's estimate is known to have a finite chainage, state,
        #: variances and force covariance (False: not checked)
        self.published_finite = False
        self._bank_t: float | None = None  # stamp whose readings _bank_z collects
        self._bank_z: dict[str, float] = {}

    rejected_updates = _counter("rejected", "updates refused by the gate since the reset")
    resets = _counter("resets", "divergence resets since the reset")
    covariance_repairs = _counter("repairs", "PSD repairs of P since the reset")

    def prepare(self, speed_mps: float) -> None:
        """Fill the caches the first samples would fill — Φ̃, Γ̃, Q̃_d at the fastest sensor's
        interval, the response bank's models at ``speed_mps``, the compiled step — without
        changing the state (a fresh filter stays fresh)."""
        rates = [r for name, r in self._rate.items() if name != "lateral_pseudo"]
        if rates:
            d = self.discrete(1.0 / max(rates))
            kk, f = self._kk, self.filter
            if self._compiled is not None:  # load the compiled steps, on scratch copies
                step = kk.Predict(d.phi, d.gamma, d.qd, np.zeros(d.gamma.shape[1]), 1, d.nz)
                scratch = kk.FastFilter(self._n, f.gate, f.blocks)
                scratch.install(f.x, f.p)
                scratch.stamp(step, self._readings([0], [0.0], -1, 0.0))
                self._compiled.warm(d, speed_mps)
        if self.response_bank is not None and speed_mps > 1.0:
            self.response_bank.prepare(speed_mps)

    # -- discretisation and inputs -------------------------------------------------------------
    def discrete(self, dt_s: float) -> Discrete:
        """Scaled Φ̃, Γ̃, Q̃_d for Δt, cached (:class:`~rail_adhesion.estimation.discrete.
        Discretisation`)."""
        return self.discretisation.at(dt_s)

    @property
    def discretisations(self) -> int:
        """Number of expm evaluations (cache misses), for diagnostics."""
        return self.discretisation.evaluations

    def inputs_at(self, chainage_m: float, speed_mps: float, accel_mps2: float = 0.0
                  ) -> TrackInputs:
        """Track inputs at a chainage from ``self.track`` (straight without a track, or with
        ``use_curve_inputs: false``, which zeroes κ, θ_c, dκ/dx)."""
        return self.track_inputs.at(chainage_m, speed_mps, accel_mps2)

    def _effective(self, inputs: TrackInputs) -> TrackInputs:
        if self.config.use_curve_inputs:
            return inputs
        return TrackInputs.straight(inputs.speed_mps)


class CreepForceEstimator(EstimatorSetup):
    """Sampled-data Kalman–Bucy filter with F_y, M_z as augmented random-walk states (§7).

    Parameters
    ----------
    vehicle:
        :class:`rail_adhesion.physics.vehicle.Vehicle` (masses, stiffnesses, a, r0, λ, load
        transfer).
    config:
        :class:`EstimatorConfig`; ``None`` → the packaged ``config/estimator.yaml``.
    track:
        Any object with ``curvature(x)``, ``cant_rad(x)``, ``curvature_gradient(x)``
        (:class:`rail_adhesion.physics.track.Track`). ``None`` → straight.
    sensor_rates_hz:
        Actual sample rates that override the configured ``rate_hz`` (R_v is kept, so
        R_d = R_v·rate: constant noise density, as :mod:`rail_adhesion.sim.sensors` models it).

    Raises :class:`UnobservableSensorSetError` (a ``ConfigError``/``ValueError``) when the
    enabled sensors cannot observe F_y and M_z (scaled PBH test, §7.3).

    Internally the states are scaled (x = S x̃, :data:`~rail_adhesion.estimation.model.
    STATE_SCALES`); every public quantity is in physical units.
    """

    # -- the stamp -------------------------------------------------------------------------
    def _readings(self, rows, z_eff, pseudo_row: int, z_pseudo: float):
        """The filter's :class:`~rail_adhesion.estimation.kalman_kernel.Readings` of a stamp."""
        k = len(rows)
        if k > self._out[0].size:
            self._out = (np.empty(k), np.empty(k), np.empty(k, dtype=np.bool_))
        nu, nis, ok = self._out
        return self._kk.Readings(np.array(rows, dtype=np.int64),
                                 np.array(z_eff, dtype=np.float64), pseudo_row, float(z_pseudo),
                                 nu[:k], nis[:k], ok[:k])

    def _predict_step(self, dt_s: float, inputs: TrackInputs | None):
        """The predict over Δt with ``inputs`` held, split into equal steps of at most
        ``max_predict_step_s``; no predict for Δt ≤ 0 or no inputs."""
        if inputs is None or not dt_s > 0.0:
            return self._no_predict
        steps, d = self.discretisation.steps(dt_s)
        return self._kk.Predict(d.phi, d.gamma, d.qd, self._effective(inputs).vector(), steps,
                                d.nz)

    def _pseudo(self, due: bool, inputs: TrackInputs) -> tuple[int, float]:
        """The pseudo-measurement's (block row, reading z − D u) when ``due``, else (−1, 0); a
        non-finite reading is counted and not applied."""
        if not due:
            return -1, 0.0
        z_pseudo = self.model.pseudo_lateral_m(inputs.curvature_per_m)
        if not math.isfinite(z_pseudo):
            self.nonfinite_readings += 1
            return -1, 0.0
        _, cos_cant, d_row = self._block["lateral_pseudo"]
        return self._pseudo_row, float(_minus_d_u(z_pseudo, cos_cant, d_row, inputs))

    def _stamp(self, step, pseudo: tuple[int, float], inputs: TrackInputs, names: Sequence[str],
               zs: Sequence[float]) -> list[tuple[float, float, int]]:
        """One stamp through the filter: the predict ``step``, the pseudo-measurement
        (:meth:`_pseudo`), then the readings z − D u in order. Returns (ν, NIS, dof) per reading
        (0, 0, 0 for a non-finite one, which is counted and not applied)."""
        block, index = self._block, self._index
        rows, z_eff, finite = [], [], []
        for name, z in zip(names, zs, strict=True):
            blk = block.get(name)
            if blk is None:
                raise KeyError(f"sensor {name!r} is not enabled "
                               f"(enabled: {', '.join(self.sensors)})")
            ok = math.isfinite(z)
            finite.append(ok)
            if ok:
                rows.append(index[name])
                z_eff.append(_minus_d_u(z, blk[1], blk[2], inputs))
            else:
                self.nonfinite_readings += 1
        readings = self._readings(rows, z_eff, *pseudo)
        self.filter.stamp(step, readings)
        applied = [(nu, nis, int(ok)) for nu, nis, ok in zip(
            readings.nu.tolist(), readings.nis.tolist(), readings.applied.tolist(), strict=True)]
        if len(rows) == len(zs):
            return applied
        kernel = iter(applied)
        return [next(kernel) if ok else (0.0, 0.0, 0) for ok in finite]

    def predict(self, dt_s: float, inputs: TrackInputs) -> None:
        """Propagate over Δt with inputs held (ZOH): x̃ ← Φ̃x̃ + Γ̃u, P̃ ← Φ̃P̃Φ̃ᵀ + Q̃_d.
        Gaps longer than ``max_predict_step_s`` are split (same inputs)."""
        self._stamp(self._predict_step(dt_s, inputs), (-1, 0.0), inputs, (), ())

    def update(self, sensor: str, z: float | None, inputs: TrackInputs,
               t_s: float = math.nan, chainage_m: float = math.nan) -> CreepForceEstimate:
        """Apply one measurement block behind the gate (``z`` None only for
        ``lateral_pseudo``, whose reading a r0 κ/λ is made here). A non-finite reading is
        refused (``nonfinite_readings``); an update whose NIS ν²/S exceeds
        ``gating.nis_threshold`` or would make the state non-finite is refused
        (``rejected_updates``) and leaves x̂ and P as predicted; a divergence resets."""
        inputs_eff = self._effective(inputs)
        if sensor in self._block and self._block[sensor][0]:
            z = self.model.pseudo_lateral_m(inputs_eff.curvature_per_m)
        elif z is None:
            raise ValueError(f"{sensor}: a reading is required")
        ((nu, nis, dof),) = self._stamp(self._no_predict, (-1, 0.0), inputs_eff, (sensor,),
                                        (float(z),))
        return self._output(sensor, np.array([nu]), nis, dof, inputs_eff, t_s, chainage_m)

    # -- timestamped interface ------------------------------------------------------------------
    def _clock(self, t_s: float, chainage_m: float, speed_mps: float
               ) -> tuple[float, float | None, float, bool] | None:
        """Move the filter's clock, chainage and speed to t: (Δt of the predict to t, 0 for
        none; the chainage and speed midway from the last ones — the predict's inputs are
        taken there, second-order in the input ramp of a transition — chainage None without
        a last one; whether the pseudo-measurement is due). None if t is in the past."""
        if self.t_s is not None and t_s < self.t_s - 1e-9:
            self.late_measurements += 1
            return None
        dt_s, x_mid, v_mid = 0.0, None, speed_mps
        if self.t_s is not None and t_s > self.t_s:
            dt_s = t_s - self.t_s
            if self._chainage_m is not None:
                x_mid = 0.5 * (chainage_m + self._chainage_m)
                v_mid = 0.5 * (speed_mps + self._speed_mps)
        self.t_s = float(t_s)
        self._chainage_m, self._speed_mps = float(chainage_m), float(speed_mps)
        due = False
        if self._pseudo_row >= 0:
            period = 1.0 / self._rate["lateral_pseudo"]
            if self._t_pseudo is None or t_s - self._t_pseudo >= period * (1.0 - 1e-6):
                self._t_pseudo = self.t_s
                due = True
        return dt_s, x_mid, v_mid, due

    def _same_place(self, chainage_m: float, speed_mps: float) -> bool:
        """Whether the inputs now are the last stamp's (the same chainage and speed: several
        sensors of one message)."""
        return (self._inputs is not None and chainage_m == self._chainage_m
                and speed_mps == self._speed_mps)

    def _schedule(self, t_s: float, chainage_m: float, speed_mps: float, accel_mps2: float
                  ) -> tuple[TrackInputs, TrackInputs | None, float, bool] | None:
        """:meth:`_clock`, with the track inputs: (inputs at t, inputs of the predict to t or
        None, its Δt, whether the pseudo-measurement is due). None if t is in the past."""
        same = self._same_place(chainage_m, speed_mps)
        last_inputs = self._inputs
        clock = self._clock(t_s, chainage_m, speed_mps)
        if clock is None:
            return None
        dt_s, x_mid, v_mid, due = clock
        now = last_inputs if same else self.inputs_at(chainage_m, speed_mps, accel_mps2)
        mid = None
        if dt_s > 0.0:
            mid = now if x_mid is None else self.inputs_at(x_mid, v_mid, accel_mps2)
        self._inputs = now
        return now, mid, dt_s, due

    def process(self, sensor: str, z: float, t_s: float, chainage_m: float, speed_mps: float,
                accel_mps2: float = 0.0) -> CreepForceEstimate | None:
        """Predict to ``t_s`` and apply one reading (:meth:`process_stamp` of one message of
        one block, without the response bank). The pseudo-measurement (if enabled) is applied
        by the estimator itself at its configured rate. A reading older than the filter time
        is dropped (``late_measurements``) and None returned; so is one with a non-finite
        time, chainage or speed (counted in ``nonfinite_readings``). A non-finite reading is
        refused and never enters the auto-zero."""
        return self._process(({sensor: z},), t_s, chainage_m, speed_mps, accel_mps2, False)

    def process_many(self, readings: Mapping[str, float], t_s: float, chainage_m: float,
                     speed_mps: float, accel_mps2: float = 0.0) -> CreepForceEstimate | None:
        """Several blocks with one time stamp (e.g. one IMU message): sequential scalar
        updates, which equal the joint update for independent noise. The returned NIS is the
        sum (= the joint NIS) with dof = number of readings; ``sensor`` joins the names."""
        return self.process_stamp((readings,), t_s, chainage_m, speed_mps, accel_mps2)

    def process_stamp(self, messages: Sequence[Mapping[str, float]], t_s: float,
                      chainage_m: float, speed_mps: float, accel_mps2: float = 0.0
                      ) -> CreepForceEstimate | None:
        """The readings of every message of one time stamp, message by message in order:
        the numbers of :meth:`process_many` on each message in turn (one predict, the
        pseudo-measurement when due, the blocks' updates in order), with one output — the
        last message's innovations, NIS (its sum) and names — instead of one per message.
        A reset anywhere in the stamp is reported on that output. The predict and the
        updates are one call of the filter's step."""
        return self._process(messages, t_s, chainage_m, speed_mps, accel_mps2, True)

    def process_whole_stamp(self, z: Sequence[float], t_s: float, chainage_m: float,
                            speed_mps: float) -> CreepForceEstimate | None:
        """:meth:`process_stamp` of the three messages of :data:`STAMP_GROUPS` with their
        readings ``z`` in that order (every block of them enabled): the same numbers; on the
        fast backend without building the messages."""
        if self._whole is None:
            readings = iter(z)
            return self.process_stamp([{s: next(readings) for s in g} for g in self.STAMP_GROUPS],
                                      t_s, chainage_m, speed_mps)
        self.published_finite = False
        if not (math.isfinite(t_s) and math.isfinite(chainage_m) and math.isfinite(speed_mps)):
            self.nonfinite_readings += 1
            return None
        return self._process_compiled(self._whole, z, t_s, chainage_m, speed_mps, 0.0, True)

    def _process(self, messages, t_s, chainage_m, speed_mps, accel_mps2, bank: bool):
        self.published_finite = False
        if not (math.isfinite(t_s) and math.isfinite(chainage_m) and math.isfinite(speed_mps)
                and math.isfinite(accel_mps2)):
            self.nonfinite_readings += 1
            return None
        if self._compiled is not None:  # the fast backend: one compiled call
            return self._process_compiled(self._compiled.layout(messages),
                                          [v for m in messages for v in m.values()], t_s,
                                          chainage_m, speed_mps, accel_mps2, bank)
        schedule = self._schedule(t_s, chainage_m, speed_mps, accel_mps2)
        if schedule is None:
            return None
        now, mid, dt_s, due = schedule
        inputs_eff = self._effective(now)
        pseudo = self._pseudo(due, inputs_eff)
        step = self._predict_step(dt_s, mid)
        # offset-corrected readings, in order (the auto-zero depends on the readings only)
        cal = self.calibration
        zone = cal.in_zone(chainage_m)
        names: list[str] = []
        zs: list[float] = []
        for readings in messages:
            for name, z in readings.items():
                z = float(z)
                if math.isfinite(z):
                    z = cal.correct(name, z, t_s, chainage_m, speed_mps, zone)
                names.append(name)
                zs.append(z)
        results = self._stamp(step, pseudo, inputs_eff, names, zs)
        last = next((m for m in reversed(messages) if m), None)
        if last is None:
            return None
        response = self._bank_step(t_s, names, zs, inputs_eff) if bank else None
        tail = results[len(results) - len(last):]
        return self._output("+".join(last), np.array([r[0] for r in tail]),
                            sum(r[1] for r in tail), sum(r[2] for r in tail), inputs_eff, t_s,
                            chainage_m, response)

    def _process_compiled(self, lay, z, t_s, chainage_m, speed_mps, accel_mps2, bank: bool):
        """:meth:`_process` on the fast backend: the clock, then the stamp as one compiled call
        (:meth:`~rail_adhesion.estimation.compiled_stamp.CompiledStamp.run`), the track looked
        up inside it when the track is a table."""
        compiled = self._compiled
        same = self._same_place(chainage_m, speed_mps)
        if compiled.looks_up:
            clock = self._clock(t_s, chainage_m, speed_mps)
            if clock is None:
                return None
            given = None
        else:
            schedule = self._schedule(t_s, chainage_m, speed_mps, accel_mps2)
            if schedule is None:
                return None
            now, mid, dt_s, due = schedule
            now = self._effective(now)
            given = self._cs.GivenInputs(now, None if mid is None else self._effective(mid),
                                         self._pseudo(due, now))
            clock = (dt_s, None, speed_mps, due)
        rb = self.response_bank if bank else None
        stepping = collect = None
        if rb is not None:
            collect = self._bank_step
            if lay.bank and (self._bank_t != t_s or not self._bank_z):
                stepping = rb.stepping(t_s, speed_mps)
        estimate = compiled.run(lay, z, t_s, chainage_m, speed_mps, accel_mps2, clock, same,
                                given, stepping, collect, self.nonfinite_readings)
        if stepping is not None:  # the bank stepped: nothing collected for this stamp
            self._bank_t, self._bank_z = t_s, {}
        if given is None:
            self._inputs = compiled.now  # as _schedule keeps them
        self.nonfinite_readings += compiled.nonfinite
        self.published_finite = compiled.finite
        return estimate

    def _bank_step(self, t_s: float, names, zs, inputs: TrackInputs):
        """Collect the stamp's auto-zeroed readings for the response bank; its step once all
        five have come (their log-likelihoods and NIS), else None."""
        bank = self.response_bank
        if bank is None:
            return None
        if self._bank_t != t_s:
            self._bank_t, self._bank_z = t_s, {}
        self._bank_z.update(zip(names, zs, strict=True))
        if len(self._bank_z) != len(BANK_SENSORS):
            return None
        response = bank.update(t_s, [self._bank_z[s] for s in BANK_SENSORS], inputs)
        self._bank_z = {}
        return response

    # -- offline batch ---------------------------------------------------------------------
    def run_batch(self, t_s, chainage_m, speed_mps, readings: Mapping[str, Any],
                  resume: bool = False) -> BatchEstimate:
        """The whole run at once (numpy backend, either mode): the per-sample sequence of
        :meth:`process_stamp` for the wheelset IMU, suspended-mass IMU and deflection messages
        of each stamp, as the compiled step over the run
        (:func:`rail_adhesion.estimation.kalman_kernel.run_stamps`) on inputs and auto-zeroed
        readings formed over the run (:mod:`rail_adhesion.estimation.batch`). The same
        numbers and counters as the message path bit for bit (tests/test_engine_batch.py).
        Needs a freshly reset filter, a uniform sample interval, every enabled block in
        ``readings``, finite values, and the blocks in message order (raises ValueError
        otherwise). ``resume``: the samples continue the previous batch run (a run streamed in
        parts gives the whole run's numbers; :func:`rail_adhesion.estimation.batch.form_inputs`)."""
        return run_batch(self, t_s, chainage_m, speed_mps, readings, resume)

    # -- state access and output -------------------------------------------------------------
    @property
    def state(self) -> NDArray[np.float64]:
        """x̂ in physical units (STATE_NAMES order; rate states not included)."""
        return self.filter.x[:N_STATE] * self._scales[:N_STATE]

    @property
    def cant_deficiency_error(self) -> tuple[float, float] | None:
        """(δa, its 1σ) [m/s²]: the estimated error of the track input's cant deficiency
        (``force_model.cant_deficiency_error``, §7.2); ``None`` without that state."""
        if self.model.state_names[-1] != ANC_ERROR_NAME:
            return None
        s = self._scales[-1]
        return float(self.filter.x[-1] * s), float(math.sqrt(max(self.filter.p[-1, -1], 0.0)) * s)

    @property
    def covariance(self) -> NDArray[np.float64]:
        """P of the 8 public states in physical units (the CARE P in steady_state mode)."""
        s = self._scales[:N_STATE]
        return self.filter.p[:N_STATE, :N_STATE] * np.outer(s, s)

    @property
    def continuous_gain(self) -> NDArray[np.float64] | None:
        """Steady-state Kalman–Bucy gain K = P Cᵀ R_v⁻¹ (physical units, rows = the 8 public
        states, columns in ``self.sensors`` order); ``None`` outside steady_state mode."""
        if self.steady is None:
            return None
        s = self._scales
        cols = [(self.steady.p @ self._c_s[n]) / self._rv[n] * s for n in self.sensors]
        return np.array(cols).T[:N_STATE]  # public states only

    def gain(self, sensor: str) -> NDArray[np.float64]:
        """Discrete gain the next update of ``sensor`` would use (physical units)."""
        if self.steady is not None:
            return self.steady.gain[self._index[sensor]] * self._scales
        h = self._c_s[sensor]
        ph = self.filter.p @ h
        return ph / (float(h @ ph) + self._rd[sensor]) * self._scales

    def _output(self, sensor: str, nu: NDArray, nis: float, dof: int, inputs: TrackInputs,
                t_s: float, chainage_m: float, response=None) -> CreepForceEstimate:
        f = self.filter
        p = f.p
        x_all = f.x * self._scales
        xs = x_all.tolist()
        ri_f, ri_m = self._out_rate
        rate = (xs[ri_f] if ri_f is not None else 0.0, xs[ri_m] if ri_m is not None else 0.0)
        reset = bool(f.tally["reset_pending"][0])
        f.tally["reset_pending"][0] = False
        v = inputs.speed_mps
        s = (math.nan, math.nan)
        if v >= self.config.min_speed_mps:
            s = creepages(self.model, xs[Y], xs[YD], xs[PSI], xs[PSID], v,
                          inputs.curvature_per_m)
        t = f.tally[0]
        health = Health(int(t["repairs"]), int(t["rejected"]), self.nonfinite_readings,
                        int(t["resets"]), reset)
        cal = self.calibration
        return make_estimate(t_s, chainage_m, sensor, x_all[:N_STATE],
                             p.diagonal()[:N_STATE] * self._scales_sq,
                             p[FY:MZ + 1, FY:MZ + 1] * self._force_scale_sq, s, rate, nu,
                             float(nis), dof, health, cal.calibrated, cal.offsets, response)

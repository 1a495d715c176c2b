"""Creep-force estimator: sampled-data Kalman–Bucy filter on the §7.2 augmented model.

Domain.md §7. The continuous filter of §7.4 (x̂̇ = A x̂ + B u + K(z − C x̂ − D u)) is run as its
exact sampled-data equivalent (§7.5b): between measurements the state and covariance are
propagated with Φ = expm(AΔt), Γ (zero-order-hold input) and the Van Loan Q_d; each sensor block
is applied on its own at its own time stamp with R_d = R_v/Δt_s, so asynchronous, multi-rate
and missing sensors need no special handling. ``mode: steady_state`` replaces the covariance
recursion by the CARE solution (§7.5a) and a constant gain per block; offline,
:meth:`CreepForceEstimator.run_steady_state_batch` runs that mode over a whole run at once.

Model and measurement blocks: :mod:`rail_adhesion.estimation.model`. Configuration:
``config/estimator.yaml`` (every key documented there), loaded by
:func:`load_estimator_config`.

Typical use (one call per sensor reading, times in seconds, chainage and speed from odometry)::

    est = CreepForceEstimator(load_vehicle(), track=scenario.track)
    out = est.process("wheelset_gyro", z, t_s, chainage_m, speed_mps)
    out.lateral_force_n, out.yaw_moment_nm, out.force_covariance
"""

from __future__ import annotations

import itertools
import math
from collections import OrderedDict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import solve_continuous_are

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.estimation.calibration import (
    CALIBRATABLE_SENSORS,
    CalibrationConfig,
    OffsetCalibrator,
)
from rail_adhesion.estimation.model import (
    FORCE_MODELS,
    FY,
    MZ,
    N_STATE,
    NOISE_NAMES,
    PSI,
    PSID,
    RATE_STATE_NAMES,
    SENSOR_BLOCKS,
    STATE_NAMES,
    YD,
    AugmentedModel,
    ObservabilityReport,
    Y,
    augmented_model,
    discretise,
    observability_report,
)
from rail_adhesion.estimation.response_bank import BANK_SENSORS, ResponseBank, ResponseBankConfig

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

MODES = ("sampled_data", "steady_state")
BACKENDS = ("numpy", "filterpy")
SOURCE = "estimator.yaml"


# ---------------------------------------------------------------------------------------------
# Configuration


@dataclass(frozen=True)
class SensorConfig:
    """Noise of one measurement block (§7.3).

    ``white_std`` is the per-sample standard deviation at ``rate_hz`` [sensor unit];
    the continuous intensity is R_v = white_std² / rate_hz (= σ²Δt_s) [unit² s] unless
    ``noise_intensity`` > 0 gives it directly. The update uses R_d = R_v · rate_hz = R_v/Δt_s.
    """

    name: str
    enabled: bool
    white_std: float
    rate_hz: float
    noise_intensity: float = 0.0

    @property
    def intensity(self) -> float:
        """R_v [unit² s]."""
        if self.noise_intensity > 0.0:
            return self.noise_intensity
        return self.white_std**2 / self.rate_hz


@dataclass(frozen=True)
class ForceModelConfig:
    """``force_model`` block: the model of each force state (estimator_model docstring)."""

    lateral_force: str = "random_walk"
    yaw_moment: str = "random_walk"
    lateral_rate_decay_per_s: float = 0.0
    yaw_rate_decay_per_s: float = 0.0

    @property
    def kinds(self) -> tuple[str, str]:
        return (self.lateral_force, self.yaw_moment)

    @property
    def decays(self) -> tuple[float, float]:
        return (self.lateral_rate_decay_per_s, self.yaw_rate_decay_per_s)


@dataclass(frozen=True)
class GatingConfig:
    """``gating`` block: innovation χ² gate and divergence reset (units in estimator.yaml)."""

    enabled: bool = True
    nis_threshold: float = 37.33  # χ²(1 dof) 1 − 1e-9 quantile
    max_consecutive_rejections: int = 10
    divergence_window_updates: int = 2500
    divergence_nis_ratio: float = 10.0
    divergence_std_factor: float = 20.0


@dataclass(frozen=True)
class EstimatorConfig:
    """Validated contents of ``estimator.yaml`` (see the file for units and tuning)."""

    mode: str
    backend: str
    use_curve_inputs: bool
    accel_roll_term: bool
    bias_robust_observability: bool
    dt_relative_tolerance: float
    dt_cache_size: int
    max_predict_step_s: float
    min_speed_mps: float
    covariance_check_interval: int
    process_noise: dict[str, float]
    initial_std: dict[str, float]
    sensors: dict[str, SensorConfig]
    calibration: CalibrationConfig = field(default_factory=CalibrationConfig)
    force_model: ForceModelConfig = field(default_factory=ForceModelConfig)
    gating: GatingConfig = field(default_factory=GatingConfig)
    response_bank: ResponseBankConfig = field(default_factory=ResponseBankConfig)
    source: str = SOURCE

    @property
    def enabled_sensors(self) -> tuple[str, ...]:
        """Enabled blocks in canonical order."""
        return tuple(s for s in SENSOR_BLOCKS if self.sensors[s].enabled)

    def with_changes(self, **changes: Any) -> EstimatorConfig:
        """Copy with top-level fields replaced; ``sensors`` may map name → dict of changes, and
        ``enabled_sensors`` (a sequence of names) enables exactly those blocks."""
        import dataclasses

        sensors = dict(self.sensors)
        if "enabled_sensors" in changes:
            names = set(changes.pop("enabled_sensors"))
            bad = names - set(SENSOR_BLOCKS)
            if bad:
                raise ConfigError(self.source, "sensors", f"unknown block(s) {sorted(bad)}")
            sensors = {k: dataclasses.replace(v, enabled=k in names) for k, v in sensors.items()}
        for name, delta in dict(changes.pop("sensors", {})).items():
            sensors[name] = dataclasses.replace(sensors[name], **delta)
        for key in ("process_noise", "initial_std"):
            if key in changes:
                changes[key] = {**getattr(self, key), **changes[key]}
        for key in ("calibration", "force_model", "gating", "response_bank"):
            if isinstance(changes.get(key), Mapping):
                changes[key] = dataclasses.replace(getattr(self, key), **changes[key])
        return dataclasses.replace(self, sensors=sensors, **changes)


_PROCESS_KEYS = {
    "lateral_force_n2ps": "lateral_force",
    "yaw_moment_n2m2ps": "yaw_moment",
    "lateral_accel_m2ps3": "lateral_accel",
    "yaw_accel_rad2ps3": "yaw_accel",
    "mass_accel_m2ps3": "mass_accel",
    "lateral_force_rate_n2ps3": "lateral_force_rate",
    "yaw_moment_rate_n2m2ps3": "yaw_moment_rate",
}
_TOP_KEYS = {
    "mode", "backend", "use_curve_inputs", "accel_roll_term", "bias_robust_observability",
    "dt_relative_tolerance", "dt_cache_size", "max_predict_step_s", "min_speed_mps",
    "covariance_check_interval", "process_noise", "initial_std", "sensors", "calibration",
    "force_model", "gating", "response_bank",
}
_RESPONSE_BANK_KEYS = {"enabled", "irregularity_level", "lateral_accel_m2ps3",
                       "yaw_accel_rad2ps3", "residual_force_n2ps", "residual_moment_n2m2ps",
                       "settle_s", "speed_relative_tolerance", "operating_creepage"}
_FORCE_MODEL_KEYS = {"lateral_force", "yaw_moment", "lateral_rate_decay_per_s",
                     "yaw_rate_decay_per_s"}
_GATING_KEYS = {"enabled", "nis_threshold", "max_consecutive_rejections",
                "divergence_window_updates", "divergence_nis_ratio", "divergence_std_factor"}
_CALIBRATION_KEYS = {"enabled", "margin_m", "min_length_m", "memory_length_m", "max_gap_s",
                     "sensors"}
_SENSOR_KEYS = {"enabled", "white_std", "rate_hz", "noise_intensity"}


class _Check:
    """Typed reads that name the dotted key on error (ConfigError: "<src>: <key>: <why>")."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, key: str, problem: str) -> ConfigError:
        return ConfigError(self.source, key, problem)

    def mapping(self, value: Any, key: str, allowed: set[str]) -> dict:
        if not isinstance(value, Mapping):
            raise self.fail(key or "<top level>", f"must be a mapping (got {type(value).__name__})")
        prefix = f"{key}." if key else ""
        for k in value:
            if k not in allowed:
                raise self.fail(f"{prefix}{k}",
                                f"unknown key (allowed: {', '.join(sorted(allowed))})")
        for k in sorted(allowed):
            if k not in value:
                raise self.fail(f"{prefix}{k}", "missing required key")
        return dict(value)

    def number(self, value: Any, key: str, *, gt: float | None = None,
               ge: float | None = None) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(key, f"must be a number (got {value!r})")
        v = float(value)
        if not math.isfinite(v):
            raise self.fail(key, f"must be finite (got {value!r})")
        if gt is not None and not v > gt:
            raise self.fail(key, f"must be > {gt:g} (got {v:g})")
        if ge is not None and not v >= ge:
            raise self.fail(key, f"must be >= {ge:g} (got {v:g})")
        return v

    def integer(self, value: Any, key: str, *, ge: int) -> int:
        if isinstance(value, bool) or not isinstance(value, int) or value < ge:
            raise self.fail(key, f"must be an integer >= {ge} (got {value!r})")
        return int(value)

    def boolean(self, value: Any, key: str) -> bool:
        if not isinstance(value, bool):
            raise self.fail(key, f"must be true or false (got {value!r})")
        return value

    def choice(self, value: Any, key: str, choices: tuple[str, ...]) -> str:
        if value not in choices:
            raise self.fail(key, f"must be one of {', '.join(choices)} (got {value!r})")
        return str(value)


def estimator_config_from_dict(d: Any, source: str = SOURCE) -> EstimatorConfig:
    """Validate a parsed estimator.yaml. Accepts the ROS 2 parameter-file form
    ``{estimator: {ros__parameters: {...}}}`` or the bare inner mapping.

    Raises :class:`rail_adhesion.config.ConfigError` naming the offending key.
    """
    ck = _Check(source)
    prefix = ""
    if isinstance(d, Mapping) and set(d) == {"estimator"}:
        inner = ck.mapping(d["estimator"], "estimator", {"ros__parameters"})
        d, prefix = inner["ros__parameters"], "estimator.ros__parameters."
    top = ck.mapping(d, prefix.rstrip("."), _TOP_KEYS)

    def key(k: str) -> str:
        return prefix + k

    pn = ck.mapping(top["process_noise"], key("process_noise"), set(_PROCESS_KEYS))
    process = {
        _PROCESS_KEYS[k]: ck.number(v, key(f"process_noise.{k}"), ge=0.0) for k, v in pn.items()
    }
    if process["lateral_force"] <= 0 or process["yaw_moment"] <= 0:
        bad = "lateral_force_n2ps" if process["lateral_force"] <= 0 else "yaw_moment_n2m2ps"
        raise ck.fail(key(f"process_noise.{bad}"), "must be > 0 (random-walk force states)")
    fm = ck.mapping(top["force_model"], key("force_model"), _FORCE_MODEL_KEYS)
    force_model = ForceModelConfig(
        lateral_force=ck.choice(fm["lateral_force"], key("force_model.lateral_force"),
                                FORCE_MODELS),
        yaw_moment=ck.choice(fm["yaw_moment"], key("force_model.yaw_moment"), FORCE_MODELS),
        lateral_rate_decay_per_s=ck.number(fm["lateral_rate_decay_per_s"],
                                           key("force_model.lateral_rate_decay_per_s"), ge=0.0),
        yaw_rate_decay_per_s=ck.number(fm["yaw_rate_decay_per_s"],
                                       key("force_model.yaw_rate_decay_per_s"), ge=0.0),
    )
    for kind, qkey in zip(force_model.kinds, ("lateral_force_rate", "yaw_moment_rate"),
                          strict=True):
        if kind == "integrated_random_walk" and process[qkey] <= 0:
            bad = next(k for k, v in _PROCESS_KEYS.items() if v == qkey)
            raise ck.fail(key(f"process_noise.{bad}"),
                          "must be > 0 for an integrated_random_walk force")
    gt = ck.mapping(top["gating"], key("gating"), _GATING_KEYS)
    gating = GatingConfig(
        enabled=ck.boolean(gt["enabled"], key("gating.enabled")),
        nis_threshold=ck.number(gt["nis_threshold"], key("gating.nis_threshold"), gt=0.0),
        max_consecutive_rejections=ck.integer(gt["max_consecutive_rejections"],
                                              key("gating.max_consecutive_rejections"), ge=1),
        divergence_window_updates=ck.integer(gt["divergence_window_updates"],
                                             key("gating.divergence_window_updates"), ge=1),
        divergence_nis_ratio=ck.number(gt["divergence_nis_ratio"],
                                       key("gating.divergence_nis_ratio"), gt=1.0),
        divergence_std_factor=ck.number(gt["divergence_std_factor"],
                                        key("gating.divergence_std_factor"), gt=1.0),
    )
    ist = ck.mapping(top["initial_std"], key("initial_std"),
                     set(STATE_NAMES) | set(RATE_STATE_NAMES))
    initial = {k: ck.number(v, key(f"initial_std.{k}"), gt=0.0) for k, v in ist.items()}
    sens = ck.mapping(top["sensors"], key("sensors"), set(SENSOR_BLOCKS))
    sensors = {}
    for name in SENSOR_BLOCKS:
        sk = key(f"sensors.{name}")
        s = ck.mapping(sens[name], sk, _SENSOR_KEYS)
        sensors[name] = SensorConfig(
            name=name,
            enabled=ck.boolean(s["enabled"], f"{sk}.enabled"),
            white_std=ck.number(s["white_std"], f"{sk}.white_std", gt=0.0),
            rate_hz=ck.number(s["rate_hz"], f"{sk}.rate_hz", gt=0.0),
            noise_intensity=ck.number(s["noise_intensity"], f"{sk}.noise_intensity", ge=0.0),
        )
    if not any(s.enabled for s in sensors.values()):
        raise ck.fail(key("sensors"), "no sensor enabled")
    cal = ck.mapping(top["calibration"], key("calibration"), _CALIBRATION_KEYS)
    cal_sensors = cal["sensors"]
    if isinstance(cal_sensors, list | tuple):  # a ROS string array: "" marks an empty list
        cal_sensors = [n for n in cal_sensors if n != ""]
    if (not isinstance(cal_sensors, list | tuple)
            or any(n not in CALIBRATABLE_SENSORS for n in cal_sensors)):
        raise ck.fail(key("calibration.sensors"),
                      f"must be a list of {', '.join(CALIBRATABLE_SENSORS)} (got {cal_sensors!r})")
    calibration = CalibrationConfig(
        enabled=ck.boolean(cal["enabled"], key("calibration.enabled")),
        margin_m=ck.number(cal["margin_m"], key("calibration.margin_m"), ge=0.0),
        min_length_m=ck.number(cal["min_length_m"], key("calibration.min_length_m"), ge=0.0),
        memory_length_m=ck.number(cal["memory_length_m"], key("calibration.memory_length_m"),
                                  ge=0.0),
        max_gap_s=ck.number(cal["max_gap_s"], key("calibration.max_gap_s"), gt=0.0),
        sensors=tuple(str(n) for n in cal_sensors),
    )
    rb = ck.mapping(top["response_bank"], key("response_bank"), _RESPONSE_BANK_KEYS)

    def rbk(k: str) -> str:
        return key(f"response_bank.{k}")

    response_bank = ResponseBankConfig(
        enabled=ck.boolean(rb["enabled"], rbk("enabled")),
        irregularity_level=ck.choice(rb["irregularity_level"], rbk("irregularity_level"),
                                     ("low", "high")),
        lateral_accel_m2ps3=ck.number(rb["lateral_accel_m2ps3"], rbk("lateral_accel_m2ps3"),
                                      gt=0.0),
        yaw_accel_rad2ps3=ck.number(rb["yaw_accel_rad2ps3"], rbk("yaw_accel_rad2ps3"), gt=0.0),
        residual_force_n2ps=ck.number(rb["residual_force_n2ps"], rbk("residual_force_n2ps"),
                                      gt=0.0),
        residual_moment_n2m2ps=ck.number(rb["residual_moment_n2m2ps"],
                                         rbk("residual_moment_n2m2ps"), gt=0.0),
        settle_s=ck.number(rb["settle_s"], rbk("settle_s"), ge=0.0),
        speed_relative_tolerance=ck.number(rb["speed_relative_tolerance"],
                                           rbk("speed_relative_tolerance"), gt=0.0),
        operating_creepage=ck.number(rb["operating_creepage"], rbk("operating_creepage"),
                                     ge=0.0),
    )
    return EstimatorConfig(
        mode=ck.choice(top["mode"], key("mode"), MODES),
        backend=ck.choice(top["backend"], key("backend"), BACKENDS),
        use_curve_inputs=ck.boolean(top["use_curve_inputs"], key("use_curve_inputs")),
        accel_roll_term=ck.boolean(top["accel_roll_term"], key("accel_roll_term")),
        bias_robust_observability=ck.boolean(top["bias_robust_observability"],
                                             key("bias_robust_observability")),
        dt_relative_tolerance=ck.number(top["dt_relative_tolerance"],
                                        key("dt_relative_tolerance"), ge=0.0),
        dt_cache_size=ck.integer(top["dt_cache_size"], key("dt_cache_size"), ge=1),
        max_predict_step_s=ck.number(top["max_predict_step_s"], key("max_predict_step_s"),
                                     gt=0.0),
        min_speed_mps=ck.number(top["min_speed_mps"], key("min_speed_mps"), gt=0.0),
        covariance_check_interval=ck.integer(top["covariance_check_interval"],
                                             key("covariance_check_interval"), ge=1),
        process_noise=process,
        initial_std=initial,
        sensors=sensors,
        calibration=calibration,
        force_model=force_model,
        gating=gating,
        response_bank=response_bank,
        source=source,
    )


def load_estimator_config(path: str | Path | None = None) -> EstimatorConfig:
    """Load and validate ``estimator.yaml`` (``None`` → the packaged ``config/estimator.yaml``)."""
    path = Path(path) if path is not None else default_config_dir() / "estimator.yaml"
    return estimator_config_from_dict(load_yaml(path), source=path.name)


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


# ---------------------------------------------------------------------------------------------
# Inputs and outputs


class TrackInputs(NamedTuple):
    """Known inputs at one instant (§7.2): u = [a_nc, Vκ, d(Vκ)/dt], plus κ, θ_c and V."""

    cant_deficiency_mps2: float
    track_yaw_rate_radps: float
    track_yaw_accel_radps2: float
    curvature_per_m: float
    cant_rad: float
    speed_mps: float

    @classmethod
    def straight(cls, speed_mps: float) -> TrackInputs:
        return cls(0.0, 0.0, 0.0, 0.0, 0.0, float(speed_mps))

    @classmethod
    def from_track(cls, curvature_per_m: float, cant_rad: float, curvature_gradient_per_m2: float,
                   speed_mps: float, accel_mps2: float = 0.0,
                   gravity_mps2: float = 9.81) -> TrackInputs:
        """a_nc = V²κ − g θ_c (§1, §5.2 small-angle form, as the simulator), d(Vκ)/dt =
        V² dκ/dx + V̇ κ (§4.2 "Transition term")."""
        v, k = float(speed_mps), float(curvature_per_m)
        return cls(v * v * k - gravity_mps2 * float(cant_rad), v * k,
                   v * v * float(curvature_gradient_per_m2) + float(accel_mps2) * k,
                   k, float(cant_rad), v)

    def vector(self) -> NDArray[np.float64]:
        return np.array([self.cant_deficiency_mps2, self.track_yaw_rate_radps,
                         self.track_yaw_accel_radps2])


_NAN4 = (math.nan, math.nan, math.nan, math.nan)


@dataclass(slots=True)
class CreepForceEstimate:
    """Filter output after one measurement update (physical units, track frame, §1).

    A plain record (slots, not frozen: a frozen dataclass sets each of its 23 fields through
    ``object.__setattr__``, ten times the cost of the record itself, once per stamp); nothing
    in the package changes one after it is returned — :func:`dataclasses.replace` makes a
    changed copy.

    ``force_covariance`` is the 2×2 covariance of (F_y, M_z) [N², N² m, N² m²]; ``state`` and
    ``state_variance`` follow :data:`rail_adhesion.estimation.model.STATE_NAMES`.
    Creepages (§8.2): ŝ_y = (ẏ̂ + r0 (dφ/dy) ẏ̂)/V − ψ̂ and ŝ_xL = aκ − λŷ/r0 − aψ̂̇/V
    (NaN below ``min_speed_mps``). ``innovation`` z − Cx̂⁻ − Du, ``nis`` = νᵀS⁻¹ν with ``nis_dof``
    degrees of freedom (χ² under a consistent filter). ``covariance_repairs`` counts how often
    the PSD guard had to clip an eigenvalue so far (health). ``calibrated`` is true once the
    straight-track auto-zero (:mod:`rail_adhesion.estimation.calibration`) has averaged every zeroed
    sensor over its minimum length; ``sensor_offsets`` are the offsets being subtracted
    [sensor units] (empty with calibration off).

    Health (cumulative counts since construction; :meth:`CreepForceEstimator.reset` clears
    them): ``rejected_updates`` = updates refused by the innovation χ² gate (NIS above
    ``gating.nis_threshold``) or because they would have made the state non-finite;
    ``nonfinite_readings`` = NaN/inf readings refused; ``resets`` = divergence resets (forces
    back to zero, covariance to P0); ``reset`` marks the output of the update that triggered
    one. A refused reading contributes nothing to ``nis``/``nis_dof``. ``force_rate`` =
    (dF̂_y/dt, dM̂_z/dt) [N/s, N m/s] from the integrated-random-walk rate states (0 for a
    random-walk force); the rate states are never part of ``state``.
    """

    t_s: float
    chainage_m: float
    sensor: str
    lateral_force_n: float
    yaw_moment_nm: float
    force_covariance: NDArray[np.float64]
    state: NDArray[np.float64]
    state_variance: NDArray[np.float64]
    creepage_lateral: float
    creepage_longitudinal_left: float
    innovation: NDArray[np.float64]
    nis: float
    nis_dof: int
    covariance_repairs: int = 0
    calibrated: bool = False
    sensor_offsets: Mapping[str, float] = field(default_factory=dict)
    rejected_updates: int = 0
    nonfinite_readings: int = 0
    resets: int = 0
    reset: bool = False
    force_rate: tuple[float, float] = (0.0, 0.0)
    response_log_likelihood: tuple[float, float, float, float] = _NAN4
    response_nis: tuple[float, float, float, float] = _NAN4

    @property
    def lateral_force_std_n(self) -> float:
        return math.sqrt(self.force_covariance[0, 0])

    @property
    def yaw_moment_std_nm(self) -> float:
        return math.sqrt(self.force_covariance[1, 1])


class BatchEstimate(NamedTuple):
    """Outputs of :meth:`CreepForceEstimator.run_steady_state_batch`, one row per sample after
    all of its updates (fields as :class:`CreepForceEstimate`, physical units); ``innovation``
    and ``nis`` have one column per measured block (``sensors``, canonical order)."""

    t_s: NDArray[np.float64]
    lateral_force_n: NDArray[np.float64]
    yaw_moment_nm: NDArray[np.float64]
    force_covariance: NDArray[np.float64]
    state: NDArray[np.float64]
    state_variance: NDArray[np.float64]
    creepage_lateral: NDArray[np.float64]
    creepage_longitudinal_left: NDArray[np.float64]
    innovation: NDArray[np.float64]
    nis: NDArray[np.float64]
    sensors: tuple[str, ...]
    #: per sample: auto-zero calibrated flag, offsets being subtracted (one column per sensor
    #: of ``offset_sensors``, the auto-zeroed ones), (dF̂_y/dt, dM̂_z/dt)
    calibrated: NDArray[np.bool_] | None = None
    offsets: NDArray[np.float64] | None = None
    offset_sensors: tuple[str, ...] = ()
    force_rate: NDArray[np.float64] | None = None
    #: offset-corrected readings (one column per block of ``sensors``) and the effective
    #: inputs now, (a_nc, Vκ, d(Vκ)/dt, κ, θ_c): what the response bank is fed
    corrected: NDArray[np.float64] | None = None
    inputs_now: tuple | None = None
    #: sampled-data batch only (None: every update applied, no counters): which reading
    #: blocks were applied per sample, and the cumulative counters / reset flag of the outputs
    applied: NDArray[np.bool_] | None = None
    rejected_updates: NDArray[np.int64] | None = None
    covariance_repairs: NDArray[np.int64] | None = None
    resets: NDArray[np.int64] | None = None
    reset: NDArray[np.bool_] | None = None

    def sensor_offsets(self, k: int) -> dict[str, float]:
        """``CreepForceEstimate.sensor_offsets`` of sample ``k``."""
        return dict(zip(self.offset_sensors, self.offsets[k].tolist(), strict=True))


@dataclass
class _Discrete:
    dt_s: float
    phi: NDArray[np.float64]
    gamma: NDArray[np.float64]
    qd: NDArray[np.float64]
    phi_t: NDArray[np.float64] = field(init=False)

    def __post_init__(self) -> None:
        # C-contiguous float64 throughout: the compiled predict takes them as they are
        for name in ("phi", "gamma", "qd"):
            setattr(self, name, np.ascontiguousarray(getattr(self, name), dtype=np.float64))
        self.phi_t = np.ascontiguousarray(self.phi.T)


class _TrackTable:
    """Scalar look-up of a piecewise-linear track (:class:`rail_adhesion.physics.track.Track`): κ,
    θ_c
    and dκ/dx at one chainage, compiled (:func:`rail_adhesion.estimation.stamp_kernel.track_at`),
    instead
    of the array API (the estimator asks for one chainage at a time, twice per sample). Same
    arithmetic as ``Track`` (clip to the route, section by breakpoint, value = start + slope ×
    distance), so the same numbers; :meth:`of` checks that on the breakpoints and mid-points."""

    def __init__(self, breakpoints_m, k0, dk, t0, dt) -> None:
        from rail_adhesion.estimation.stamp_kernel import track_at  # deferred: numba

        self._track_at = track_at
        # (breakpoints, κ at each section start, dκ/dx, θ_c at each start, dθ_c/dx), as the
        # compiled clean stamp takes them
        self.arrays = tuple(np.ascontiguousarray(a, dtype=np.float64)
                            for a in (breakpoints_m, k0, dk, t0, dt))

    @classmethod
    def of(cls, track) -> _TrackTable | None:
        """The table of ``track``, or None if it is not a piecewise-linear track (or does not
        reproduce it exactly)."""
        need = ("breakpoints_m", "curvature", "cant_rad", "curvature_gradient", "cant_gradient")
        if track is None or not all(hasattr(track, a) for a in need):
            return None
        try:
            bp = [float(b) for b in np.asarray(track.breakpoints_m, float)]
            if len(bp) < 2 or any(b1 <= b0 for b0, b1 in itertools.pairwise(bp)):
                return None
            mids = [0.5 * (b0 + b1) for b0, b1 in itertools.pairwise(bp)]
            table = cls(bp, [float(track.curvature(b)) for b in bp[:-1]],
                        [float(track.curvature_gradient(m)) for m in mids],
                        [float(track.cant_rad(b)) for b in bp[:-1]],
                        [float(track.cant_gradient(m)) for m in mids])
            probes = [*bp, *mids, bp[0] - 1.0, bp[-1] + 1.0,
                      *(b0 + 0.3 * (b1 - b0) for b0, b1 in itertools.pairwise(bp))]
            for x in probes:
                if table.lookup(x) != (float(track.curvature(x)), float(track.cant_rad(x)),
                                       float(track.curvature_gradient(x))):
                    return None
        except (TypeError, ValueError, IndexError):
            return None
        return table

    def lookup(self, x: float) -> tuple[float, float, float]:
        """(κ [1/m], θ_c [rad], dκ/dx [1/m²]) at chainage x (dκ/dx = 0 off the route):
        :func:`rail_adhesion.estimation.stamp_kernel.track_at`."""
        return self._track_at(*self.arrays, float(x))


# ---------------------------------------------------------------------------------------------
# The filter


def _minus_d_u(z: float, cos_cant: bool, d_row: tuple | None, inputs: TrackInputs) -> float:
    """z − D(θ_c) u of one block, written out: D has at most one non-zero entry per block
    (the gyro's −cos θ_c on the track yaw rate, or a constant row)."""
    if cos_cant:
        return z - (-math.cos(inputs.cant_rad)) * inputs.track_yaw_rate_radps
    if d_row is not None:
        return z - (d_row[0] * inputs.cant_deficiency_mps2 + d_row[1] * inputs.track_yaw_rate_radps
                    + d_row[2] * inputs.track_yaw_accel_radps2)
    return z


class CreepForceEstimator:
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
        (:class:`rail_adhesion.physics.track.Track`); needed by :meth:`process`. ``None`` →
        straight.
    sensor_rates_hz:
        Actual sample rates that override the configured ``rate_hz`` (R_v is kept, so
        R_d = R_v·rate: constant noise density, as :mod:`rail_adhesion.sim.sensors` models it).

    Raises :class:`UnobservableSensorSetError` (a ``ConfigError``/``ValueError``) when the
    enabled sensors cannot observe F_y and M_z (scaled PBH test, §7.3).

    Internally the states are scaled (x = S x̃, :data:`~rail_adhesion.estimation.model.
    STATE_SCALES`); every public quantity is in physical units.
    """

    def __init__(
        self,
        vehicle,
        config: EstimatorConfig | None = None,
        track=None,
        sensor_rates_hz: Mapping[str, float] | None = None,
    ) -> None:
        self.config = cfg = config if config is not None else load_estimator_config()
        self.vehicle = vehicle
        self.track = track
        self.model: AugmentedModel = augmented_model(
            vehicle, cfg.accel_roll_term, cfg.force_model.kinds, cfg.force_model.decays)
        self._n = self.model.n_state
        self._rate_index = {name: i for i, name in enumerate(self.model.state_names)
                            if name in RATE_STATE_NAMES}
        self.sensors = cfg.enabled_sensors
        self.observability = observability_report(self.model, self.sensors,
                                                   bias_robust=cfg.bias_robust_observability)
        if not self.observability.forces_observable:
            raise UnobservableSensorSetError(cfg.source, self.observability)
        self._gravity = float(vehicle.gravity_mps2)
        self._scales = self.model.scales
        self._a_s, self._b_s, self._g_s = self.model.scaled()
        qw = np.array([cfg.process_noise[n] for n in NOISE_NAMES])
        self._gqg_s = (self._g_s * qw) @ self._g_s.T
        rates = dict(sensor_rates_hz or {})
        bad = set(rates) - set(SENSOR_BLOCKS)
        if bad:
            raise ValueError(f"sensor_rates_hz: unknown block(s) {sorted(bad)}")
        self._rv: dict[str, float] = {}
        self._rd: dict[str, float] = {}
        self._c_s: dict[str, NDArray[np.float64]] = {}
        for name in self.sensors:
            sc = cfg.sensors[name]
            rate = float(rates.get(name, sc.rate_hz))
            if not rate > 0:
                raise ValueError(f"sensor_rates_hz[{name!r}] must be > 0")
            self._rv[name] = sc.intensity
            self._rd[name] = sc.intensity * rate
            self._c_s[name] = self.model.blocks[name].c * self._scales
        self._rate = {name: float(rates.get(name, cfg.sensors[name].rate_hz))
                      for name in self.sensors}
        self._cache: OrderedDict[int, _Discrete] = OrderedDict()
        self._last: _Discrete | None = None
        self._log_tol = math.log1p(cfg.dt_relative_tolerance) if cfg.dt_relative_tolerance else 0.0
        self.discretisations = 0  # number of expm evaluations (cache misses), for diagnostics
        self._eye = np.eye(self._n)
        self._scales_sq = self._scales[:N_STATE] ** 2
        self._force_scale_sq = np.outer(self._scales[FY:MZ + 1], self._scales[FY:MZ + 1])
        self._p0_force_var = np.array([(cfg.initial_std[STATE_NAMES[i]] / self._scales[i]) ** 2
                                       for i in (FY, MZ)])
        self._kf = None
        if cfg.backend == "filterpy":
            from filterpy.kalman import KalmanFilter

            self._kf = KalmanFilter(dim_x=self._n, dim_z=1, dim_u=3)
        self.calibration = OffsetCalibrator(cfg.calibration, track, self.sensors)
        self._track_table = _TrackTable.of(track) if cfg.use_curve_inputs else None
        # per block, what one scalar update needs: (C̃ row, R_d, pseudo, gyro cos θ_c term,
        # constant D row as floats or None when it is zero)
        self._block: dict[str, tuple] = {}
        for name in self.sensors:
            b = self.model.blocks[name]
            d = tuple(float(v) for v in b.d)
            self._block[name] = (self._c_s[name], self._rd[name], b.pseudo, b.cos_cant_input,
                                 d if any(d) else None)
        # the lean path (numpy backend, sampled_data): P stays exactly symmetric through the
        # rank-one updates, so it is symmetrised once per predict instead of once per update;
        # each stamp is one compiled call (kalman_kernel.stamp_step)
        self._lean = self._kf is None and cfg.mode == "sampled_data"
        from rail_adhesion.estimation import kalman_kernel  # deferred: numba

        self._kernel = kalman_kernel
        n = self._n
        self._work = (np.empty(n), np.empty((n, n)), np.empty(n), np.empty(n))
        # the blocks by index: the book-keeping arrays (reset()) and the kernel's C̃ rows, R_d
        self._index = {name: i for i, name in enumerate(self.sensors)}
        self._c_rows = np.array([self._c_s[name] for name in self.sensors])
        self._r_rows = np.array([self._rd[name] for name in self.sensors])
        self._pseudo_row = self._index.get("lateral_pseudo", -1)
        # Φ̃, Γ̃, u, Q̃_d placeholders for a stamp without a predict (the first, a repeated one)
        nb, nu_ = self._b_s.shape
        self._no_predict = (np.zeros((nb, nb)), np.zeros((nb, nu_)), np.zeros(nu_),
                            np.zeros((nb, nb)))
        self._no_bank = (np.zeros((1, 1)), np.zeros(1), np.zeros(1))  # fused, log det, x
        self._gate_args = None  # the kernel's gate arguments, formed at the first reset
        self._out = (np.empty(len(self.sensors) * 4), np.empty(len(self.sensors) * 4),
                     np.empty(len(self.sensors) * 4, dtype=np.bool_))
        self._out_rate = tuple(self._rate_index.get(n) for n in RATE_STATE_NAMES)
        self._ss_p: NDArray[np.float64] | None = None
        self._ss_gain: dict[str, NDArray[np.float64]] = {}
        self._ss_s: dict[str, float] = {}
        if cfg.mode == "steady_state":
            self._setup_steady_state()
        self.response_bank = self._make_response_bank(vehicle)
        self._clean = self._clean_stamp_setup()
        self._bank_t: float | None = None  # stamp whose readings _bank_z collects
        self._bank_z: dict[str, float] = {}
        self.reset()

    def _make_response_bank(self, vehicle) -> ResponseBank | None:
        """The dynamic-response bank (:mod:`rail_adhesion.estimation.response_bank`) when enabled
        and
        its five blocks are enabled at one rate; its noise is the filter's R_d per block."""
        rb = self.config.response_bank
        if not rb.enabled or any(s not in self.sensors for s in BANK_SENSORS):
            return None
        rates = {self._rate[s] for s in BANK_SENSORS}
        if len(rates) != 1:
            return None
        return ResponseBank(vehicle, rb, {s: self._rd[s] for s in BANK_SENSORS}, rates.pop())

    # -- set-up ----------------------------------------------------------------------------
    def _setup_steady_state(self) -> None:
        """CARE (§7.4, §7.5a) for the enabled blocks at their configured intensities:
        P = solve_continuous_are(Ãᵀ, C̃ᵀ, G̃QG̃ᵀ, R_v). Constant gain per block, discretised
        like the sampled-data update at the block's rate: k_i = P c_iᵀ/(c_i P c_iᵀ + R_v/Δt_i)
        (→ the Kalman–Bucy column P c_iᵀ R_v⁻¹ · Δt_i for R_v/Δt_i ≫ c_i P c_iᵀ)."""
        c = np.array([self._c_s[n] for n in self.sensors])
        rv = np.diag([self._rv[n] for n in self.sensors])
        try:
            p = solve_continuous_are(self._a_s.T, c.T, self._gqg_s, rv)
        except (np.linalg.LinAlgError, ValueError) as exc:
            raise ConfigError(self.config.source, "mode",
                              f"steady_state: no stabilising CARE solution ({exc})") from None
        p = 0.5 * (p + p.T)
        self._ss_p = p
        for n in self.sensors:
            ph = p @ self._c_s[n]
            s = float(self._c_s[n] @ ph) + self._rd[n]
            self._ss_gain[n] = ph / s
            self._ss_s[n] = s

    @property
    def continuous_gain(self) -> NDArray[np.float64] | None:
        """Steady-state Kalman–Bucy gain K = P Cᵀ R_v⁻¹ (physical units, rows = the 8 public
        states, columns in ``self.sensors`` order); ``None`` outside steady_state mode."""
        if self._ss_p is None:
            return None
        s = self._scales
        cols = [(self._ss_p @ self._c_s[n]) / self._rv[n] * s for n in self.sensors]
        return np.array(cols).T[:N_STATE]  # public states only

    def _initial_p(self) -> NDArray[np.float64]:
        """Scaled P0 = diag(initial_std²) over the internal states."""
        s = self._scales
        return np.diag([(self.config.initial_std[n] / s[i]) ** 2
                        for i, n in enumerate(self.model.state_names)])

    def _set(self, x: NDArray, p: NDArray) -> None:
        """Install a scaled state and covariance (P symmetrised; the CARE P in steady_state)."""
        self._x = np.ascontiguousarray(x, dtype=np.float64)
        self._p = np.ascontiguousarray(0.5 * (p + p.T))
        if self._ss_p is not None:
            self._p = self._ss_p.copy()
        if self._kf is not None:
            self._kf.x = self._x.reshape(-1, 1).copy()
            self._kf.P = self._p.copy()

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
        self._set(x / s, p)
        # book-keeping of the gate and of divergence, in the compiled kernel's layout:
        # refusals in a row and release per block; counters (kalman_kernel.N_UPDATES …); the
        # divergence window's clipped-NIS sum
        self._consecutive = np.zeros(len(self.sensors), dtype=np.int64)
        self._released = np.zeros(len(self.sensors), dtype=np.bool_)
        self._counters = np.zeros(self._kernel.N_COUNTERS, dtype=np.int64)
        self._window = np.zeros(1)
        self.nonfinite_readings = 0
        self.t_s = t_s
        self._chainage_m: float | None = None
        self._speed_mps: float | None = None
        self._t_pseudo: float | None = None
        self._inputs: TrackInputs | None = None
        self.late_measurements = 0
        self.calibration.reset()
        if self.response_bank is not None:
            self.response_bank.reset()
        self._bank_t, self._bank_z = None, {}

    def _counter(name: str, doc: str, kind=int):  # a property factory in the class body
        def get(self) -> int:
            return kind(self._counters[getattr(self._kernel, name)])

        def set(self, value: int) -> None:
            self._counters[getattr(self._kernel, name)] = value

        return property(get, set, doc=doc)

    # views of the counters vector (kalman_kernel's layout)
    rejected_updates = _counter("REJECTED", "updates refused by the gate since the reset")
    resets = _counter("RESETS", "divergence resets since the reset")
    covariance_repairs = _counter("REPAIRS", "PSD repairs of P since the reset")
    _n_updates = _counter("N_UPDATES", "updates applied since the reset")
    _window_n = _counter("WINDOW_N", "updates in the current divergence window")
    _reset_pending = _counter("RESET_PENDING", "a divergence reset not yet reported", bool)
    del _counter

    @property
    def _window_nis(self) -> float:
        return float(self._window[0])

    @_window_nis.setter
    def _window_nis(self, value: float) -> None:
        self._window[0] = value

    def prepare(self, speed_mps: float) -> None:
        """Fill the caches the first samples would fill — Φ̃, Γ̃, Q̃_d at the fastest sensor's
        interval, the response bank's models at ``speed_mps``, the compiled code — without
        changing the state (a fresh filter stays fresh)."""
        rates = [r for name, r in self._rate.items() if name != "lateral_pseudo"]
        if rates:
            d = self.discrete(1.0 / max(rates))
            if self._lean:  # load the compiled stamp and update (on scratch copies)
                xp, tmp, ph, x_new = self._work
                x, p = self._x.copy(), self._p.copy()
                book = (self._consecutive.copy(), self._released.copy(),
                        self._counters.copy(), self._window.copy())
                nu_out, nis_out, ok_out = (a.copy() for a in self._out)
                self._kernel.stamp_step(
                    x, p, d.phi, d.gamma, np.zeros(d.gamma.shape[1]), d.qd, 1, -1, 0.0,
                    np.zeros(1, dtype=np.int64), np.zeros(1), nu_out, nis_out, ok_out,
                    self._c_rows, self._r_rows, *self._gates(), *book, xp, tmp, ph, x_new)
                self._kernel.gated_update(x, p, self._c_rows[0], self._r_rows[0], 0.0, 0,
                                          *self._gates(), *book, ph, x_new)
        if self.response_bank is not None and speed_mps > 1.0:
            self.response_bank.prepare(speed_mps)
        if self._clean is not None and rates and self.t_s is None:
            # load the compiled clean stamp (its first call costs tens of ms): two stamps on
            # the fresh filter, then back to the fresh state
            for k in range(2):
                self.process_clean_stamp(k / max(rates), 0.0, speed_mps, (0.0,) * 5)
            self.reset()

    # -- discretisation cache ----------------------------------------------------------------
    def discrete(self, dt_s: float) -> _Discrete:
        """Scaled Φ̃, Γ̃, Q̃_d for Δt, cached; a cached entry is reused while Δt stays within
        ``dt_relative_tolerance`` of it (A does not depend on V, so Δt is the only key)."""
        last = self._last
        tol = self.config.dt_relative_tolerance
        if last is not None and abs(dt_s - last.dt_s) <= tol * last.dt_s:
            return last
        key = round(math.log(dt_s) / self._log_tol) if self._log_tol else dt_s
        entry = self._cache.get(key)
        if entry is None or abs(dt_s - entry.dt_s) > tol * entry.dt_s:
            phi, gamma, qd = discretise(self._a_s, self._b_s, self._gqg_s, dt_s)
            entry = _Discrete(dt_s, phi, gamma, qd)
            self.discretisations += 1
            self._cache[key] = entry
            if len(self._cache) > self.config.dt_cache_size:
                self._cache.popitem(last=False)
        else:
            self._cache.move_to_end(key)
        self._last = entry
        return entry

    # -- inputs ----------------------------------------------------------------------------
    def inputs_at(self, chainage_m: float, speed_mps: float, accel_mps2: float = 0.0
                  ) -> TrackInputs:
        """Track inputs at a chainage from ``self.track`` (straight without a track, or with
        ``use_curve_inputs: false``, which zeroes κ, θ_c, dκ/dx)."""
        if self.track is None or not self.config.use_curve_inputs:
            return TrackInputs.straight(speed_mps)
        if self._track_table is not None:
            kappa, cant, grad = self._track_table.lookup(float(chainage_m))
            return TrackInputs.from_track(kappa, cant, grad, speed_mps, accel_mps2, self._gravity)
        tr = self.track
        return TrackInputs.from_track(
            float(tr.curvature(chainage_m)), float(tr.cant_rad(chainage_m)),
            float(tr.curvature_gradient(chainage_m)), speed_mps, accel_mps2, self._gravity)

    def _effective(self, inputs: TrackInputs) -> TrackInputs:
        if self.config.use_curve_inputs:
            return inputs
        return TrackInputs.straight(inputs.speed_mps)

    # -- low-level cycle ---------------------------------------------------------------------
    def _steps(self, dt_s: float) -> tuple[int, _Discrete]:
        """A predict over Δt as n equal steps of at most ``max_predict_step_s``, and the
        discretisation of one."""
        h_max = self.config.max_predict_step_s
        n = 1 if dt_s <= h_max else math.ceil(dt_s / h_max)
        return n, self.discrete(dt_s / n)

    def predict(self, dt_s: float, inputs: TrackInputs) -> None:
        """Propagate over Δt with inputs held (ZOH): x̃ ← Φ̃x̃ + Γ̃u, P̃ ← Φ̃P̃Φ̃ᵀ + Q̃_d.
        Gaps longer than ``max_predict_step_s`` are split (same inputs)."""
        if dt_s <= 0.0:
            return
        u = self._effective(inputs).vector()
        n, d = self._steps(dt_s)
        steady = self._ss_p is not None
        if self._lean:  # compiled, the arithmetic of the offline batch run (kalman_kernel)
            kernel, (xp, tmp, _, _) = self._kernel, self._work
            for _ in range(n):
                kernel.predict(self._x, self._p, d.phi, d.gamma, u, d.qd, xp, tmp)
            return
        for _ in range(n):
            if self._kf is not None:
                kf = self._kf
                if steady:
                    kf.x = d.phi @ kf.x + d.gamma @ u.reshape(-1, 1)
                else:
                    kf.predict(u=u.reshape(-1, 1), B=d.gamma, F=d.phi, Q=d.qd)
            else:
                self._x = d.phi @ self._x + d.gamma @ u
                if not steady:
                    self._p = d.phi @ self._p @ d.phi_t + d.qd

    def update(self, sensor: str, z: float | None, inputs: TrackInputs,
               t_s: float = math.nan, chainage_m: float = math.nan) -> CreepForceEstimate:
        """Apply one measurement block (Joseph-form covariance update), behind the gate.

        ``z`` may be ``None`` only for ``lateral_pseudo`` (the reading a r0 κ/λ is made here).
        A non-finite reading is refused (``nonfinite_readings``); an update whose NIS ν²/S
        exceeds ``gating.nis_threshold`` (robot_localization-style Mahalanobis gate) or would
        make the state non-finite is refused (``rejected_updates``). Refused updates leave x̂
        and P as predicted and add nothing to the NIS. Divergence (``_check_divergence``)
        resets the filter.
        """
        inputs_eff = self._effective(inputs)
        nu, nis, dof = self._apply(sensor, z, inputs_eff)
        return self._output(sensor, np.array([nu]), nis, dof, inputs_eff, t_s, chainage_m)

    def _apply(self, sensor: str, z: float | None, inputs: TrackInputs) -> tuple[float, float, int]:
        """:meth:`update` without building the output: (innovation, NIS, dof) with ``inputs``
        already effective. The innovation is 0 for a non-finite reading or innovation."""
        blk = self._block.get(sensor)
        if blk is None:
            raise KeyError(f"sensor {sensor!r} is not enabled (enabled: {', '.join(self.sensors)})")
        h, r, pseudo, cos_cant, d_row = blk
        if pseudo:
            z = self.model.pseudo_lateral_m(inputs.curvature_per_m)
        elif z is None:
            raise ValueError(f"{sensor}: a reading is required")
        z = float(z)
        if not math.isfinite(z):
            self.nonfinite_readings += 1
            return 0.0, 0.0, 0
        z_eff = _minus_d_u(z, cos_cant, d_row, inputs)
        if self._lean:
            return self._apply_lean(sensor, z_eff)
        kf = self._kf
        x = kf.x[:, 0] if kf is not None else self._x
        if self._ss_p is not None:
            s = self._ss_s[sensor]
        else:
            p = kf.P if kf is not None else self._p
            ph = p @ h
            s = float(h @ ph) + r
        nu = z_eff - float(h @ x)
        with np.errstate(over="ignore", invalid="ignore"):
            nis = nu * nu / s
        gate = self.config.gating
        # steady_state has no covariance that could grow while updates are refused, so a gate
        # would lock it out after any transient: there only non-finite updates are refused
        gated = (gate.enabled and self._ss_p is None
                 and not self._released[self._index[sensor]])
        if not (math.isfinite(nis) and s > 0.0) or (gated and nis > gate.nis_threshold):
            return self._refuse(sensor, nu)
        x_prior = x.copy()
        p_prior = None
        if self._ss_p is not None:
            x = x + self._ss_gain[sensor] * nu
            if kf is not None:
                kf.x = x.reshape(-1, 1)
            else:
                self._x = x
        else:
            p_prior = kf.P.copy()
            kf.update(np.array([[z_eff]]), R=np.array([[r]]), H=h.reshape(1, -1))
            nu, s = float(kf.y[0, 0]), float(kf.S[0, 0])
            x = kf.x[:, 0]
        if not np.all(np.isfinite(x)):  # overflow of a huge finite reading: undo, refuse
            self._set(x_prior, p_prior if p_prior is not None else self._p)
            return self._refuse(sensor, nu)
        self._accepted(sensor, nis)
        return nu, nis, 1

    def _apply_lean(self, sensor: str, z_eff: float) -> tuple[float, float, int]:
        """The compiled sampled-data update with its book-keeping
        (:func:`rail_adhesion.estimation.kalman_kernel.gated_update`). With ph = P̃c̃ᵀ, s = c̃ph +
        R_d and
        K = ph/s the Joseph form (I − Kc̃)P̃(I − Kc̃)ᵀ + R_d KKᵀ equals P̃ − ph phᵀ/s (it expands
        to P̃ − K phᵀ − ph Kᵀ + s KKᵀ); it is applied as P̃ − g gᵀ with g = ph/√s, which keeps
        P̃ exactly symmetric (g_i g_j = g_j g_i in floating point)."""
        b = self._index[sensor]
        _, _, ph, x_new = self._work
        nu, nis, applied = self._kernel.gated_update(
            self._x, self._p, self._c_rows[b], self._r_rows[b], z_eff, b, *self._gates(),
            self._consecutive, self._released, self._counters, self._window, ph, x_new)
        return nu, nis, int(applied)

    def _gates(self) -> tuple:
        """The kernel's gate and divergence arguments (P0, F_y/M_z indexes, gate, window,
        variance limits, PSD check interval)."""
        if self._gate_args is None:
            gate = self.config.gating
            self._gate_args = (
                self._initial_p(), FY, MZ, bool(gate.enabled), float(gate.nis_threshold),
                int(gate.max_consecutive_rejections), int(gate.divergence_window_updates),
                float(gate.divergence_nis_ratio),
                np.ascontiguousarray(gate.divergence_std_factor**2 * self._p0_force_var),
                int(self.config.covariance_check_interval))
        return self._gate_args

    def _accepted(self, sensor: str, nis: float) -> None:
        """Book-keeping of an applied update (filterpy backend, steady_state; the lean path's
        is compiled): gate counters, PSD guard, divergence window."""
        b = self._index[sensor]
        self._consecutive[b] = 0
        self._released[b] = False
        self._n_updates += 1
        gate = self.config.gating
        if self._ss_p is None:
            self._guard_covariance()
        self._window_nis += min(nis, gate.nis_threshold)
        self._window_n += 1
        if gate.enabled and self._window_n >= gate.divergence_window_updates:
            self._check_divergence()

    def _refuse(self, sensor: str, nu: float) -> tuple[float, float, int]:
        """Count a refused update. After ``max_consecutive_rejections`` in a row the block's
        next finite update is applied ungated: the gate must not lock the filter out after a
        genuine jump of the forces (e.g. flange contact, which the F_y state absorbs, §7.2).
        A refused update enters the divergence window at the gate value."""
        gate = self.config.gating
        b = self._index[sensor]
        self.rejected_updates += 1
        self._consecutive[b] += 1
        if gate.enabled and self._consecutive[b] >= gate.max_consecutive_rejections:
            self._released[b] = True
        if gate.enabled:
            self._window_nis += gate.nis_threshold
            self._window_n += 1
            self._check_divergence()
        return (nu if math.isfinite(nu) else 0.0), 0.0, 0

    def _check_divergence(self) -> None:
        """Divergence test over ``divergence_window_updates`` updates: the mean of the NIS
        clipped at the gate (a refused update counts as the gate value) above
        ``divergence_nis_ratio`` (expectation ≈ 1; clipping keeps single outliers such as a
        flange impact from resetting the filter), or a force variance above
        (``divergence_std_factor`` × initial_std)² (covariance blow-up)."""
        gate = self.config.gating
        if not gate.enabled or self._window_n < gate.divergence_window_updates:
            return
        mean = self._window_nis / self._window_n
        self._window_nis, self._window_n = 0.0, 0
        p = self._kf.P if self._kf is not None else self._p
        var = np.array([p[FY, FY], p[MZ, MZ]])
        if mean > gate.divergence_nis_ratio or np.any(
                var > gate.divergence_std_factor**2 * self._p0_force_var):
            self._diverged()

    def _diverged(self) -> None:
        """Reset: force (and rate) states to zero, covariance to P0; finite kinematic states
        are kept. Counted in ``resets``; the next output carries ``reset = True``."""
        x = (self._kf.x[:, 0] if self._kf is not None else self._x).copy()
        x[~np.isfinite(x)] = 0.0
        x[FY:] = 0.0
        self._set(x, self._initial_p())
        self._consecutive[:] = 0
        self._released[:] = False
        self._window_nis, self._window_n = 0.0, 0
        self.resets += 1
        self._reset_pending = True

    def _guard_covariance(self) -> None:
        """Keep P symmetric every update; every ``covariance_check_interval`` updates clip
        negative eigenvalues (PSD), counting repairs. A non-finite P is a divergence."""
        kf = self._kf
        p = kf.P if kf is not None else self._p
        p = 0.5 * (p + p.T)
        if self._n_updates % self.config.covariance_check_interval == 0:
            if not np.all(np.isfinite(p)):
                self._diverged()
                return
            w, v = np.linalg.eigh(p)
            floor = 1e-12 * max(float(w[-1]), 1.0)
            if w[0] < floor * 1e-3:
                self.covariance_repairs += 1
                p = (v * np.maximum(w, floor)) @ v.T
        if kf is not None:
            kf.P = p
        else:
            self._p = np.ascontiguousarray(p)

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

    def _schedule(self, t_s: float, chainage_m: float, speed_mps: float, accel_mps2: float
                  ) -> tuple[TrackInputs, TrackInputs | None, float, bool] | None:
        """:meth:`_clock`, with the track inputs: (inputs at t, inputs of the predict to t or
        None, its Δt, whether the pseudo-measurement is due). None if t is in the past."""
        same = (self._inputs is not None and chainage_m == self._chainage_m
                and speed_mps == self._speed_mps)  # several sensors of one message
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

    def _advance(self, t_s: float, chainage_m: float, speed_mps: float, accel_mps2: float
                 ) -> TrackInputs | None:
        """Predict from the last time to t (:meth:`_schedule`), then the pseudo-measurement
        when due. Returns the inputs at t, or None if t is in the past."""
        schedule = self._schedule(t_s, chainage_m, speed_mps, accel_mps2)
        if schedule is None:
            return None
        now, mid, dt_s, due = schedule
        if mid is not None:
            self.predict(dt_s, mid)
        if due:  # a reset it triggers stays pending and is reported on the returned output
            self._apply("lateral_pseudo", None, self._effective(now))
        return now

    def process(self, sensor: str, z: float, t_s: float, chainage_m: float, speed_mps: float,
                accel_mps2: float = 0.0) -> CreepForceEstimate | None:
        """Predict to ``t_s`` and apply one reading. The pseudo-measurement (if enabled) is
        applied by the estimator itself at its configured rate. A reading older than the
        filter time is dropped (``late_measurements``) and None returned; so is one with a
        non-finite time, chainage or speed (counted in ``nonfinite_readings``). A non-finite
        reading is refused by :meth:`update` and never enters the auto-zero."""
        if not self._finite_stamp(t_s, chainage_m, speed_mps, accel_mps2):
            return None
        inputs = self._advance(t_s, chainage_m, speed_mps, accel_mps2)
        if inputs is None:
            return None
        z = float(z)
        if math.isfinite(z):
            z = self.calibration.correct(sensor, z, t_s, chainage_m, speed_mps)
        return self.update(sensor, z, inputs, t_s, chainage_m)

    def _finite_stamp(self, *values: float) -> bool:
        if all(math.isfinite(float(v)) for v in values):
            return True
        self.nonfinite_readings += 1
        return False

    def process_many(self, readings: Mapping[str, float], t_s: float, chainage_m: float,
                     speed_mps: float, accel_mps2: float = 0.0) -> CreepForceEstimate | None:
        """Several blocks with one time stamp (e.g. one IMU message): sequential scalar
        updates, which equal the joint update for independent noise. The returned NIS is the
        sum (= the joint NIS) with dof = number of readings; ``sensor`` joins the names."""
        return self.process_stamp((readings,), t_s, chainage_m, speed_mps, accel_mps2)

    #: the readings of a clean stamp (:meth:`process_clean_stamp`), grouped by message
    CLEAN_STAMP = (("wheelset_gyro", "wheelset_accelerometer"), ("bogie_accelerometer",),
                   ("suspension_lateral_deflection", "suspension_yaw_deflection"))

    def _clean_stamp_setup(self) -> tuple | None:
        """The constant arguments of the compiled clean stamp, or None where it does not apply
        (not the lean path; the enabled reading blocks are not exactly :data:`CLEAN_STAMP`; a
        track without a piecewise-linear table; a pseudo block with a D row)."""
        from rail_adhesion.estimation import stamp_kernel as sk  # deferred: numba
        names = [s for group in self.CLEAN_STAMP for s in group]
        if not self._lean or [s for s in self.sensors if s != "lateral_pseudo"] != names:
            return None
        track = self.track is not None and self.config.use_curve_inputs
        if track and self._track_table is None:
            return None
        if self._pseudo_row >= 0 and (self._block["lateral_pseudo"][3]
                                      or self._block["lateral_pseudo"][4] is not None):
            return None
        if self.response_bank is not None and tuple(names) != BANK_SENSORS:
            return None
        table = np.zeros((5, 2))
        if track:
            bp, *rows = self._track_table.arrays
            table = np.zeros((5, bp.size))
            table[0] = bp
            for i, row in enumerate(rows, start=1):
                table[i, :-1] = row
        blocks = np.array([[self.calibration.index.get(s, -1) for s in names],
                           [1 if self._block[s][3] else (2 if self._block[s][4] else 0)
                            for s in names],
                           [self._index[s] for s in names]], dtype=np.int64)
        d_rows = np.array([self._block[s][4] or (0.0, 0.0, 0.0) for s in names])
        p_init, fy, mz, gate_on, threshold, max_consecutive, window, ratio, var_limit, \
            check_interval = self._gates()
        m = self.model
        cal = self.calibration
        floats = np.zeros(sk.N_FLOATS)
        floats[[sk.C_GRAVITY, sk.C_MAX_GAP, sk.C_DECAY, sk.C_PSEUDO_AR, sk.C_CONICITY,
                sk.C_THRESHOLD, sk.C_RATIO, sk.C_ROLL_FACTOR, sk.C_HALF_SPACING,
                sk.C_ROLLING_RADIUS, sk.C_MIN_SPEED]] = (
            self._gravity, cal.config.max_gap_s, cal.decay_per_m,
            m.half_spacing_m * m.rolling_radius_m, m.conicity, threshold, ratio,
            1.0 + m.rolling_radius_m * m.roll_per_m, m.half_spacing_m, m.rolling_radius_m,
            self.config.min_speed_mps)
        ints = np.zeros(sk.I_CONDITIONS + 4, dtype=np.int64)
        ri_f, ri_m = (-1 if i is None else i for i in self._out_rate)
        ints[:sk.I_CONDITIONS] = (fy, mz, gate_on, max_consecutive, window, check_interval,
                                  track, ri_f, ri_m, Y, YD, PSI, PSID, N_STATE,
                                  len(self.CLEAN_STAMP[-1]))
        if self.response_bank is not None:
            ints[sk.I_CONDITIONS:] = self.response_bank.condition_index
        n = self._n
        work = (np.empty(sk.OUT_SIZE), np.empty(10 + 3 * len(names) + 3 * n),
                np.empty((n, n)), np.empty(len(names), dtype=np.bool_))
        constants = (table, blocks, d_rows, self._c_rows, self._r_rows, p_init, var_limit,
                     np.ascontiguousarray(self._scales), np.ascontiguousarray(
                         self._force_scale_sq), floats, ints)
        return sk, constants, work, "+".join(self.CLEAN_STAMP[-1])

    @property
    def clean_stamp_applies(self) -> bool:
        """Whether :meth:`process_clean_stamp` runs compiled (else it falls back)."""
        return self._clean is not None

    def process_clean_stamp(self, t_s: float, chainage_m: float, speed_mps: float,
                            z: Sequence[float]) -> tuple[CreepForceEstimate | None, bool]:
        """:meth:`process_stamp` of one stamp's three reading messages (:data:`CLEAN_STAMP`:
        wheelset IMU, suspended-mass IMU, deflection) carrying every enabled block, finite,
        ``z`` in that order — the common case of a healthy stream — as one compiled call
        (:func:`rail_adhesion.estimation.stamp_kernel.clean_stamp`, with the response bank's step
        and the
        output's numbers): the same numbers and counters. Returns the estimate and whether
        its chainage, forces, covariance, state and variances are known to be finite (False:
        not checked). Falls back to :meth:`process_stamp` where the clean stamp does not
        apply."""
        clean = self._clean
        if clean is None or not math.isfinite(sum(z)):  # sum: NaN/inf if any is, or overflow
            readings = iter(z)
            messages = [{name: next(readings) for name in group} for group in self.CLEAN_STAMP]
            return self.process_stamp(messages, t_s, chainage_m, speed_mps), False
        if not (math.isfinite(t_s) and math.isfinite(chainage_m) and math.isfinite(speed_mps)):
            self.nonfinite_readings += 1  # as _finite_stamp
            return None, False
        sk, constants, (out, work, tmp, applied), sensor = clean
        clock = self._clock(t_s, chainage_m, speed_mps)
        if clock is None:  # late
            return None, False
        self._inputs = None  # the next process_stamp looks the inputs up again
        dt_s, x_mid, v_mid, due = clock
        if x_mid is None:  # no last chainage: the predict's inputs are the ones at t
            x_mid, v_mid = chainage_m, speed_mps
        n_predict = 0
        phi, gamma, _, qd = self._no_predict
        if dt_s > 0.0:
            n_predict, d = self._steps(dt_s)
            phi, gamma, qd = d.phi, d.gamma, d.qd
        pseudo_row = self._pseudo_row if due else -1
        bank = self.response_bank
        stepping = bank.stepping(t_s, speed_mps) if bank is not None else None
        fused, log_det, bank_x = ((stepping.fused, stepping.log_det, bank.state)
                                  if stepping is not None else self._no_bank)
        cal = self.calibration
        sk.clean_stamp(
            self._x, self._p, self._consecutive, self._released, self._counters, self._window,
            phi, gamma, qd, *constants, cal.zones_lo, cal.zones_hi, cal.zone_hint, cal.table,
            fused, log_det, bank_x, np.array(z, dtype=np.float64), float(t_s),
            float(chainage_m), float(speed_mps), x_mid, v_mid, n_predict, pseudo_row,
            stepping is not None, out, work, tmp, applied)
        o = out.copy()
        values = o.tolist()
        response = None
        if stepping is not None:
            if bank.stepped(t_s):
                response = (tuple(values[sk.OUT_LL:sk.OUT_LL + 4]),
                            tuple(values[sk.OUT_Q:sk.OUT_Q + 4]))
        elif bank is not None:  # (re)start or reset: as update() does it
            inputs = TrackInputs(*values[sk.OUT_NOW:sk.OUT_NOW + 5], float(speed_mps))
            bank.update(t_s, values[sk.OUT_CORRECTED:sk.OUT_CORRECTED + 5], inputs)
        if bank is not None:
            self._bank_t, self._bank_z = t_s, {}
        counters = self._counters.tolist()
        k = self._kernel
        reset = bool(counters[k.RESET_PENDING])
        self._counters[k.RESET_PENDING] = 0
        fy, mz = values[sk.OUT_STATE + FY], values[sk.OUT_STATE + MZ]
        return CreepForceEstimate(
            t_s, chainage_m, sensor, fy, mz, o[sk.OUT_FC:sk.OUT_FC + 4].reshape(2, 2),
            o[sk.OUT_STATE:sk.OUT_STATE + N_STATE], o[sk.OUT_VAR:sk.OUT_VAR + N_STATE],
            values[sk.OUT_SY], values[sk.OUT_SXL], o[sk.OUT_NU:sk.OUT_NU + 2],
            values[sk.OUT_NIS], int(values[sk.OUT_DOF]), counters[k.REPAIRS], cal.calibrated,
            cal.offsets, counters[k.REJECTED], self.nonfinite_readings, counters[k.RESETS],
            reset, (values[sk.OUT_RATE], values[sk.OUT_RATE + 1]),
            *(response if response is not None else (_NAN4, _NAN4))), values[sk.OUT_FINITE] == 1.0

    def process_stamp(self, messages: Sequence[Mapping[str, float]], t_s: float,
                      chainage_m: float, speed_mps: float, accel_mps2: float = 0.0
                      ) -> CreepForceEstimate | None:
        """The readings of every message of one time stamp, message by message in order:
        the numbers of :meth:`process_many` on each message in turn (one predict, the
        pseudo-measurement when due, the blocks' updates in order), with one output — the
        last message's innovations, NIS (its sum) and names — instead of one per message.
        A reset anywhere in the stamp is reported on that output. On the lean path the
        predict and the updates are one compiled call (:meth:`_lean_stamp`)."""
        if not self._finite_stamp(t_s, chainage_m, speed_mps, accel_mps2):
            return None
        schedule = self._schedule(t_s, chainage_m, speed_mps, accel_mps2)
        if schedule is None:
            return None
        now, mid, dt_s, due = schedule
        inputs_eff = self._effective(now)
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
        if self._lean:
            results = self._lean_stamp(mid, dt_s, due, inputs_eff, names, zs)
        else:
            if mid is not None:
                self.predict(dt_s, mid)
            if due:
                self._apply("lateral_pseudo", None, inputs_eff)
            apply = self._apply
            results = [apply(name, z, inputs_eff) for name, z in zip(names, zs, strict=True)]
        last = next((m for m in reversed(messages) if m), None)
        if last is None:
            return None
        bank = self.response_bank
        response = None
        if bank is not None:
            if self._bank_t != t_s:
                self._bank_t, self._bank_z = t_s, {}
            self._bank_z.update(zip(names, zs, strict=True))
            if len(self._bank_z) == len(BANK_SENSORS):
                response = bank.update(t_s, [self._bank_z[s] for s in BANK_SENSORS],
                                       inputs_eff)
                self._bank_z = {}
        tail = results[len(results) - len(last):]
        return self._output("+".join(last), np.array([r[0] for r in tail]),
                            sum(r[1] for r in tail), sum(r[2] for r in tail), inputs_eff, t_s,
                            chainage_m, response)

    def _lean_stamp(self, mid: TrackInputs | None, dt_s: float, due: bool,
                    inputs: TrackInputs, names: list[str], zs: list[float]
                    ) -> list[tuple[float, float, int]]:
        """One stamp of the lean path as one compiled call
        (:func:`rail_adhesion.estimation.kalman_kernel.stamp_step`): the predict over Δt with
        ``mid``
        (split as :meth:`predict` splits it), the pseudo-measurement when ``due``, then the
        readings z − D u in order. Returns (ν, NIS, dof) per reading (0, 0, 0 for a
        non-finite one, which is counted and not applied)."""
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
                z_eff.append(_minus_d_u(z, blk[3], blk[4], inputs))
            else:
                self.nonfinite_readings += 1
        pseudo_row, z_pseudo = -1, 0.0
        if due:
            blk = block["lateral_pseudo"]
            z_pseudo = self.model.pseudo_lateral_m(inputs.curvature_per_m)
            if math.isfinite(z_pseudo):
                pseudo_row = self._pseudo_row
                z_pseudo = _minus_d_u(z_pseudo, blk[3], blk[4], inputs)
            else:
                self.nonfinite_readings += 1
        if mid is not None and dt_s > 0.0:
            u = self._effective(mid).vector()
            n_predict, d = self._steps(dt_s)
            phi, gamma, qd = d.phi, d.gamma, d.qd
        else:
            n_predict, (phi, gamma, u, qd) = 0, self._no_predict
        nu_out, nis_out, ok_out = self._out
        if len(rows) > nu_out.size:
            self._out = nu_out, nis_out, ok_out = (np.empty(len(rows)), np.empty(len(rows)),
                                                   np.empty(len(rows), dtype=np.bool_))
        xp, tmp, ph, x_new = self._work
        self._kernel.stamp_step(
            self._x, self._p, phi, gamma, u, qd, n_predict, pseudo_row, z_pseudo,
            np.array(rows, dtype=np.int64), np.array(z_eff, dtype=np.float64), nu_out, nis_out,
            ok_out, self._c_rows, self._r_rows, *self._gates(), self._consecutive,
            self._released, self._counters, self._window, xp, tmp, ph, x_new)
        k = len(rows)
        applied = [(nu, nis, int(ok)) for nu, nis, ok in zip(
            nu_out[:k].tolist(), nis_out[:k].tolist(), ok_out[:k].tolist(), strict=True)]
        if k == len(zs):
            return applied
        kernel = iter(applied)
        return [next(kernel) if ok else (0.0, 0.0, 0) for ok in finite]

    # -- batch steady-state path (offline) -----------------------------------------------------
    def run_steady_state_batch(self, t_s, chainage_m, speed_mps,
                               readings: Mapping[str, Any]) -> BatchEstimate:
        """The whole run at once in ``mode: steady_state`` (§7.5a): with constant gains the
        filter is the linear recursion x̃_k = M(Φ̃x̃_{k−1} + Γ̃u_k) + N z̃_k (M, N: the block
        updates composed in canonical order, with and without the pseudo-measurement), run as
        one matrix–vector product per sample on inputs and offset-corrected readings
        precomputed over the run; innovations and NIS follow vectorised.

        Same numbers as feeding the samples one by one to :meth:`process_many` in that mode
        (each sample's blocks in canonical order), to rounding. Needs a freshly reset filter,
        a uniform sample interval (within ``dt_relative_tolerance``, ≤ ``max_predict_step_s``),
        every enabled block in ``readings`` and finite values; raises ValueError otherwise,
        and if the run would trip the divergence reset (the per-sample path handles that).
        An explicit offline option: nothing in the per-sample path uses it.
        """
        if self.config.mode != "steady_state" or self._kf is not None:
            raise ValueError("run_steady_state_batch needs mode steady_state, backend numpy")
        run = self._batch_run(t_s, chainage_m, speed_mps, readings)
        t, xc, v, names, z, cal_flags, offsets, now, u_mid, z_eff, due, z_p, d = run
        n = t.size
        pseudo = "lateral_pseudo" in self._c_s
        cal = self.calibration
        # composed updates: x ← (I − k c) x + k z̃ per block, in order
        dim = self._n
        eye = np.eye(dim)
        order = (["lateral_pseudo"] if pseudo else []) + names

        def composed(blocks):
            m_mat, n_cols = eye.copy(), {}
            for s in blocks:
                f = eye - np.outer(self._ss_gain[s], self._c_s[s])
                m_mat = f @ m_mat
                n_cols = {k: f @ c for k, c in n_cols.items()}
                n_cols[s] = self._ss_gain[s].copy()
            return m_mat, n_cols

        m_all, n_all = composed(order)
        m_np, n_np = composed(names)
        drive_np = z_eff.T @ np.array([n_np[s] for s in names])
        drive_all = z_eff.T @ np.array([n_all[s] for s in names])
        if pseudo:
            drive_all += z_p[:, None] * n_all["lateral_pseudo"]
        drive = np.where(due[:, None], drive_all, drive_np)
        a_np, a_all = m_np @ d.phi, m_all @ d.phi
        drive[1:] += np.where(due[1:, None], u_mid @ (m_all @ d.gamma).T,
                              u_mid @ (m_np @ d.gamma).T)
        from rail_adhesion.estimation.recursion import (  # deferred: numba
            linear_recursion,  # numba: only offline batch runs
        )

        xs = np.empty((n, dim))
        xs[0] = (m_all if due[0] else m_np) @ self._x + drive[0]
        xs[1:] = linear_recursion(np.stack([a_np, a_all]), drive[1:], xs[0], due[1:])
        # innovations and NIS: the per-block sub-steps, vectorised over the samples
        x_sub = np.empty((n, dim))
        x_sub[0] = self._x
        x_sub[1:] = xs[:-1] @ d.phi.T + u_mid @ d.gamma.T
        nis_blocks = []
        if pseudo:
            nu = z_p - x_sub @ self._c_s["lateral_pseudo"]
            nis_p = np.where(due, nu * nu / self._ss_s["lateral_pseudo"], 0.0)
            x_sub += np.where(due, nu, 0.0)[:, None] * self._ss_gain["lateral_pseudo"]
        innovation = np.empty((n, len(names)))
        for i, s in enumerate(names):
            nu = z_eff[i] - x_sub @ self._c_s[s]
            innovation[:, i] = nu
            nis_blocks.append(nu * nu / self._ss_s[s])
            x_sub += nu[:, None] * self._ss_gain[s]
        nis = np.array(nis_blocks).T  # (n, m)
        self._batch_divergence_check(nis, nis_p if pseudo else None, due)
        p = self._ss_p
        var = np.broadcast_to(p.diagonal()[:N_STATE] * self._scales_sq, (n, N_STATE)).copy()
        fc = np.broadcast_to(p[FY:MZ + 1, FY:MZ + 1] * self._force_scale_sq, (n, 2, 2)).copy()
        state, s_y, s_xl, rate = self._batch_finish(t, xc, v, now, due, xs)
        self._n_updates += int(due.sum()) + n * len(names)
        return BatchEstimate(t_s=t, lateral_force_n=state[:, FY].copy(),
                             yaw_moment_nm=state[:, MZ].copy(), force_covariance=fc,
                             state=state, state_variance=var, creepage_lateral=s_y,
                             creepage_longitudinal_left=s_xl, innovation=innovation,
                             nis=nis, sensors=tuple(names), calibrated=cal_flags,
                             offsets=offsets, offset_sensors=tuple(cal.sensors),
                             force_rate=rate, corrected=z.T.copy(),
                             inputs_now=now)

    def _batch_run(self, t_s, chainage_m, speed_mps, readings: Mapping[str, Any]) -> tuple:
        """What both batch paths need, formed over the run as the per-sample path forms it per
        sample: stamps, chainage, speed, the enabled reading blocks, the auto-zeroed readings
        (m, n), calibrated flags and offsets, the inputs now and at each predict's
        mid-chainage, z − D u, the pseudo-measurement's schedule and value, Φ̃/Γ̃/Q̃_d."""
        if self.t_s is not None:
            raise ValueError("a batch run needs a freshly reset filter")
        t = np.asarray(t_s, float)
        xc = np.asarray(chainage_m, float)
        v = np.asarray(speed_mps, float)
        names = [s for s in self.sensors if s != "lateral_pseudo"]
        if set(readings) != set(names):
            raise ValueError(f"readings must hold exactly {', '.join(names)}")
        z = np.array([np.asarray(readings[s], float) for s in names])  # (m, n)
        n = t.size
        if n < 2 or not all(a.shape == (n,) for a in (xc, v)) or z.shape != (len(names), n):
            raise ValueError("t_s, chainage_m, speed_mps and every reading need one length")
        if not (np.isfinite(t).all() and np.isfinite(xc).all() and np.isfinite(v).all()
                and np.isfinite(z).all()):
            raise ValueError("a batch run needs finite stamps and readings")
        dt = np.diff(t)
        d = self.discrete(float(dt[0]))
        tol = self.config.dt_relative_tolerance
        if (np.abs(dt - d.dt_s) > tol * d.dt_s).any() or d.dt_s > self.config.max_predict_step_s:
            raise ValueError("a batch run needs a uniform sample interval")
        # offset-corrected readings: the auto-zero depends on the readings only, not on x̂
        cal = self.calibration
        z, cal_flags, offset_rows = cal.correct_run(names, z, t, xc, v)
        zeroed = [names.index(s) for s in cal.sensors]
        offsets = offset_rows[zeroed].T
        # inputs now (readings, pseudo) and at the mid-chainage (predict), as inputs_at
        now = self._batch_inputs(xc, v)
        mid = self._batch_inputs(0.5 * (xc[1:] + xc[:-1]), 0.5 * (v[1:] + v[:-1]))
        u_mid = np.stack(mid[:3], axis=1)
        a_nc, vk, dvk, kappa, cant = now
        z_eff = z.copy()
        for i, s in enumerate(names):
            blk = self.model.blocks[s]
            if blk.cos_cant_input:
                z_eff[i] -= -np.cos(cant) * vk
            elif blk.d.any():
                z_eff[i] -= blk.d[0] * a_nc + blk.d[1] * vk + blk.d[2] * dvk
        # the pseudo-measurement schedule of _advance
        due = np.zeros(n, bool)
        z_p = None
        if "lateral_pseudo" in self._c_s:
            period = (1.0 / self._rate["lateral_pseudo"]) * (1.0 - 1e-6)
            last = None
            for k, tk in enumerate(t.tolist()):
                if last is None or tk - last >= period:
                    due[k], last = True, tk
            z_p = self.model.pseudo_lateral_m(kappa)
        return t, xc, v, names, z, cal_flags, offsets, now, u_mid, z_eff, due, z_p, d

    def run_sampled_data_batch(self, t_s, chainage_m, speed_mps,
                               readings: Mapping[str, Any]) -> BatchEstimate:
        """The whole run at once in ``mode: sampled_data`` (numpy backend): the per-sample
        sequence of :meth:`process_stamp` for the wheelset IMU, suspended-mass IMU and
        deflection messages of each stamp — predict, the pseudo-measurement when due, the
        gated scalar updates with their book-keeping — compiled
        (:func:`rail_adhesion.estimation.kalman_kernel.sampled_data_run`) on inputs and auto-zeroed
        readings formed over the run. The same numbers as the message path bit for bit (both
        run the kernel's predict and scalar update) and the same counters
        (tests/test_engine_batch.py). Needs a freshly reset filter, a uniform
        sample interval, every enabled block in ``readings``, finite values, and the blocks
        in message order (raises ValueError otherwise)."""
        if self.config.mode != "sampled_data" or self._kf is not None:
            raise ValueError("run_sampled_data_batch needs mode sampled_data, backend numpy")
        groups = {"wheelset_gyro": 0, "wheelset_accelerometer": 0, "bogie_accelerometer": 1,
                  "suspension_lateral_deflection": 2, "suspension_yaw_deflection": 2}
        names = [s for s in self.sensors if s != "lateral_pseudo"]
        group = [groups[s] for s in names]
        if group != sorted(group):
            raise ValueError("run_sampled_data_batch needs the blocks in message order")
        run = self._batch_run(t_s, chainage_m, speed_mps, readings)
        t, xc, v, names, z, cal_flags, offsets, now, u_mid, z_eff, due, z_p, d = run
        n = t.size
        from rail_adhesion.estimation.kalman_kernel import (  # deferred: numba
            sampled_data_run,  # numba: offline batch only
        )

        pseudo = z_p is not None
        # the kernel's blocks: the readings' in message order, then the pseudo block; the
        # book-keeping arrays follow that order and are mapped back to self.sensors after
        order = names + (["lateral_pseudo"] if pseudo else [])
        at = [self._index[s] for s in order]
        book = (self._consecutive[at], self._released[at], self._counters, self._window)
        p_init, _, _, *gates, check_interval = self._gates()
        (xs, pdiag, pforce, innovation, nis, applied, rejected, repairs, resets, reset_flag,
         _, p_end) = sampled_data_run(
            *(np.ascontiguousarray(a, dtype=np.float64) for a in (
                self._x, self._p, p_init, d.phi, d.gamma, d.qd, u_mid, self._c_rows[at],
                self._r_rows[at], z_eff.T)),
            len(names) if pseudo else -1,
            np.ascontiguousarray(due, dtype=np.bool_),
            np.ascontiguousarray(z_p if pseudo else np.zeros(n), dtype=np.float64),
            *gates, check_interval, FY, MZ, *book)
        self._consecutive[at], self._released[at] = book[0], book[1]
        var = pdiag[:, :N_STATE] * self._scales_sq
        fc = pforce * self._force_scale_sq
        state, s_y, s_xl, rate = self._batch_finish(t, xc, v, now, due, xs)
        self._p = p_end
        return BatchEstimate(t_s=t, lateral_force_n=state[:, FY].copy(),
                             yaw_moment_nm=state[:, MZ].copy(), force_covariance=fc,
                             state=state, state_variance=var, creepage_lateral=s_y,
                             creepage_longitudinal_left=s_xl, innovation=innovation,
                             nis=nis, sensors=tuple(names), calibrated=cal_flags,
                             offsets=offsets, offset_sensors=tuple(self.calibration.sensors),
                             force_rate=rate, corrected=z.T.copy(), inputs_now=now,
                             applied=applied, rejected_updates=rejected,
                             covariance_repairs=repairs, resets=resets, reset=reset_flag)

    def _batch_finish(self, t, xc, v, now, due, xs) -> tuple:
        """A batch run's outputs in physical units, as :meth:`_output` forms them (state,
        creepages, force rates), and the filter left where the per-sample path would be."""
        state = xs[:, :N_STATE] * self._scales[:N_STATE]
        m = self.model
        kappa = now[3]
        with np.errstate(divide="ignore", invalid="ignore"):
            s_y = (state[:, YD] * (1.0 + m.rolling_radius_m * m.roll_per_m)) / v - state[:, PSI]
            s_xl = (m.half_spacing_m * kappa - m.conicity * state[:, Y] / m.rolling_radius_m
                    - m.half_spacing_m * state[:, PSID] / v)
        slow = v < self.config.min_speed_mps
        s_y[slow] = s_xl[slow] = math.nan
        self._x = xs[-1].copy()
        self.t_s = float(t[-1])
        self._chainage_m, self._speed_mps = float(xc[-1]), float(v[-1])
        self._inputs = TrackInputs(*(float(a[-1]) for a in now), float(v[-1]))
        if due.any():
            self._t_pseudo = float(t[due][-1])
        rate = np.zeros((xs.shape[0], 2))
        for j, ri in enumerate(self._out_rate):
            if ri is not None:
                rate[:, j] = xs[:, ri] * self._scales[ri]
        return state, s_y, s_xl, rate

    def _batch_inputs(self, chainage_m: NDArray, speed_mps: NDArray) -> tuple[NDArray, ...]:
        """(a_nc, Vκ, d(Vκ)/dt, κ, θ_c) over arrays, the arithmetic of TrackInputs.from_track."""
        if self.track is None or not self.config.use_curve_inputs:
            zero = np.zeros_like(chainage_m)
            return zero, zero, zero, zero, zero
        tr = self.track
        kappa = np.asarray(tr.curvature(chainage_m), float)
        cant = np.asarray(tr.cant_rad(chainage_m), float)
        grad = np.asarray(tr.curvature_gradient(chainage_m), float)
        v = speed_mps
        return v * v * kappa - self._gravity * cant, v * kappa, v * v * grad + 0.0 * kappa, \
            kappa, cant

    def _batch_divergence_check(self, nis: NDArray, nis_pseudo: NDArray | None,
                                due: NDArray) -> None:
        """Raise if the run would trip the mean-NIS divergence reset (_check_divergence)."""
        gate = self.config.gating
        if not gate.enabled:
            return
        var = np.array([self._ss_p[FY, FY], self._ss_p[MZ, MZ]])
        if np.any(var > gate.divergence_std_factor**2 * self._p0_force_var):
            raise ValueError("run_steady_state_batch: the CARE force variance trips the "
                             "divergence reset")
        clipped = np.minimum(nis, gate.nis_threshold)
        if nis_pseudo is not None:
            clipped = np.concatenate(
                [np.where(due, np.minimum(nis_pseudo, gate.nis_threshold), np.nan)[:, None],
                 clipped], axis=1)
        seq = clipped.ravel()
        seq = seq[np.isfinite(seq)]
        w = gate.divergence_window_updates
        full = seq[: (seq.size // w) * w].reshape(-1, w)
        if full.size and (full.mean(axis=1) > gate.divergence_nis_ratio).any():
            raise ValueError("run_steady_state_batch: the run trips the divergence reset; "
                             "use the per-sample path")

    # -- state access ----------------------------------------------------------------------
    @property
    def state(self) -> NDArray[np.float64]:
        """x̂ in physical units (STATE_NAMES order; rate states not included)."""
        x = self._kf.x[:, 0] if self._kf is not None else self._x
        return x[:N_STATE] * self._scales[:N_STATE]

    @property
    def covariance(self) -> NDArray[np.float64]:
        """P of the 8 public states in physical units (the CARE P in steady_state mode)."""
        if self._ss_p is not None:
            p = self._ss_p
        else:
            p = self._kf.P if self._kf is not None else self._p
        s = self._scales[:N_STATE]
        return p[:N_STATE, :N_STATE] * np.outer(s, s)

    def gain(self, sensor: str) -> NDArray[np.float64]:
        """Discrete gain the next update of ``sensor`` would use (physical units)."""
        h = self._c_s[sensor]
        if self._ss_p is not None:
            k = self._ss_gain[sensor]
        else:
            p = self._kf.P if self._kf is not None else self._p
            ph = p @ h
            k = ph / (float(h @ ph) + self._rd[sensor])
        return k * self._scales

    def _output(self, sensor: str, nu: NDArray, nis: float, dof: int, inputs: TrackInputs,
                t_s: float, chainage_m: float, response=None) -> CreepForceEstimate:
        if self._ss_p is not None:
            p = self._ss_p
        else:
            p = self._kf.P if self._kf is not None else self._p
        x_all = (self._kf.x[:, 0] if self._kf is not None else self._x) * self._scales
        x = x_all[:N_STATE]
        var = p.diagonal()[:N_STATE] * self._scales_sq
        fc = p[FY:MZ + 1, FY:MZ + 1] * self._force_scale_sq
        xs = x_all.tolist()
        ri_f, ri_m = self._out_rate
        rate = (xs[ri_f] if ri_f is not None else 0.0, xs[ri_m] if ri_m is not None else 0.0)
        reset, self._reset_pending = self._reset_pending, False
        v = inputs.speed_mps
        m = self.model
        if v >= self.config.min_speed_mps:
            s_y = (xs[YD] * (1.0 + m.rolling_radius_m * m.roll_per_m)) / v - xs[PSI]
            s_xl = (m.half_spacing_m * inputs.curvature_per_m
                    - m.conicity * xs[Y] / m.rolling_radius_m - m.half_spacing_m * xs[PSID] / v)
        else:
            s_y = s_xl = math.nan
        cal = self.calibration
        return CreepForceEstimate(
            t_s, chainage_m, sensor, xs[FY], xs[MZ], fc, x, var, s_y, s_xl, nu, float(nis), dof,
            self.covariance_repairs, cal.calibrated, cal.offsets, self.rejected_updates,
            self.nonfinite_readings, self.resets, reset, rate,
            *(response if response is not None else (_NAN4, _NAN4)))

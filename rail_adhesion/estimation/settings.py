"""Estimator configuration: ``config/estimator.yaml``, read by :class:`rail_adhesion.config.Reader`.

Every key is required and documented in the file; :func:`load_estimator_config` loads it,
:func:`estimator_config_from_dict` validates a parsed mapping (also the ROS 2 parameter-file
form), and a bad value raises :class:`rail_adhesion.config.ConfigError` naming the dotted key.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rail_adhesion.config import ConfigError, Reader, default_config_dir, load_yaml
from rail_adhesion.estimation.calibration import CALIBRATABLE_SENSORS, CalibrationConfig
from rail_adhesion.estimation.model import (
    ANC_ERROR_NAME,
    FORCE_MODELS,
    RATE_STATE_NAMES,
    SENSOR_BLOCKS,
    STATE_NAMES,
)
from rail_adhesion.estimation.response_bank import ResponseBankConfig

__all__ = [
    "BACKENDS",
    "MODES",
    "EstimatorConfig",
    "ForceModelConfig",
    "GatingConfig",
    "SensorConfig",
    "estimator_config_from_dict",
    "load_estimator_config",
]

MODES = ("sampled_data", "steady_state")
BACKENDS = ("numpy", "filterpy")
SOURCE = "estimator.yaml"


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
    #: the random-walk state of the track input's a_nc error (estimation.model.ANC_ERROR_NAME)
    cant_deficiency_error: bool = False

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
    "cant_deficiency_error_m2ps5": "cant_deficiency_error",
}
#: optional keys (older files): the cant-deficiency error state and its noise and initial std
_OPTIONAL_PROCESS_KEYS = {"cant_deficiency_error_m2ps5"}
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
_OPTIONAL_FORCE_MODEL_KEYS = {"cant_deficiency_error"}
_GATING_KEYS = {"enabled", "nis_threshold", "max_consecutive_rejections",
                "divergence_window_updates", "divergence_nis_ratio", "divergence_std_factor"}
_CALIBRATION_KEYS = {"enabled", "margin_m", "min_length_m", "memory_length_m", "max_gap_s",
                     "sensors"}
_SENSOR_KEYS = {"enabled", "white_std", "rate_hz", "noise_intensity"}


def estimator_config_from_dict(d: Any, source: str = SOURCE) -> EstimatorConfig:
    """Validate a parsed estimator.yaml. Accepts the ROS 2 parameter-file form
    ``{estimator: {ros__parameters: {...}}}`` or the bare inner mapping.

    Raises :class:`rail_adhesion.config.ConfigError` naming the offending key.
    """
    ck = Reader(source)
    prefix = ""
    if isinstance(d, Mapping) and set(d) == {"estimator"}:
        inner = ck.mapping(d["estimator"], "estimator", {"ros__parameters"}, set())
        d, prefix = inner["ros__parameters"], "estimator.ros__parameters."
    top = ck.mapping(d, prefix.rstrip("."), _TOP_KEYS, set())

    def key(k: str) -> str:
        return prefix + k

    process = _process_noise(ck, top, key)
    force_model = _force_model(ck, top, key, process)
    gating = _gating(ck, top, key)
    ist = ck.mapping(top["initial_std"], key("initial_std"),
                     set(STATE_NAMES) | set(RATE_STATE_NAMES), {ANC_ERROR_NAME})
    initial = {k: ck.number(v, key(f"initial_std.{k}"), gt=0.0) for k, v in ist.items()}
    if force_model.cant_deficiency_error:
        for name, value in ((f"initial_std.{ANC_ERROR_NAME}", initial.get(ANC_ERROR_NAME)),
                            ("process_noise.cant_deficiency_error_m2ps5",
                             process["cant_deficiency_error"] or None)):
            if value is None:
                raise ck.fail(key(name), "must be given (> 0) with "
                                         "force_model.cant_deficiency_error: true")
    sensors = _sensors(ck, top, key)
    calibration = _calibration(ck, top, key)
    response_bank = _response_bank(ck, top, key)
    return EstimatorConfig(
        mode=ck.string(top["mode"], key("mode"), MODES),
        backend=ck.string(top["backend"], key("backend"), BACKENDS),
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


def _process_noise(ck: Reader, top: dict, key) -> dict[str, float]:
    """The ``process_noise`` block."""
    pn = ck.mapping(top["process_noise"], key("process_noise"),
                    set(_PROCESS_KEYS) - _OPTIONAL_PROCESS_KEYS, _OPTIONAL_PROCESS_KEYS)
    process = dict.fromkeys((_PROCESS_KEYS[k] for k in _OPTIONAL_PROCESS_KEYS), 0.0)
    process.update({
        _PROCESS_KEYS[k]: ck.number(v, key(f"process_noise.{k}"), ge=0.0) for k, v in pn.items()
    })
    if process["lateral_force"] <= 0 or process["yaw_moment"] <= 0:
        bad = "lateral_force_n2ps" if process["lateral_force"] <= 0 else "yaw_moment_n2m2ps"
        raise ck.fail(key(f"process_noise.{bad}"), "must be > 0 (random-walk force states)")
    return process


def _force_model(ck: Reader, top: dict, key, process: dict) -> ForceModelConfig:
    """The ``force_model`` block."""
    fm = ck.mapping(top["force_model"], key("force_model"), _FORCE_MODEL_KEYS,
                    _OPTIONAL_FORCE_MODEL_KEYS)
    force_model = ForceModelConfig(
        lateral_force=ck.string(fm["lateral_force"], key("force_model.lateral_force"),
                                FORCE_MODELS),
        yaw_moment=ck.string(fm["yaw_moment"], key("force_model.yaw_moment"), FORCE_MODELS),
        lateral_rate_decay_per_s=ck.number(fm["lateral_rate_decay_per_s"],
                                           key("force_model.lateral_rate_decay_per_s"), ge=0.0),
        yaw_rate_decay_per_s=ck.number(fm["yaw_rate_decay_per_s"],
                                       key("force_model.yaw_rate_decay_per_s"), ge=0.0),
        cant_deficiency_error=ck.boolean(fm.get("cant_deficiency_error", False),
                                         key("force_model.cant_deficiency_error")),
    )
    for kind, qkey in zip(force_model.kinds, ("lateral_force_rate", "yaw_moment_rate"),
                          strict=True):
        if kind == "integrated_random_walk" and process[qkey] <= 0:
            bad = next(k for k, v in _PROCESS_KEYS.items() if v == qkey)
            raise ck.fail(key(f"process_noise.{bad}"),
                          "must be > 0 for an integrated_random_walk force")
    return force_model


def _gating(ck: Reader, top: dict, key) -> GatingConfig:
    """The ``gating`` block."""
    gt = ck.mapping(top["gating"], key("gating"), _GATING_KEYS, set())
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
    return gating


def _sensors(ck: Reader, top: dict, key) -> dict[str, SensorConfig]:
    """The ``sensors`` block."""
    sens = ck.mapping(top["sensors"], key("sensors"), set(SENSOR_BLOCKS), set())
    sensors = {}
    for name in SENSOR_BLOCKS:
        sk = key(f"sensors.{name}")
        s = ck.mapping(sens[name], sk, _SENSOR_KEYS, set())
        sensors[name] = SensorConfig(
            name=name,
            enabled=ck.boolean(s["enabled"], f"{sk}.enabled"),
            white_std=ck.number(s["white_std"], f"{sk}.white_std", gt=0.0),
            rate_hz=ck.number(s["rate_hz"], f"{sk}.rate_hz", gt=0.0),
            noise_intensity=ck.number(s["noise_intensity"], f"{sk}.noise_intensity", ge=0.0),
        )
    if not any(s.enabled for s in sensors.values()):
        raise ck.fail(key("sensors"), "no sensor enabled")
    return sensors


def _calibration(ck: Reader, top: dict, key) -> CalibrationConfig:
    """The ``calibration`` block."""
    cal = ck.mapping(top["calibration"], key("calibration"), _CALIBRATION_KEYS, set())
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
    return calibration


def _response_bank(ck: Reader, top: dict, key) -> ResponseBankConfig:
    """The ``response_bank`` block."""
    rb = ck.mapping(top["response_bank"], key("response_bank"), _RESPONSE_BANK_KEYS, set())

    def rbk(k: str) -> str:
        return key(f"response_bank.{k}")

    response_bank = ResponseBankConfig(
        enabled=ck.boolean(rb["enabled"], rbk("enabled")),
        irregularity_level=ck.string(rb["irregularity_level"], rbk("irregularity_level"),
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
    return response_bank


def load_estimator_config(path: str | Path | None = None) -> EstimatorConfig:
    """Load and validate ``estimator.yaml`` (``None`` → the packaged ``config/estimator.yaml``)."""
    path = Path(path) if path is not None else default_config_dir() / "estimator.yaml"
    return estimator_config_from_dict(load_yaml(path), source=path.name)

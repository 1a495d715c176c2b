"""The detector's parameters (``config/detector.yaml``): :class:`DetectorConfig`, the table of
its fields with their bounds, and the reader that checks a parsed file against it."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rail_adhesion.config import (
    Field,
    Reader,
    boolean,
    default_config_dir,
    integer,
    load_yaml,
    number,
    numbers,
    string,
)
from rail_adhesion.physics.contact import preset_family

__all__ = ["SOURCE", "DetectorConfig", "detector_config_from_dict", "load_detector_config"]

SOURCE = "detector.yaml"


@dataclass(frozen=True)
class DetectorConfig:
    """Detector parameters; every field is documented in ``config/detector.yaml``."""

    window_length_m: float = 30.0
    window_hop_m: float = 5.0
    bin_length_m: float = 1.0
    min_window_coverage: float = 0.8
    min_bins_per_fit: int = 5
    min_speed_mps: float = 1.0
    min_rms_creepage: float = 2.0e-5
    min_fit_r2: float = 0.5
    creepage_noise_correction: bool = True
    min_signal_fraction: float = 0.5
    fit_intercept: bool = False
    longitudinal_min_curvature_per_m: float = 1.0 / 3000.0
    residual_correlation_length_m: float = 3.0
    estimate_correlation_length_m: float = 0.3
    slope_ratio_model_std_lateral: float = 0.05
    slope_ratio_model_std_longitudinal: float = 0.15
    max_model_distance_sigma: float = 6.0
    preset_family: str | None = None
    prior_probabilities: tuple[float, float, float, float] = (0.25, 0.25, 0.25, 0.25)
    normal_min_dry_wet_share: float = 0.8
    saturation_check: bool = True
    saturation_margin: float = 0.1
    saturation_quantile: float = 0.9
    use_response_bank: bool = True
    response_correlation_time_s: float = 0.1
    response_min_coverage: float = 0.8
    response_split_low: bool = True
    response_max_nis_ratio: float = 6.0
    response_flange_nis_ratio: float = 10.0
    flange_window_fraction: float = 0.3
    flange_clearance_fraction: float = 0.9
    flange_evidence_factor: float = 0.3
    tangent_flange_evidence_factor: float = 1.0
    flange_friction_allowance: float = 0.0
    hard_flange_nis_ratio: float = 1.0e9
    hard_flange_evidence_factor: float = 1.0
    flange_tread_min_share: float = 0.0
    flange_tread_evidence_factor: float = 1.0
    hard_flange_tread_limit: bool = False
    fit_pair_weight_without_bank: float = 1.0
    response_min_speed_mps: float = 0.0
    creep_scale_identification: bool = False
    creep_scale_min: float = 0.5
    creep_scale_max: float = 1.2
    creep_scale_min_windows: int = 80
    creep_scale_max_windows: int = 2000
    creep_scale_max_sigma: float = 0.05
    creep_scale_max_rms_creepage: float = 3.0e-4
    bank_baseline_correction: bool = False
    bank_baseline_max: float = 10.0
    bank_baseline_spread: float = 1.0
    open_after_windows: int = 3
    close_after_windows: int = 3
    min_event_length_m: float = 20.0
    worst_condition_min_probability: float = 0.5
    worst_condition_min_windows: int = 3
    very_low_max_utilised_adhesion: float = 0.0
    utilised_adhesion_min_windows: int = 1
    low_max_utilised_adhesion: float = 1.0
    very_low_max_flange_moment_level: float = 0.0
    localise_change_point: bool = True
    localise_fallback_fraction: float = 0.5
    change_point_min_bins: int = 3
    change_point_min_gain: float = 9.0
    braking_evidence: bool = True
    braking_min_demand_n: float = 3000.0
    braking_min_speed_mps: float = 3.0
    braking_min_fraction: float = 0.8
    braking_force_std_n: float = 300.0
    braking_force_model_std: float = 0.1
    braking_creepage_std: float = 2.0e-5
    braking_speed_error_mps: float = 0.004
    braking_wsp_factor: float = 1.0e-3
    braking_wsp_margin: float = 0.2
    braking_max_penalty: float = 30.0
    braking_slide_condition: bool = True
    source: str = field(default=SOURCE, compare=False)

    @property
    def window_bins(self) -> int:
        return round(self.window_length_m / self.bin_length_m)

    @property
    def hop_bins(self) -> int:
        return round(self.window_hop_m / self.bin_length_m)


_POSITIVE = number(gt=0.0)
_FRACTION = number(gt=0.0, le=1.0)       # (0, 1]
_UNIT_INTERVAL = number(ge=0.0, le=1.0)  # [0, 1]

#: Every key of detector.yaml, all required.
_FIELDS: dict[str, Field] = {
    "window_length_m": number(gt=0.0, unit="m"),
    "window_hop_m": number(gt=0.0, unit="m"),
    "bin_length_m": number(gt=0.0, unit="m"),
    "min_window_coverage": _FRACTION,
    "min_bins_per_fit": integer(ge=2),
    "min_speed_mps": number(gt=0.0, unit="m/s"),
    "min_rms_creepage": _POSITIVE,
    "min_fit_r2": _UNIT_INTERVAL,
    "creepage_noise_correction": boolean(),
    "min_signal_fraction": number(ge=0.0, lt=1.0),
    "fit_intercept": boolean(),
    "longitudinal_min_curvature_per_m": number(ge=0.0, unit="1/m"),
    "residual_correlation_length_m": number(gt=0.0, unit="m"),
    "estimate_correlation_length_m": number(gt=0.0, unit="m"),
    "slope_ratio_model_std_lateral": _POSITIVE,
    "slope_ratio_model_std_longitudinal": _POSITIVE,
    "max_model_distance_sigma": _POSITIVE,
    "preset_family": string(nullable=True),
    "prior_probabilities": numbers(length=4, ge=0.0),
    "normal_min_dry_wet_share": number(ge=0.5, le=1.0),
    "saturation_check": boolean(),
    "saturation_margin": number(ge=0.0),
    "saturation_quantile": _UNIT_INTERVAL,
    "use_response_bank": boolean(),
    "response_correlation_time_s": number(gt=0.0, unit="s"),
    "response_min_coverage": _FRACTION,
    "response_split_low": boolean(),
    "response_max_nis_ratio": _POSITIVE,
    "response_flange_nis_ratio": _POSITIVE,
    "flange_window_fraction": _FRACTION,
    "flange_clearance_fraction": _POSITIVE,
    "flange_evidence_factor": _FRACTION,
    "tangent_flange_evidence_factor": _FRACTION,
    "flange_friction_allowance": number(ge=0.0),
    "hard_flange_nis_ratio": _POSITIVE,
    "hard_flange_evidence_factor": _FRACTION,
    "flange_tread_min_share": _UNIT_INTERVAL,
    "flange_tread_evidence_factor": _FRACTION,
    "hard_flange_tread_limit": boolean(),
    "fit_pair_weight_without_bank": _UNIT_INTERVAL,
    "response_min_speed_mps": number(ge=0.0, unit="m/s"),
    "creep_scale_identification": boolean(),
    "creep_scale_min": number(gt=0.0, le=1.0),
    "creep_scale_max": number(ge=1.0),
    "creep_scale_min_windows": integer(ge=1),
    "creep_scale_max_windows": integer(ge=1),
    "creep_scale_max_sigma": _POSITIVE,
    "creep_scale_max_rms_creepage": _POSITIVE,
    "bank_baseline_correction": boolean(),
    "bank_baseline_max": number(ge=0.0),
    "bank_baseline_spread": number(ge=0.0),
    "open_after_windows": integer(ge=1),
    "close_after_windows": integer(ge=1),
    "min_event_length_m": number(ge=0.0, unit="m"),
    "worst_condition_min_probability": _UNIT_INTERVAL,
    "worst_condition_min_windows": integer(ge=1),
    "very_low_max_utilised_adhesion": number(ge=0.0, lt=1.0),
    "utilised_adhesion_min_windows": integer(ge=1),
    "low_max_utilised_adhesion": number(gt=0.0, le=1.0),
    "very_low_max_flange_moment_level": number(ge=0.0, lt=1.0),
    "localise_change_point": boolean(),
    "localise_fallback_fraction": _UNIT_INTERVAL,
    "change_point_min_bins": integer(ge=1),
    "change_point_min_gain": number(ge=0.0),
    "braking_evidence": boolean(),
    "braking_min_demand_n": number(gt=0.0, unit="N"),
    "braking_min_speed_mps": number(gt=0.0, unit="m/s"),
    "braking_min_fraction": _FRACTION,
    "braking_force_std_n": number(gt=0.0, unit="N"),
    "braking_force_model_std": _POSITIVE,
    "braking_creepage_std": _POSITIVE,
    "braking_speed_error_mps": number(gt=0.0, unit="m/s"),
    "braking_wsp_factor": _FRACTION,
    "braking_wsp_margin": number(ge=0.0),
    "braking_max_penalty": _POSITIVE,
    "braking_slide_condition": boolean(),
}


def detector_config_from_dict(d: Any, source: str = SOURCE) -> DetectorConfig:
    """Validate a parsed detector.yaml: the ROS 2 form ``{detector: {ros__parameters: {...}}}``
    or the bare inner mapping. Every key is required; unknown keys and bad values raise
    :class:`~rail_adhesion.config.ConfigError` naming the key."""
    rd = Reader(source)
    key = ""
    if isinstance(d, Mapping) and set(d) == {"detector"}:
        inner = rd.mapping(d["detector"], "detector", {"ros__parameters"}, set())
        d, key = inner["ros__parameters"], "detector.ros__parameters"
    prefix = f"{key}." if key else ""
    values = rd.section(d, key, _FIELDS)
    values["prior_probabilities"] = _normalised_priors(rd, values["prior_probabilities"],
                                                       prefix + "prior_probabilities")
    if values["preset_family"] is not None:
        try:
            preset_family(values["preset_family"])
        except ValueError as exc:
            raise rd.fail(prefix + "preset_family", str(exc)) from None
    cfg = DetectorConfig(**values, source=source)
    _check_consistency(rd, cfg, prefix)
    return cfg


def _normalised_priors(rd: Reader, pri: tuple[float, ...], key: str
                       ) -> tuple[float, float, float, float]:
    """P(DRY), P(WET), P(LOW), P(VERY_LOW) before the evidence, scaled to a unit sum."""
    total = sum(pri)
    if total <= 0:
        raise rd.fail(key, f"must have a positive sum (DRY, WET, LOW, VERY_LOW; got {pri!r})")
    return tuple(p / total for p in pri)  # type: ignore[return-value]


def _check_consistency(rd: Reader, cfg: DetectorConfig, prefix: str) -> None:
    """The checks between fields: windows and hops in whole bins, hop within the window, the
    flange NIS limit above the usability one, enough bins per window for a fit."""
    for k, length in (("window_length_m", cfg.window_length_m),
                      ("window_hop_m", cfg.window_hop_m)):
        n = length / cfg.bin_length_m
        if abs(n - round(n)) > 1e-9 * max(1.0, n) or round(n) < 1:
            raise rd.fail(prefix + k, f"must be a whole multiple of bin_length_m "
                          f"({cfg.bin_length_m:g} m; got {length:g} m)")
    if cfg.window_hop_m > cfg.window_length_m:
        raise rd.fail(prefix + "window_hop_m",
                      f"must be <= window_length_m (got {cfg.window_hop_m:g} m)")
    if cfg.response_flange_nis_ratio < cfg.response_max_nis_ratio:
        raise rd.fail(prefix + "response_flange_nis_ratio",
                      f"must be >= response_max_nis_ratio ({cfg.response_max_nis_ratio:g})")
    if cfg.hard_flange_nis_ratio < cfg.response_flange_nis_ratio:
        raise rd.fail(prefix + "hard_flange_nis_ratio",
                      f"must be >= response_flange_nis_ratio ({cfg.response_flange_nis_ratio:g})")
    if cfg.creep_scale_max_windows < cfg.creep_scale_min_windows:
        raise rd.fail(prefix + "creep_scale_max_windows",
                      f"must be >= creep_scale_min_windows ({cfg.creep_scale_min_windows})")
    if cfg.window_bins < cfg.min_bins_per_fit:
        raise rd.fail(prefix + "min_bins_per_fit",
                      f"exceeds the bins per window ({cfg.window_bins})")


def load_detector_config(path: str | Path | None = None) -> DetectorConfig:
    """Load and validate ``detector.yaml`` (``None`` → the packaged ``config/detector.yaml``)."""
    path = Path(path) if path is not None else default_config_dir() / "detector.yaml"
    return detector_config_from_dict(load_yaml(path), source=path.name)

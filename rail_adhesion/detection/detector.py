"""Low-adhesion detector: creep-force estimates → adhesion class per distance window → events.

Domain.md §8 (slope-ratio rule, Dry/Wet only through saturation, excitation and irregularity
caveats, detector design) and §9.2 (event metrics). Pure core, no ROS; the outputs
:class:`AdhesionState` and :class:`AdhesionEvent` carry the fields of
``msg_defs/msg/AdhesionState.msg`` / ``AdhesionEvent.msg`` (the ROS header as ``stamp_s`` and
``frame_id``).

Pipeline
--------
1. **Bins.** Samples (t, x, F̂_y, M̂_z, ŝ_y, ŝ_xL, covariance, flange hint) are averaged in
   fixed chainage bins of ``bin_length_m``: a quasi-static low-pass that also decimates; bin
   means cut the errors-in-variables attenuation of the fits (§8.4) by the averaging factor.
2. **Windows** of ``window_length_m`` every ``window_hop_m`` on a chainage grid anchored at 0.
3. **Slope fits** (§8.2): F̂_y ≈ −2 k_y ŝ_y and M̂_z ≈ 2a k_x ŝ_xL, least squares through the
   origin (or with an intercept, ``fit_intercept``), r̂_y = k̂_y/f22, r̂_x = k̂_x/f11 with the
   nominal Kalker coefficients of the vehicle's patch at the static wheel load W/2.
   A channel is used only when its RMS creepage reaches ``min_rms_creepage`` (excitation gate,
   §8.4), it has ``min_bins_per_fit`` bins, and the origin-fit R² = (ΣFŝ)²/(ΣF² Σŝ²) — the
   ratio of the forward to the reverse regression slope, the errors-in-variables bracket —
   reaches ``min_fit_r2``, and the slope opposes the creepage (r̂ > 0). The longitudinal
   channel is used only in curves (``longitudinal_min_curvature_per_m``): elsewhere its
   excitation is irregularity-driven, and the unmeasured −λ y_t/r0 term of ŝ_xL biases k̂_x
   toward LOW (§8.4).
4. **Class likelihoods from the presets.** For every configured preset the same regression is
   applied to the forces the Polach law (``contact.polach_force``, left and right wheel at
   Q = W/2, the window speed) predicts at the observed creepages: the expected secant slope
   ratio r^c of that window's operating creepage (§8.2 table, combined creep and c_jj
   included). r̂ ~ N(r^c, σ²), σ² = SE² + σ_model², SE from the fit residuals (effective sample
   count ``residual_correlation_length_m``) and the estimate covariance. Optional factors: the
   saturation check P(|F̂_wheel| ≤ μ0 Q (1 + margin)) per preset (§8.3, §8.5) and flange
   evidence. Posterior ∝ prior × likelihood. No threshold is typed in: changing the presets
   moves every decision boundary.
5. **Dry vs Wet** (§8.3): with the paper's Table 2 they share the initial slope, so at small
   creepage r^dry ≈ r^wet and their likelihoods are ≈ equal: the probability mass of "normal"
   splits ≈ evenly, the reported class is the larger one, and ``confidence`` (= its
   probability) is ≈ 0.5, which says the split is undetermined. They separate only when the
   operating creepage reaches saturation (|ŝ| ≳ 1e-3), where the predicted secant ratios differ.
6. **Flange contact** (§4.2, §4.4, §7.2, §8.5): the estimator's F̂_y then includes the flange
   force. A window is flagged when (a) the caller's ``flange_hint`` is true for ≥
   ``flange_window_fraction`` of its bins, (b) the quasi-static lateral displacement implied by
   ŝ_xL, y = r0 (aκ − ŝ_xL)/λ (§3.2 with ψ̇ ≈ 0), reaches ``flange_clearance_fraction`` of the
   flange clearance, or (c) the longitudinal channel alone favours a preset whose creep-only
   cant-deficiency limit (§4.4: m_t|a_nc| ≤ 4a max_s[F²/s]/(k_ψ+K_gψ) and < 2F_max, both from
   the preset's Polach curve) is below the window's |a_nc| while the lateral channel alone
   favours a preset that can curve creep-only: the lateral force is then the flange, not the
   creep slope. Flagged windows drop the lateral fit (§8.5); the longitudinal fit (M̂_z, no
   flange moment in the §4.2 model) remains. Flange contact is itself evidence: presets that
   could curve creep-only at this |a_nc| get the factor ``flange_evidence_factor`` (< 1); if
   |a_nc| exceeds even the Dry/Wet limits the flange says nothing about adhesion (excessive
   cant deficiency) and no factor applies.
7. **Events**: ``open_after_windows`` consecutive LOW/VERY_LOW windows open an event (if its
   extent ≥ ``min_event_length_m``), each further low window updates it, and
   ``close_after_windows`` consecutive windows that are not low close it (hysteresis). Start and
   end are localised by a two-slope change point over the bins of the first/last low window
   (§9.2 localisation), falling back to the window midpoint when the change is not
   significant.

Sign conventions (§1, §8.2): forces of the rails on the wheelset, ŝ_xR = −ŝ_xL (conical),
F_y = F_yL + F_yR, M_z = a (F_xR − F_xL).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.physics.contact import (
    CONDITION_CODES,
    CONDITIONS,
    UNKNOWN_CODE,
    AdhesionPreset,
    polach_force,
    preset_family,
    stacked_presets,
)

__all__ = [
    "EVENT_CLOSED",
    "EVENT_OPEN",
    "EVENT_UPDATE",
    "AdhesionEvent",
    "AdhesionState",
    "Detector",
    "DetectorConfig",
    "creep_only_cant_deficiency_limit_mps2",
    "detect_batch",
    "detector_config_from_dict",
    "load_detector_config",
    "predicted_slope_ratios",
]

EVENT_OPEN, EVENT_UPDATE, EVENT_CLOSED = 0, 1, 2
_LOW_CODES = (CONDITION_CODES["low"], CONDITION_CODES["very_low"])
SOURCE = "detector.yaml"


# ---------------------------------------------------------------------------------------------
# Outputs (fields of AdhesionState.msg / AdhesionEvent.msg)


WINDOW_HISTORY = 2000  # window states kept for diagnostics (10 km at the default 5 m hop)


@dataclass(frozen=True)
class AdhesionState:
    """Adhesion inferred over one distance window (``AdhesionState.msg``).

    ``stamp_s`` = time of the last sample of the window (header.stamp), ``frame_id`` "track".
    ``probabilities`` = P(DRY), P(WET), P(LOW), P(VERY_LOW), all 0 when UNKNOWN.
    ``excitation`` = mean squared creepage of the channels considered [-].
    """

    stamp_s: float
    frame_id: str
    chainage_m: float
    window_start_m: float
    condition: int
    probabilities: tuple[float, float, float, float]
    excitation_ok: bool
    excitation: float
    slope_ratio_lateral: float
    slope_ratio_longitudinal: float
    confidence: float
    flange_contact: bool


@dataclass(frozen=True)
class AdhesionEvent:
    """A low-adhesion event (``AdhesionEvent.msg``); ``frame_id`` "map"."""

    stamp_s: float
    frame_id: str
    event_id: int
    status: int
    condition: int
    start_chainage_m: float
    end_chainage_m: float
    latitude_deg: float
    longitude_deg: float
    end_latitude_deg: float
    end_longitude_deg: float
    confidence: float
    min_slope_ratio: float


# ---------------------------------------------------------------------------------------------
# Configuration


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
    open_after_windows: int = 3
    close_after_windows: int = 3
    min_event_length_m: float = 20.0
    worst_condition_min_probability: float = 0.5
    worst_condition_min_windows: int = 3
    localise_change_point: bool = True
    change_point_min_bins: int = 3
    change_point_min_gain: float = 9.0
    source: str = field(default=SOURCE, compare=False)

    @property
    def window_bins(self) -> int:
        return round(self.window_length_m / self.bin_length_m)

    @property
    def hop_bins(self) -> int:
        return round(self.window_hop_m / self.bin_length_m)


_NUMBER_RULES: dict[str, dict[str, float]] = {
    "window_length_m": {"gt": 0.0},
    "window_hop_m": {"gt": 0.0},
    "bin_length_m": {"gt": 0.0},
    "min_window_coverage": {"gt": 0.0, "le": 1.0},
    "min_speed_mps": {"gt": 0.0},
    "min_rms_creepage": {"gt": 0.0},
    "min_fit_r2": {"ge": 0.0, "le": 1.0},
    "min_signal_fraction": {"ge": 0.0, "lt": 1.0},
    "longitudinal_min_curvature_per_m": {"ge": 0.0},
    "residual_correlation_length_m": {"gt": 0.0},
    "estimate_correlation_length_m": {"gt": 0.0},
    "slope_ratio_model_std_lateral": {"gt": 0.0},
    "slope_ratio_model_std_longitudinal": {"gt": 0.0},
    "max_model_distance_sigma": {"gt": 0.0},
    "saturation_margin": {"ge": 0.0},
    "saturation_quantile": {"ge": 0.0, "le": 1.0},
    "response_correlation_time_s": {"gt": 0.0},
    "response_min_coverage": {"gt": 0.0, "le": 1.0},
    "response_max_nis_ratio": {"gt": 0.0},
    "response_flange_nis_ratio": {"gt": 0.0},
    "flange_window_fraction": {"gt": 0.0, "le": 1.0},
    "flange_clearance_fraction": {"gt": 0.0},
    "flange_evidence_factor": {"gt": 0.0, "le": 1.0},
    "min_event_length_m": {"ge": 0.0},
    "worst_condition_min_probability": {"ge": 0.0, "le": 1.0},
    "change_point_min_gain": {"ge": 0.0},
}
_INT_RULES = {"min_bins_per_fit": 2, "open_after_windows": 1, "close_after_windows": 1,
              "worst_condition_min_windows": 1,
              "change_point_min_bins": 1}
_BOOL_KEYS = {"fit_intercept", "saturation_check", "use_response_bank", "response_split_low",
              "localise_change_point", "creepage_noise_correction"}
_ALL_KEYS = set(_NUMBER_RULES) | set(_INT_RULES) | _BOOL_KEYS | {"preset_family",
                                                                   "prior_probabilities"}


def detector_config_from_dict(d: Any, source: str = SOURCE) -> DetectorConfig:
    """Validate a parsed detector.yaml: the ROS 2 form ``{detector: {ros__parameters: {...}}}``
    or the bare inner mapping. Every key is required; unknown keys and bad values raise
    :class:`~rail_adhesion.config.ConfigError` naming the key."""
    prefix = ""
    if isinstance(d, Mapping) and set(d) == {"detector"}:
        inner = d["detector"]
        if not isinstance(inner, Mapping) or set(inner) != {"ros__parameters"}:
            raise ConfigError(source, "detector", "must contain exactly ros__parameters")
        d, prefix = inner["ros__parameters"], "detector.ros__parameters."
    if not isinstance(d, Mapping):
        raise ConfigError(source, prefix.rstrip(".") or "<top level>", "must be a mapping")
    for k in d:
        if k not in _ALL_KEYS:
            raise ConfigError(source, f"{prefix}{k}",
                              f"unknown key (allowed: {', '.join(sorted(_ALL_KEYS))})")
    for k in sorted(_ALL_KEYS):
        if k not in d:
            raise ConfigError(source, f"{prefix}{k}", "missing required key")
    out: dict[str, Any] = {}
    for k, rule in _NUMBER_RULES.items():
        v = d[k]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise ConfigError(source, prefix + k, f"must be a finite number (got {v!r})")
        for op, lim in rule.items():
            ok = {"gt": v > lim, "ge": v >= lim, "le": v <= lim, "lt": v < lim}[op]
            if not ok:
                sym = {"gt": ">", "ge": ">=", "le": "<=", "lt": "<"}[op]
                raise ConfigError(source, prefix + k, f"must be {sym} {lim:g} (got {v:g})")
        out[k] = float(v)
    for k, lo in _INT_RULES.items():
        v = d[k]
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ConfigError(source, prefix + k, f"must be an integer >= {lo} (got {v!r})")
        out[k] = int(v)
    for k in _BOOL_KEYS:
        if not isinstance(d[k], bool):
            raise ConfigError(source, prefix + k, f"must be true or false (got {d[k]!r})")
        out[k] = d[k]
    fam = d["preset_family"]
    if fam is not None:
        if not isinstance(fam, str):
            raise ConfigError(source, prefix + "preset_family", f"must be a string or null "
                              f"(got {fam!r})")
        try:
            preset_family(fam)
        except ValueError as exc:
            raise ConfigError(source, prefix + "preset_family", str(exc)) from None
    out["preset_family"] = fam
    pri = d["prior_probabilities"]
    if (not isinstance(pri, Sequence) or isinstance(pri, str) or len(pri) != 4
            or any(isinstance(p, bool) or not isinstance(p, int | float) or not p >= 0
                   or not math.isfinite(p) for p in pri) or sum(pri) <= 0):
        raise ConfigError(source, prefix + "prior_probabilities",
                          f"must be 4 non-negative numbers (DRY, WET, LOW, VERY_LOW) with a "
                          f"positive sum (got {pri!r})")
    total = float(sum(pri))
    out["prior_probabilities"] = tuple(float(p) / total for p in pri)
    cfg = DetectorConfig(**out, source=source)
    for k, length in (("window_length_m", cfg.window_length_m),
                      ("window_hop_m", cfg.window_hop_m)):
        n = length / cfg.bin_length_m
        if abs(n - round(n)) > 1e-9 * max(1.0, n) or round(n) < 1:
            raise ConfigError(source, prefix + k, f"must be a whole multiple of bin_length_m "
                              f"({cfg.bin_length_m:g} m; got {length:g} m)")
    if cfg.window_hop_m > cfg.window_length_m:
        raise ConfigError(source, prefix + "window_hop_m",
                          f"must be <= window_length_m (got {cfg.window_hop_m:g} m)")
    if cfg.response_flange_nis_ratio < cfg.response_max_nis_ratio:
        raise ConfigError(source, prefix + "response_flange_nis_ratio",
                          f"must be >= response_max_nis_ratio ({cfg.response_max_nis_ratio:g})")
    if cfg.window_bins < cfg.min_bins_per_fit:
        raise ConfigError(source, prefix + "min_bins_per_fit",
                          f"exceeds the bins per window ({cfg.window_bins})")
    return cfg


def load_detector_config(path: str | Path | None = None) -> DetectorConfig:
    """Load and validate ``detector.yaml`` (``None`` → the packaged ``config/detector.yaml``)."""
    path = Path(path) if path is not None else default_config_dir() / "detector.yaml"
    return detector_config_from_dict(load_yaml(path), source=path.name)


# ---------------------------------------------------------------------------------------------
# Preset-derived quantities


def _wheelset_forces(creepage_y, creepage_x_left, load_n, speed_mps, presets, patch):
    """Total F_y = F_yL + F_yR and M_z = a-free couple (F_xR − F_xL) from the Polach law.

    Left wheel at (ŝ_xL, ŝ_y), right at (−ŝ_xL, ŝ_y) (conical, §8.2). ``presets``: one
    :class:`~rail_adhesion.physics.contact.AdhesionPreset` (rows of (n,) results) or
    :class:`~rail_adhesion.physics.contact.StackedPresets` (one row per preset, (k, n)); both wheels
    and all presets in one evaluation, element by element the arithmetic of one at a time.
    Returns (F_y, F_xR − F_xL).
    """
    sx = np.asarray(creepage_x_left, float)
    sy = np.broadcast_to(np.asarray(creepage_y, float), sx.shape)
    fx, fy = polach_force(np.concatenate([sx, -sx]), np.concatenate([sy, sy]), load_n,
                          speed_mps, presets, patch)
    m = sx.shape[0]
    return fy[..., :m] + fy[..., m:], fx[..., m:] - fx[..., :m]


def _fit(force, creep, intercept: bool):
    """Slope b of force ≈ b·creep (+ c): (b, residuals, Σŝ² about the fit centre, R²)."""
    if intercept:
        fm, sm = force.mean(), creep.mean()
        f, s = force - fm, creep - sm
    else:
        f, s = force, creep
    sxx = float(s @ s)
    sff = float(f @ f)
    if sxx <= 0.0:
        return math.nan, force * math.nan, 0.0, 0.0
    b = float(f @ s) / sxx
    r2 = float(f @ s) ** 2 / (sff * sxx) if sff > 0 else 0.0
    return b, f - b * s, sxx, r2


def predicted_slope_ratios(creepage_y: ArrayLike, creepage_x_left: ArrayLike, vehicle,
                           speed_mps: float, presets: Mapping[str, AdhesionPreset],
                           intercept: bool = False) -> dict[str, tuple[float, float]]:
    """Expected fitted slope ratios (r_y, r_x) per preset at the given creepage trajectory.

    The §8.2 fit applied to the Polach forces of each preset at the observed creepages:
    r_y = −Σ F_y ŝ_y/(2 f22 Σ ŝ_y²), r_x = Σ a(F_xR − F_xL) ŝ_xL/(2 a f11 Σ ŝ_xL²). For a single
    creepage value this is the secant ratio F(s)/(f s) of §8.2's table; at small creepage it
    tends to (k_A + k_S)/2 (§2.3). Loads Q = W/2, patch = the vehicle's nominal patch.
    """
    sy = np.atleast_1d(np.asarray(creepage_y, float))
    sx = np.atleast_1d(np.asarray(creepage_x_left, float))
    q = vehicle.wheel_load_n
    patch = vehicle.patch
    fy, couple = _wheelset_forces(sy, sx, q, speed_mps, stacked_presets(presets), patch)
    out = {}
    for i, name in enumerate(presets):
        by = _fit(np.ascontiguousarray(fy[i]), sy, intercept)[0]
        bx = _fit(np.ascontiguousarray(couple[i]), sx, intercept)[0]
        out[name] = (-by / (2.0 * patch.f22_n), bx / (2.0 * patch.f11_n))
    return out


def creep_only_cant_deficiency_limit_mps2(vehicle, preset: AdhesionPreset,
                                          speed_mps: float) -> float:
    """Largest |a_nc| with a creep-only steady curving state, domain.md §4.4.

    min( 4a max_s[F(s)²/s] / ((k_ψ + K_gψ) m_t),  2 F_max / m_t ) with F(s) the one-wheel Polach
    curve at Q = W/2, pure longitudinal creepage (c_jj = c11), the given speed. K ≤ 0 drops the
    first bound. Above the limit the wheelset runs to the flange (§4.2).
    """
    s = np.logspace(-7, 0, 1400)
    fx, _ = polach_force(s, 0.0, vehicle.wheel_load_n, speed_mps, preset, vehicle.patch)
    f = np.abs(fx)
    m_t = vehicle.total_mass_kg
    k = vehicle.yaw_stiffness_nmprad + vehicle.yaw_gravitational_stiffness_nmprad
    lim2 = 2.0 * float(f.max()) / m_t
    if k <= 0:
        return lim2
    lim1 = 4.0 * vehicle.half_contact_spacing_m * float(np.max(f * f / s)) / (k * m_t)
    return min(lim1, lim2)


# ---------------------------------------------------------------------------------------------
# Bins

_FIELDS = ("n", "t_first", "t_last", "x_first", "x_last", "f_y", "m_z", "s_y", "s_x",
           "var_f", "var_m", "n_var", "n_hint", "n_hint_true", "n_bank",
           "ll_0", "ll_1", "ll_2", "ll_3", "nis_0", "nis_1", "nis_2", "nis_3")
_LL = ("ll_0", "ll_1", "ll_2", "ll_3")
_NIS = ("nis_0", "nis_1", "nis_2", "nis_3")
BANK_DOF = 5  # the response bank's blocks z1-z5


@dataclass
class _Bin:
    """Sums over the samples of one chainage bin (sequential sums: stream = batch)."""

    index: int
    n: int = 0
    t_first: float = math.nan
    t_last: float = math.nan
    x_first: float = math.nan
    x_last: float = math.nan
    f_y: float = 0.0
    m_z: float = 0.0
    s_y: float = 0.0
    s_x: float = 0.0
    var_f: float = 0.0
    var_m: float = 0.0
    n_var: int = 0
    n_hint: int = 0
    n_hint_true: int = 0
    n_bank: int = 0
    ll_0: float = 0.0
    ll_1: float = 0.0
    ll_2: float = 0.0
    ll_3: float = 0.0
    nis_0: float = 0.0
    nis_1: float = 0.0
    nis_2: float = 0.0
    nis_3: float = 0.0


# ---------------------------------------------------------------------------------------------
# Window evaluation


@dataclass
class _WindowResult:
    state: AdhesionState
    start_bin: int
    end_bin: int
    low: bool
    min_ratio: float


class Detector:
    """Streaming low-adhesion detector (module docstring).

    ``update(...)`` takes one creep-force estimate and returns the outputs that became due
    (:class:`AdhesionState` per completed window, then :class:`AdhesionEvent` messages);
    ``finish()`` completes the last window and closes an open event. Chainage must not
    decrease (a decreasing sample is ignored and counted in ``rejected_samples``).

    ``track`` supplies κ(x) and a_nc(x) (``curvature``, ``cant_deficiency_mps2``) and
    ``latlon``; ``presets`` (name → :class:`~rail_adhesion.physics.contact.AdhesionPreset` for
    dry, wet, low, very_low) overrides the configured family — the class models follow them.
    """

    def __init__(self, vehicle, track, config: DetectorConfig | None = None,
                 presets: Mapping[str, AdhesionPreset] | None = None) -> None:
        self.vehicle = vehicle
        self.track = track
        self.config = cfg = config if config is not None else load_detector_config()
        fam = cfg.preset_family or vehicle.preset_family
        family = dict(presets) if presets is not None else preset_family(fam)
        missing = [c for c in CONDITIONS if c not in family]
        # A family without Low/Very Low presets (polach2005) is completed from the paper's.
        self.presets: dict[str, AdhesionPreset] = dict(family)
        if missing:
            paper = preset_family("paper")
            for c in missing:
                self.presets[c] = paper[c]
        self.presets = {c: self.presets[c] for c in CONDITIONS}
        self._prior = np.array(cfg.prior_probabilities, float)
        self._limit_cache: dict[float, np.ndarray] = {}
        self.rejected_samples = 0
        self._bins: dict[int, _Bin] = {}
        # batch path: every bin as columns (_FIELDS + "index"); the stream's view of them is
        # the bins finalised so far (up to position _col_final) and not yet dropped
        self._columns: dict[str, np.ndarray] | None = None
        self._col_final = -1
        self._kept_from = -math.inf
        self._cur: _Bin | None = None
        self._first_bin: int | None = None
        self._next_end: int | None = None
        self._keep_bins = 2 * cfg.window_bins + (cfg.open_after_windows
                                                 + cfg.close_after_windows + 4) * cfg.hop_bins
        # event machine
        self._next_id = 1
        self._open: dict[str, Any] | None = None
        self._run: list[_WindowResult] = []     # consecutive low windows (before opening)
        self._not_low = 0
        self._last_x = -math.inf
        # the latest window states (diagnostics); bounded so an endless run keeps flat memory
        self.windows: deque[AdhesionState] = deque(maxlen=WINDOW_HISTORY)

    # -- streaming input ---------------------------------------------------------------------
    def update(self, t_s: float, chainage_m: float, lateral_force_n: float,
               yaw_moment_nm: float, creepage_y: float, creepage_x_left: float,
               covariance: ArrayLike | None = None,
               flange_hint: bool | None = None,
               response_log_likelihood: Sequence[float] | None = None,
               response_nis: Sequence[float] | None = None,
               ) -> list[AdhesionState | AdhesionEvent]:
        """Add one estimate. ``covariance`` = 2×2 covariance of (F̂_y, M̂_z) or None;
        ``flange_hint`` = caller's flange-contact indication for this sample, or None;
        ``response_log_likelihood``, ``response_nis`` = the estimator's response-bank outputs
        per condition (:mod:`rail_adhesion.estimation.response_bank`), or None / NaN when it gave
        none."""
        x = float(chainage_m)
        if not x >= self._last_x:
            self.rejected_samples += 1
            return []
        self._last_x = x
        b = math.floor(x / self.config.bin_length_m)
        out: list[AdhesionState | AdhesionEvent] = []
        if self._cur is None or b != self._cur.index:
            if self._cur is not None:
                self._finalise_bin(self._cur)
                out += self._complete_windows(upto_bin=b)
            self._cur = _Bin(b)
            if self._first_bin is None:
                self._first_bin = b
                self._init_grid(b)
        if covariance is None:
            var_f = var_m = math.nan
        else:
            c = np.asarray(covariance, float)
            var_f, var_m = float(c[0, 0]), float(c[1, 1])
        _add_sample(self._cur, float(t_s), x, float(lateral_force_n), float(yaw_moment_nm),
                    float(creepage_y), float(creepage_x_left), var_f, var_m, flange_hint,
                    response_log_likelihood, response_nis)
        return out

    def finish(self) -> list[AdhesionState | AdhesionEvent]:
        """End of run: complete the window ending at the last bin, close any open event."""
        out: list[AdhesionState | AdhesionEvent] = []
        if self._cur is not None:
            self._finalise_bin(self._cur)
            out += self._complete_windows(upto_bin=self._cur.index + 1)
            self._cur = None
        if self._open is not None:
            out.append(self._close_event())
        self._run = []
        return out

    # -- bins / windows ----------------------------------------------------------------------
    def _init_grid(self, first_bin: int) -> None:
        cfg = self.config
        h, w = cfg.hop_bins, cfg.window_bins
        self._next_end = -((-(first_bin + w)) // h) * h  # first grid end with a full window

    def _finalise_bin(self, b: _Bin) -> None:
        self._bins[b.index] = b

    def _add_bin_columns(self, columns: dict[str, np.ndarray]
                         ) -> list[AdhesionState | AdhesionEvent]:
        """Batch path: every bin at once (columns of :data:`_FIELDS` and ``index``, bins in
        increasing order, none empty), fed through the same window/event machine as the
        stream: bin i becomes final, then the windows due before bin i + 1 are completed."""
        out: list[AdhesionState | AdhesionEvent] = []
        self._columns = columns
        index = columns["index"].tolist()
        for i, k in enumerate(index):
            if self._first_bin is None:
                self._first_bin = k
                self._init_grid(k)
            self._col_final = i
            if i + 1 < len(index) and self._next_end <= index[i + 1]:
                out += self._complete_windows(upto_bin=index[i + 1])
            elif i + 1 < len(index):
                self._kept_from = max(self._kept_from, index[i + 1] - self._keep_bins)
        if index:
            out += self._complete_windows(upto_bin=index[-1] + 1)
        if self._open is not None:
            out.append(self._close_event())
        return out

    def _complete_windows(self, upto_bin: int) -> list[AdhesionState | AdhesionEvent]:
        """Evaluate every window whose end bin ≤ ``upto_bin`` (all its bins are final)."""
        cfg = self.config
        out: list[AdhesionState | AdhesionEvent] = []
        while self._next_end is not None and self._next_end <= upto_bin:
            end = self._next_end
            res = self._evaluate(end - cfg.window_bins, end)
            self.windows.append(res.state)
            out.append(res.state)
            out += self._events(res)
            self._next_end = end + cfg.hop_bins
        lo = upto_bin - self._keep_bins
        self._kept_from = max(self._kept_from, lo)
        if self._columns is None:
            for k in [k for k in self._bins if k < lo]:
                del self._bins[k]
        return out

    def _limits(self, speed_mps: float) -> np.ndarray:
        key = round(speed_mps, 1)
        if key not in self._limit_cache:
            self._limit_cache[key] = np.array([
                creep_only_cant_deficiency_limit_mps2(self.vehicle, self.presets[c], key)
                for c in CONDITIONS])
        return self._limit_cache[key]

    def _bin_arrays(self, start: int, end: int) -> dict[str, np.ndarray]:
        """The non-empty final bins start..end-1 still kept, as arrays (sums → means)."""
        if self._columns is not None:
            cols = self._columns
            index = cols["index"][:self._col_final + 1]
            lo = int(np.searchsorted(index, max(start, self._kept_from), side="left"))
            hi = int(np.searchsorted(index, end, side="left"))
            arr = {f: cols[f][lo:hi] for f in _FIELDS}
            arr["index"] = index[lo:hi]
        else:
            bins = [self._bins[k] for k in range(start, end) if k in self._bins
                    and self._bins[k].n > 0]
            arr = {f: np.array([getattr(b, f) for b in bins], float) for f in _FIELDS}
            arr["index"] = np.array([b.index for b in bins], int)
        n = np.maximum(arr["n"], 1.0)
        for f in ("f_y", "m_z", "s_y", "s_x"):
            arr[f] = arr[f] / n
        nv = np.maximum(arr["n_var"], 1.0)
        arr["var_f"] = np.where(arr["n_var"] > 0, arr["var_f"] / nv, np.nan)
        arr["var_m"] = np.where(arr["n_var"] > 0, arr["var_m"] / nv, np.nan)
        arr["hint"] = np.where(arr["n_hint"] > 0,
                               arr["n_hint_true"] / np.maximum(arr["n_hint"], 1.0), 0.0) >= 0.5
        return arr

    def _evaluate(self, start: int, end: int) -> _WindowResult:
        cfg, veh = self.config, self.vehicle
        bl = cfg.bin_length_m
        x0, x1 = start * bl, end * bl
        a = veh.half_contact_spacing_m
        patch = veh.patch
        arr = self._bin_arrays(start, end)
        nb = arr["n"].size
        stamp = float(np.max(arr["t_last"])) if nb else math.nan

        def unknown(exc=0.0, ry=math.nan, rx=math.nan, flange=False) -> _WindowResult:
            st = AdhesionState(stamp, "track", x1, x0, UNKNOWN_CODE, (0.0, 0.0, 0.0, 0.0),
                               False, float(exc), float(ry), float(rx), 0.0, bool(flange))
            return _WindowResult(st, start, end, False, math.nan)

        finite = (np.isfinite(arr["s_y"]) & np.isfinite(arr["s_x"]) & np.isfinite(arr["f_y"])
                  & np.isfinite(arr["m_z"])) if nb else np.zeros(0, bool)
        if nb == 0 or finite.sum() < cfg.min_window_coverage * (end - start):
            return unknown()
        arr = {k: v[finite] for k, v in arr.items()}
        dt = float(arr["t_last"].max() - arr["t_first"].min())
        dx = float(arr["x_last"].max() - arr["x_first"].min())
        speed = dx / dt if dt > 0 else math.nan
        if not speed >= cfg.min_speed_mps:
            return unknown()
        centres = (arr["index"] + 0.5) * bl
        kappa = np.asarray(self.track.curvature(centres), float)
        a_nc = _mean(np.asarray(self.track.cant_deficiency_mps2(centres, speed,
                                                                veh.gravity_mps2), float))
        limits = self._limits(speed)
        fy, mz, sy, sx = arr["f_y"], arr["m_z"], arr["s_y"], arr["s_x"]
        n_eff_scale = min(1.0, cfg.residual_correlation_length_m / bl)
        cov_scale = min(1.0, cfg.estimate_correlation_length_m / bl)

        # -- flange (a): caller's hint; (b): quasi-static displacement from ŝ_xL ----------
        hint = arr["hint"]
        flange = bool(hint.mean() >= cfg.flange_window_fraction) if hint.size else False
        # (d): every linear creep hypothesis of the response bank misfits (flange impacts)
        response = self._response_stats(arr)
        flange = flange or self._response_misfit(response)
        use_x = _mean(np.abs(kappa)) >= cfg.longitudinal_min_curvature_per_m

        chans: dict[str, dict[str, Any]] = {}

        def channel(name, force, creep, scale, var, floor, mask):
            if mask.sum() < cfg.min_bins_per_fit:
                return None
            f, s = force[mask], creep[mask]
            ms = _mean(s * s)
            if math.sqrt(ms) < cfg.min_rms_creepage:
                return {"ms": ms, "ok": False}
            b, resid, sxx, r2 = _fit(f, s, cfg.fit_intercept)
            n = f.size
            dof = max(n - (2 if cfg.fit_intercept else 1), 1)
            res_var = float(resid @ resid) / dof
            v = var[mask]
            cov_var = _nanmean(v) * cov_scale if np.isfinite(v).any() else 0.0
            n_eff = max(n * n_eff_scale, 1.0)
            se_force = math.sqrt(max(res_var, cov_var) * n / n_eff / sxx) if sxx > 0 else math.inf
            gain = 1.0
            fit_ok = r2 >= cfg.min_fit_r2
            if cfg.creepage_noise_correction:
                # Errors in variables (§8.4): noise in ŝ attenuates the fitted slope by
                # Σs²/(Σs² + nσ²), i.e. toward LOW. σ² from successive bin differences (the
                # excitation is smooth on the bin scale: the irregularity PSD falls as Ω⁻⁴
                # above Ω_c, §5.3; the estimator's creepage error is white there). The
                # moment correction divides by the signal fraction; a window whose creepage
                # is mostly noise has no usable excitation (UNKNOWN, not LOW).
                noise_ss = 0.5 * float(np.mean(np.diff(s) ** 2)) * n if n > 2 else math.inf
                frac = 1.0 - noise_ss / sxx if sxx > 0 else 0.0
                fit_ok = frac >= cfg.min_signal_fraction
                gain = 1.0 / frac if frac > 0 else math.nan
            ratio = b / scale * gain
            se = se_force / abs(scale) * gain
            # A slope of the wrong sign (force along the creepage) is no creep law at all:
            # estimate lag in a transient, not a condition (§2.1: the force opposes creepage).
            ok = fit_ok and math.isfinite(ratio) and ratio > 0.0
            return {"ms": ms, "ok": ok, "ratio": ratio, "sigma": math.hypot(se, floor),
                    "mask": mask, "r2": r2}

        all_bins = np.ones(sy.size, bool)
        cx = channel("x", mz, sx, 2.0 * a * patch.f11_n, arr["var_m"],
                     cfg.slope_ratio_model_std_longitudinal, all_bins) if use_x else None
        if cx is not None and cx["ok"]:
            y_qs = veh.rolling_radius_m * (a * _mean(kappa) - _mean(sx)) \
                / veh.conicity
            if abs(y_qs) >= cfg.flange_clearance_fraction * veh.flange_clearance_m:
                flange = True
            chans["x"] = cx
        lat_mask = ~hint
        cy = None if flange else channel("y", fy, sy, -2.0 * patch.f22_n, arr["var_f"],
                                         cfg.slope_ratio_model_std_lateral, lat_mask)
        if cy is not None and cy["ok"]:
            chans["y"] = cy
        excitation = _mean(sy * sy) + (_mean(sx * sx) if use_x else 0.0)
        ry = chans["y"]["ratio"] if "y" in chans else math.nan
        rx = chans["x"]["ratio"] if "x" in chans else math.nan
        # the bank is not skipped on the flange flags above: those come from the estimated
        # creepages, which can be biased (§8.4); true flange contact shows as the bank's own
        # misfit (NIS), which _response_evidence checks
        bank = self._response_evidence(response)
        if not chans and bank is None and not flange:
            return unknown(excitation, ry, rx, flange)

        # -- per-preset expected ratios at the observed creepages (§8.2) ---------------------
        preds = {}
        for key, ch in chans.items():
            m = ch["mask"]
            pr = predicted_slope_ratios(sy[m], sx[m], veh, speed, self.presets,
                                        cfg.fit_intercept)
            preds[key] = np.array([pr[c][0 if key == "y" else 1] for c in CONDITIONS])

        def loglik(keys):
            ll = np.zeros(len(CONDITIONS))
            for k in keys:
                ch = chans[k]
                ll += -0.5 * ((ch["ratio"] - preds[k]) / ch["sigma"]) ** 2
            return ll

        # -- flange (c): longitudinal says "cannot curve creep-only", lateral says it can ----
        if "x" in chans and "y" in chans:
            bx = int(np.argmax(loglik(["x"]) + np.log(self._prior + 1e-300)))
            by = int(np.argmax(loglik(["y"]) + np.log(self._prior + 1e-300)))
            if limits[bx] < abs(a_nc) <= limits[by]:
                flange = True
                del chans["y"]
                ry = math.nan
        ll = loglik(chans)
        # consistency: the data must be explained by at least one preset
        z2 = np.zeros(len(CONDITIONS))
        for k, ch in chans.items():
            z2 += ((ch["ratio"] - preds[k]) / ch["sigma"]) ** 2
        if chans and math.sqrt(float(z2.min()) / len(chans)) > cfg.max_model_distance_sigma:
            if bank is None:
                return unknown(excitation, ry, rx, flange)
            ll = np.zeros(len(CONDITIONS))  # the fits are off (estimate error): the bank decides
        if bank is not None:
            ll = _with_response_evidence(ll, bank)

        # -- saturation check (§8.3, §8.5): per-wheel force vs μ0 Q --------------------------
        if cfg.saturation_check:
            ll = ll + self._friction_limit_loglik(arr, mz, fy, flange, cov_scale, n_eff_scale)
        if flange:
            can_creep = limits >= abs(a_nc)
            if can_creep.any() and not can_creep.all():
                ll = ll + np.where(can_creep, math.log(cfg.flange_evidence_factor), 0.0)

        logp = ll + np.log(self._prior + 1e-300)
        logp -= logp.max()
        p = np.exp(logp) * (self._prior > 0)
        p /= p.sum()
        cls = int(np.argmax(p))
        probs = tuple(float(v) for v in p)
        st = AdhesionState(stamp, "track", x1, x0, cls, probs, True, excitation, float(ry),
                           float(rx), probs[cls], bool(flange))
        ratios = [r for r in (ry, rx) if math.isfinite(r)]
        return _WindowResult(st, start, end, cls in _LOW_CODES,
                             min(ratios) if ratios else math.nan)

    def _friction_limit_loglik(self, arr, mz, fy, flange: bool, cov_scale: float,
                               n_eff_scale: float) -> np.ndarray:
        """log P(force statistic ≤ μ0 Q (1 + margin)) per preset (§8.3, §8.5).

        |F_wheel| ≤ μ0 Q whatever the creepage (§2.1): a high quantile of the per-bin wheel
        force above a preset's friction limit excludes that preset. A quantile, not the mean:
        under irregularity the force of a saturated contact swings between 0 and μ0 Q, so its
        mean says little about μ0 (Low vs Very Low). σ = the bin force noise from the estimate
        covariance (or the bin spread without it). In flange contact only M̂_z/(2a) is a creep
        force (the flange force is in F̂_y)."""
        cfg, veh = self.config, self.vehicle
        a = veh.half_contact_spacing_m
        wheel_x = mz / (2.0 * a)
        wheel = np.abs(wheel_x) if flange else np.hypot(wheel_x, 0.5 * fy)
        f_stat = _quantile_linear(wheel, cfg.saturation_quantile)
        var_m = arr["var_m"]
        if np.isfinite(var_m).any():
            noise = math.sqrt(_nanmean(var_m) * cov_scale) / (2.0 * a)
        else:
            n_eff = max(wheel.size * n_eff_scale, 1.0)
            noise = (float(wheel.std(ddof=1)) if wheel.size > 1 else 0.0) / math.sqrt(n_eff)
        sig = math.sqrt(noise**2 + 1e-6 * f_stat**2) + 1e-9
        q = veh.wheel_load_n
        return np.array([_log_norm_cdf((self.presets[c].mu0 * q * (1.0 + cfg.saturation_margin)
                                        - f_stat) / sig) for c in CONDITIONS])

    def _response_stats(self, arr: Mapping[str, np.ndarray]
                        ) -> tuple[np.ndarray, np.ndarray, float] | None:
        """(summed log-likelihood, mean NIS, tempering weight) per hypothesis over the
        window's bank samples, or None when the bank is off or covers less than
        ``response_min_coverage``. The weight = sample interval / ``response_correlation_time_s``
        (≤ 1): the per-sample log-likelihoods count every sample as independent, but the model
        errors behind them are correlated over ~τ, so a window carries ≈ T/τ independent
        pieces of evidence, not T/Δt."""
        cfg = self.config
        if not cfg.use_response_bank:
            return None
        n = float(arr["n"].sum())
        n_bank = float(arr["n_bank"].sum())
        if n_bank <= 0 or n_bank < cfg.response_min_coverage * n:
            return None
        span = float(np.max(arr["t_last"]) - np.min(arr["t_first"]))
        dt = span / (n - 1.0) if n > 1 and span > 0 else 0.0
        weight = min(1.0, dt / cfg.response_correlation_time_s)
        ll = np.array([float(arr[k].sum()) for k in _LL])
        return ll, np.array([float(arr[k].sum()) for k in _NIS]) / n_bank, weight

    def _response_misfit(self, stats) -> bool:
        """True when the bank covers the window and even its best hypothesis misfits (mean
        NIS above ``response_max_nis_ratio`` × 5 dof): no linear creep law explains the
        motion — flange contact (§4.2), the case the bank is not built for, or a sensor fault.
        The threshold is ``response_flange_nis_ratio`` × 5 dof, above the usability limit: the
        bank's noise model is the estimator's, and noisier sensors alone raise the NIS."""
        return stats is not None and float(stats[1].min()) > (
            self.config.response_flange_nis_ratio * BANK_DOF)

    def _response_evidence(self, stats) -> np.ndarray | None:
        """Tempered log-likelihoods of the response bank over the window (§8.4 alternative to
        the slope fits; :mod:`rail_adhesion.estimation.response_bank`) from
        :meth:`_response_stats`, or
        None when it cannot be used.

        Usable when ≥ ``response_min_coverage`` of the window's samples carry bank outputs and
        the best hypothesis is consistent (mean NIS ≤ ``response_max_nis_ratio`` × 5 dof; in
        flange contact every hypothesis misfits by orders of magnitude). Dry and Wet have
        nearly the same slope (§8.3), so they share the better of their two log-likelihoods
        and their split is left to the other evidence; Low and Very Low keep their own with
        ``response_split_low`` (their tangent slopes differ by 2×; the bank leans toward Very
        Low in saturated Low contact, which the tempering keeps from dominating), else they
        share theirs too. The log-likelihoods are tempered by the weight of the stats."""
        cfg = self.config
        if stats is None or float(stats[1].min()) > cfg.response_max_nis_ratio * BANK_DOF:
            return None
        ll, _, weight = stats
        normal = max(ll[0], ll[1])
        if cfg.response_split_low:
            out = np.array([normal, normal, ll[2], ll[3]])
        else:
            low = max(ll[2], ll[3])
            out = np.array([normal, normal, low, low])
        return weight * (out - out.max())

    # -- events -------------------------------------------------------------------------------
    def _events(self, res: _WindowResult) -> list[AdhesionEvent]:
        cfg = self.config
        out: list[AdhesionEvent] = []
        if self._open is None:
            if res.low:
                self._run.append(res)
                if len(self._run) >= cfg.open_after_windows:
                    start = self._localise(self._run[0], edge="start")
                    end = self._run[-1].state.chainage_m
                    if end - start >= cfg.min_event_length_m:
                        self._open = {"id": self._next_id, "start": start, "end": end,
                                      "windows": list(self._run), "last_low": self._run[-1]}
                        self._next_id += 1
                        self._run = []
                        self._not_low = 0
                        out.append(self._event_message(EVENT_OPEN, res.state.stamp_s))
            else:
                self._run = []
            return out
        ev = self._open
        if res.low:
            self._not_low = 0
            ev["windows"].append(res)
            ev["last_low"] = res
            ev["end"] = res.state.chainage_m
            out.append(self._event_message(EVENT_UPDATE, res.state.stamp_s))
        else:
            self._not_low += 1
            if self._not_low >= cfg.close_after_windows:
                out.append(self._close_event(res.state.stamp_s))
        return out

    def _close_event(self, stamp_s: float | None = None) -> AdhesionEvent:
        ev = self._open
        assert ev is not None
        end = self._localise(ev["last_low"], edge="end")
        # a change point before the start cannot be the end: keep the evidence end instead
        ev["end"] = end if end > ev["start"] else ev["last_low"].state.chainage_m
        stamp = stamp_s if stamp_s is not None else ev["last_low"].state.stamp_s
        msg = self._event_message(EVENT_CLOSED, stamp)
        self._open = None
        self._not_low = 0
        return msg

    def _event_message(self, status: int, stamp_s: float) -> AdhesionEvent:
        cfg = self.config
        ev = self._open
        assert ev is not None
        wins: list[_WindowResult] = ev["windows"]
        vl = CONDITION_CODES["very_low"]
        # the worst condition *sustained*: VERY_LOW only if worst_condition_min_windows
        # consecutive windows said so, each with at least worst_condition_min_probability (a
        # window at the Low/Very Low boundary does not make the event Very Low, as one low
        # window does not make an event)
        run = longest = 0
        for w in wins:
            hit = (w.state.condition == vl
                   and w.state.probabilities[vl] >= cfg.worst_condition_min_probability)
            run = run + 1 if hit else 0
            longest = max(longest, run)
        worst = vl if longest >= cfg.worst_condition_min_windows else CONDITION_CODES["low"]
        same = [w.state.probabilities[worst] for w in wins if w.state.condition == worst]
        low_p = [w.state.probabilities[2] + w.state.probabilities[3] for w in wins]
        conf = float(np.mean(same)) if same else float(np.mean(low_p))
        ratios = [w.min_ratio for w in wins if math.isfinite(w.min_ratio)]
        lat0, lon0 = self.track.latlon(ev["start"])
        lat1, lon1 = self.track.latlon(ev["end"])
        return AdhesionEvent(float(stamp_s), "map", ev["id"], status, worst, float(ev["start"]),
                             float(ev["end"]), float(lat0), float(lon0), float(lat1),
                             float(lon1), conf, float(min(ratios)) if ratios else math.nan)

    def _localise(self, win: _WindowResult, edge: str) -> float:
        """Chainage of the adhesion change inside ``win`` (start or end edge of an event).

        Two-slope change point over the window's bins (plus half a window either side): for
        each split the lateral and longitudinal channels are fitted separately on each side;
        the split minimising the summed, variance-normalised SSE wins if it improves on one
        slope by ``change_point_min_gain`` (a χ²-like gain); otherwise the window midpoint.
        """
        cfg = self.config
        bl = cfg.bin_length_m
        mid = 0.5 * (win.state.window_start_m + win.state.chainage_m)
        if not cfg.localise_change_point:
            return mid
        half = cfg.window_bins // 2
        arr = self._bin_arrays(win.start_bin - half, win.end_bin + half)
        bank = self._localise_response(arr, win, edge)
        if bank is not None:
            return bank
        ok = np.isfinite(arr["s_y"]) & np.isfinite(arr["f_y"]) & np.isfinite(arr["m_z"]) \
            & np.isfinite(arr["s_x"])
        idx = arr["index"][ok]
        if idx.size < 2 * cfg.change_point_min_bins:
            return mid
        pairs = [(arr["m_z"][ok], arr["s_x"][ok])]
        if not win.state.flange_contact:
            pairs.append((np.where(arr["hint"][ok], 0.0, arr["f_y"][ok]),
                          np.where(arr["hint"][ok], 0.0, arr["s_y"][ok])))
        total = np.zeros(idx.size + 1)
        base = 0.0
        for f, s in pairs:
            if math.sqrt(_mean(s * s)) < cfg.min_rms_creepage:
                continue
            sse_l = _prefix_sse(f, s, cfg.fit_intercept)
            sse_r = _prefix_sse(f[::-1], s[::-1], cfg.fit_intercept)[::-1]
            sse_all = sse_l[-1]
            split = sse_l + sse_r
            scale = max(float(split.min()) / max(idx.size - 2, 1), 1e-30)
            total += split / scale
            base += sse_all / scale
        m = cfg.change_point_min_bins
        cand = np.arange(idx.size + 1)
        lo_c = np.searchsorted(idx, win.start_bin)
        hi_c = np.searchsorted(idx, win.end_bin)
        valid = (cand >= m) & (cand <= idx.size - m) & (cand >= lo_c) & (cand <= hi_c)
        if not valid.any() or base == 0.0:
            return mid
        best = int(cand[valid][np.argmin(total[valid])])
        if base - total[best] < cfg.change_point_min_gain:
            return mid
        return float(idx[best] * bl) if best < idx.size else float((idx[-1] + 1) * bl)


    def _localise_response(self, arr: Mapping[str, np.ndarray], win: _WindowResult,
                           edge: str) -> float | None:
        """Change point of the response-bank evidence (maximum-likelihood split): with d_i =
        the bin's log-likelihood of {Low, Very Low} over {Dry, Wet}, the start of a patch is
        the split k maximising Σ_{i≥k} d_i − Σ_{i<k} d_i over the window's bins ± half a
        window (the end: the mirror). None when the bins do not carry usable bank outputs
        (then the slope fits localise)."""
        cfg = self.config
        if arr["n"].size < 2 or self._response_evidence(self._response_stats(arr)) is None:
            return None
        d = np.maximum(arr["ll_2"], arr["ll_3"]) - np.maximum(arr["ll_0"], arr["ll_1"])
        sign = 1.0 if edge == "start" else -1.0
        # score(k) = Σ_{i≥k} d_i − Σ_{i<k} d_i = total − 2 prefix_k (start edge)
        prefix = np.concatenate([[0.0], np.cumsum(d)])
        score = sign * (prefix[-1] - 2.0 * prefix)
        idx = arr["index"]
        best = int(np.argmax(score))  # over the window ± half a window (the first/last low
        bl = cfg.bin_length_m          # window may start up to a hop after the true edge)
        return float(idx[best] * bl) if best < idx.size else float((idx[-1] + 1) * bl)


def _with_response_evidence(ll: np.ndarray, bank: np.ndarray) -> np.ndarray:
    """Slope-fit log-likelihoods ``ll`` combined with the response bank's ``bank``: the bank
    decides between the pairs {Dry, Wet} and {Low, Very Low} (raw readings, no
    errors-in-variables bias, §8.4), the slope fits keep only the split inside each pair
    (Dry/Wet through saturation §8.3, Low/Very Low through the ratios)."""
    out = ll.copy()
    for idx in (np.array([0, 1]), np.array([2, 3])):
        out[idx] -= out[idx].max()
    return out + bank


def _prefix_sse(f: np.ndarray, s: np.ndarray, intercept: bool) -> np.ndarray:
    """SSE of the best fit f ≈ b s (+ c) over the first k points, k = 0..n (0 for k < 2)."""
    z = np.zeros(1)
    cff = np.concatenate([z, np.cumsum(f * f)])
    cfs = np.concatenate([z, np.cumsum(f * s)])
    css = np.concatenate([z, np.cumsum(s * s)])
    if intercept:
        k = np.arange(f.size + 1, dtype=float)
        cf = np.concatenate([z, np.cumsum(f)])
        cs = np.concatenate([z, np.cumsum(s)])
        kk = np.maximum(k, 1.0)
        cff = cff - cf * cf / kk
        cfs = cfs - cf * cs / kk
        css = css - cs * cs / kk
    with np.errstate(divide="ignore", invalid="ignore"):
        sse = np.where(css > 0, cff - cfs * cfs / np.where(css > 0, css, 1.0), cff)
    sse[:2] = 0.0
    return np.maximum(sse, 0.0)


def _mean(values: np.ndarray) -> float:
    """``np.mean`` of a non-empty float array — the same pairwise sum, the same division — as
    a Python float, without its per-call overhead (a few dozen means per window)."""
    return float(np.add.reduce(values)) / values.size


def _nanmean(values: np.ndarray) -> float:
    """``np.nanmean`` of a float array with at least one non-NaN value, as :func:`_mean`
    (NaNs replaced by 0 in the sum and left out of the count, as numpy does)."""
    nan = np.isnan(values)
    return float(np.add.reduce(np.where(nan, 0.0, values))) / (values.size - int(nan.sum()))


def _quantile_linear(values: np.ndarray, q: float) -> float:
    """``np.quantile(values, q)`` (its default 'linear' method) of a 1-D array of finite
    values, operation for operation (numpy's ``_lerp``), without its per-call overhead: the
    detector asks for one quantile of ~20 values per window."""
    v = sorted(values.tolist())
    n = len(v)
    virtual = (n - 1) * q
    lo = min(max(math.floor(virtual), 0), n - 1)
    a, b = v[lo], v[min(lo + 1, n - 1)]
    gamma = virtual - lo if virtual < n - 1 else 0.0
    diff = b - a
    return b - diff * (1.0 - gamma) if gamma >= 0.5 else a + diff * gamma


def _log_norm_cdf(z: float) -> float:
    """log Φ(z), floored at log(1e-12) so one check never dominates absolutely."""
    return max(math.log(max(0.5 * math.erfc(-z / math.sqrt(2.0)), 1e-300)), math.log(1e-12))


def _add_sample(b: _Bin, t, x, f_y, m_z, s_y, s_x, var_f, var_m, hint, ll=None,
                nis=None) -> None:
    if b.n == 0:
        b.t_first, b.x_first = t, x
    b.n += 1
    b.t_last, b.x_last = t, x
    b.f_y += f_y
    b.m_z += m_z
    b.s_y += s_y
    b.s_x += s_x
    if math.isfinite(var_f) and math.isfinite(var_m):
        b.var_f += var_f
        b.var_m += var_m
        b.n_var += 1
    if hint is not None:
        b.n_hint += 1
        b.n_hint_true += int(bool(hint))
    if ll is not None and nis is not None:
        l0, l1, l2, l3 = (float(v) for v in ll)
        q0, q1, q2, q3 = (float(v) for v in nis)
        if all(math.isfinite(v) for v in (l0, l1, l2, l3, q0, q1, q2, q3)):
            b.n_bank += 1
            b.ll_0 += l0
            b.ll_1 += l1
            b.ll_2 += l2
            b.ll_3 += l3
            b.nis_0 += q0
            b.nis_1 += q1
            b.nis_2 += q2
            b.nis_3 += q3


def detect_batch(vehicle, track, config: DetectorConfig | None, t_s: ArrayLike,
                 chainage_m: ArrayLike, lateral_force_n: ArrayLike, yaw_moment_nm: ArrayLike,
                 creepage_y: ArrayLike, creepage_x_left: ArrayLike,
                 covariance: ArrayLike | None = None, flange_hint: ArrayLike | None = None,
                 presets: Mapping[str, AdhesionPreset] | None = None,
                 response_log_likelihood: ArrayLike | None = None,
                 response_nis: ArrayLike | None = None,
                 ) -> list[AdhesionState | AdhesionEvent]:
    """Whole-run detection over arrays; identical to streaming + ``finish()``.

    ``covariance``: (n, 2, 2) array or None; ``flange_hint``: (n,) bool array or None;
    ``response_log_likelihood``, ``response_nis``: (n, 4) arrays or None. The bins
    are accumulated vectorised (sequential ``np.bincount`` sums, the same additions in the same
    order as the streaming path) and fed through the same window and event logic.
    """
    det = Detector(vehicle, track, config, presets)
    x = np.asarray(chainage_m, float)
    n = x.size
    cols = [np.asarray(v, float).reshape(n) for v in (t_s, lateral_force_n, yaw_moment_nm,
                                                     creepage_y, creepage_x_left)]
    t, f_y, m_z, s_y, s_x = cols
    # Same acceptance rule as the stream: a sample below the running maximum is dropped.
    keep = x >= np.maximum.accumulate(np.concatenate([[-np.inf], x[:-1]]))
    keep &= ~np.isnan(x)
    det.rejected_samples = int((~keep).sum())
    if covariance is None:
        var_f = var_m = np.full(n, np.nan)
    else:
        c = np.asarray(covariance, float)
        var_f, var_m = c[:, 0, 0], c[:, 1, 1]
    hint_known = np.zeros(n, bool) if flange_hint is None else np.array(
        [h is not None for h in flange_hint])
    hint_true = np.zeros(n, bool) if flange_hint is None else np.array(
        [bool(h) if h is not None else False for h in flange_hint])
    sel = np.flatnonzero(keep)
    if sel.size == 0:
        return []
    bidx = np.floor(x[sel] / det.config.bin_length_m).astype(np.int64)
    uniq, first, counts = np.unique(bidx, return_index=True, return_counts=True)
    inv = np.repeat(np.arange(uniq.size), counts)  # bidx is non-decreasing (sorted)
    last = first + counts - 1

    def sums(v):
        return np.bincount(inv, weights=v[sel], minlength=uniq.size)

    good_var = np.isfinite(var_f[sel]) & np.isfinite(var_m[sel])
    s_var_f = np.bincount(inv, weights=np.where(good_var, var_f[sel], 0.0), minlength=uniq.size)
    s_var_m = np.bincount(inv, weights=np.where(good_var, var_m[sel], 0.0), minlength=uniq.size)
    n_var = np.bincount(inv, weights=good_var.astype(float), minlength=uniq.size)
    n_hint = np.bincount(inv, weights=hint_known[sel].astype(float), minlength=uniq.size)
    n_true = np.bincount(inv, weights=hint_true[sel].astype(float), minlength=uniq.size)
    sf, sm, sy, sx = sums(f_y), sums(m_z), sums(s_y), sums(s_x)
    if response_log_likelihood is None or response_nis is None:
        ll = nis = np.full((n, 4), np.nan)
    else:
        ll = np.asarray(response_log_likelihood, float).reshape(n, 4)
        nis = np.asarray(response_nis, float).reshape(n, 4)
    good_bank = (np.isfinite(ll) & np.isfinite(nis)).all(axis=1)[sel]
    n_bank = np.bincount(inv, weights=good_bank.astype(float), minlength=uniq.size)
    bank_sums = [np.bincount(inv, weights=np.where(good_bank, a[sel, j], 0.0),
                             minlength=uniq.size) for a in (ll, nis) for j in range(4)]
    ts, xs = t[sel], x[sel]
    columns = {"n": counts.astype(float), "t_first": ts[first], "t_last": ts[last],
               "x_first": xs[first], "x_last": xs[last], "f_y": sf, "m_z": sm, "s_y": sy,
               "s_x": sx, "var_f": s_var_f, "var_m": s_var_m, "n_var": n_var,
               "n_hint": n_hint, "n_hint_true": n_true, "n_bank": n_bank,
               **dict(zip(_LL + _NIS, bank_sums, strict=True)), "index": uniq.astype(int)}
    return det._add_bin_columns(columns)

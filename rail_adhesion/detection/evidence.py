"""The evidence a window gives about the adhesion class (docs/detection.md §8): slope fits of the
estimated forces on the creepages and the ratios each preset predicts for them (§8.2), the
creep-only curving limit per preset (§4.4), the friction limit (§8.3, §8.5), and the response
bank's tempered log-likelihoods (§8.4, :mod:`rail_adhesion.estimation.response_bank`)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike

from rail_adhesion.detection.bins import LL, NIS
from rail_adhesion.detection.settings import DetectorConfig
from rail_adhesion.detection.stats import log_norm_cdf, mean, nanmean, quantile_linear
from rail_adhesion.physics.contact import (
    CONDITIONS,
    AdhesionPreset,
    polach_force,
    stacked_presets,
)

__all__ = ["BANK_DOF", "SlopeFit", "SlopeSums", "bank_covers", "centred",
           "combine_with_response", "creep_only_cant_deficiency_limit_mps2",
           "fit_slope", "fits_without_bank", "friction_limit_loglik", "hard_flange",
           "predicted_slope_ratios", "response_evidence",
           "response_misfit", "response_stats", "shift_bank_pairs", "slope_fit_from_sums",
           "slope_from_sums", "stats_from_sums", "wheel_force_statistic_n",
           "wheelset_lateral_force_n"]

BANK_DOF = 5  # the response bank's blocks z1-z5


# ---------------------------------------------------------------------------------------------
# Preset-derived quantities


def _wheelset_forces(creepage_y, creepage_x_left, load_n, speed_mps, presets, patch):
    """Total F_y = F_yL + F_yR and M_z = a-free couple (F_xR − F_xL) from the Polach law.

    Left wheel at (ŝ_xL, ŝ_y), right at (−ŝ_xL, ŝ_y) (conical, §8.2). ``presets``: one
    :class:`~rail_adhesion.physics.contact.AdhesionPreset` (rows of (n,) results) or
    :class:`~rail_adhesion.physics.contact.StackedPresets` (one row per preset, (k, n)); both wheels
    and all presets in one evaluation, element by element the arithmetic of one at a time.
    ``speed_mps``: one speed, or one per creepage. Returns (F_y, F_xR − F_xL).
    """
    sx = np.asarray(creepage_x_left, float)
    sy = np.broadcast_to(np.asarray(creepage_y, float), sx.shape)
    if np.ndim(speed_mps):  # a speed per creepage (many windows at once)
        speed_mps = np.concatenate([speed_mps, speed_mps])
    fx, fy = polach_force(np.concatenate([sx, -sx]), np.concatenate([sy, sy]), load_n,
                          speed_mps, presets, patch)
    m = sx.shape[0]
    return fy[..., :m] + fy[..., m:], fx[..., m:] - fx[..., :m]


def centred(force, creep, intercept: bool):
    """The fit's force and creepage: about their means with an intercept, else as they are."""
    if intercept:
        fm, sm = force.mean(), creep.mean()
        return force - fm, creep - sm
    return force, creep


def slope_from_sums(sxx: float, sff: float, fs: float) -> tuple[float, float]:
    """Slope b = Σfŝ/Σŝ² and R² = (Σfŝ)²/(Σf² Σŝ²) of a fit from its sums (Σŝ² > 0)."""
    return fs / sxx, fs ** 2 / (sff * sxx) if sff > 0 else 0.0


def _fit(force, creep, intercept: bool):
    """Slope b of force ≈ b·creep (+ c): (b, residuals, Σŝ² about the fit centre, R²)."""
    f, s = centred(force, creep, intercept)
    sxx = float(s @ s)
    sff = float(f @ f)
    if sxx <= 0.0:
        return math.nan, force * math.nan, 0.0, 0.0
    b, r2 = slope_from_sums(sxx, sff, float(f @ s))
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


def wheelset_lateral_force_n(creepage_y: np.ndarray, creepage_x_left: np.ndarray, vehicle,
                             speed_mps, presets: Mapping[str, AdhesionPreset]) -> np.ndarray:
    """F_y = F_yL + F_yR per preset, (presets, n), as :func:`predicted_slope_ratios` fits it;
    ``speed_mps`` one speed or one per creepage."""
    return _wheelset_forces(creepage_y, creepage_x_left, vehicle.wheel_load_n, speed_mps,
                            stacked_presets(presets), vehicle.patch)[0]


def creep_only_cant_deficiency_limit_mps2(vehicle, preset: AdhesionPreset,
                                          speed_mps: float) -> float:
    """Largest |a_nc| with a creep-only steady curving state, docs/physics.md §4.4.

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
# Slope fits (§8.2, §8.4)


@dataclass
class SlopeFit:
    """One channel's slope fit over a window: mean squared creepage ``ms``, whether the fit is
    usable (``ok``), the slope ratio r̂ and its σ (fit SE with the model floor), the bins used
    and the origin-fit R²."""

    ms: float
    ok: bool
    ratio: float = math.nan
    sigma: float = math.nan
    mask: np.ndarray | None = None
    r2: float = math.nan


def fit_slope(cfg: DetectorConfig, force: np.ndarray, creep: np.ndarray, scale: float,
              var: np.ndarray, floor: float, mask: np.ndarray, cov_scale: float,
              n_eff_scale: float) -> SlopeFit | None:
    """r̂ = b/scale of force ≈ b·creep over the ``mask`` bins, None below ``min_bins_per_fit``.

    Not ``ok`` without excitation (RMS creepage under ``min_rms_creepage``), with a poor fit,
    or with a slope along the creepage. σ² = SE² + ``floor``², SE from the residuals (effective
    sample count) or the estimate covariance ``var``, whichever is larger."""
    if mask.sum() < cfg.min_bins_per_fit:
        return None
    f, s = force[mask], creep[mask]
    ms = mean(s * s)
    if math.sqrt(ms) < cfg.min_rms_creepage:
        return SlopeFit(ms, False)
    b, resid, sxx, r2 = _fit(f, s, cfg.fit_intercept)
    n = f.size
    v = var[mask]
    cov_var = nanmean(v) * cov_scale if np.isfinite(v).any() else 0.0
    # Errors in variables (§8.4): noise in ŝ attenuates the fitted slope by Σs²/(Σs² + nσ²),
    # i.e. toward LOW. σ² from successive bin differences (the excitation is smooth on the
    # bin scale: the irregularity PSD falls as Ω⁻⁴ above Ω_c, §5.3; the estimator's creepage
    # error is white there).
    noise_ss = ((0.5 * float(np.mean(np.diff(s) ** 2)) * n if n > 2 else math.inf)
                if cfg.creepage_noise_correction else math.nan)
    return slope_fit_from_sums(cfg, SlopeSums(n, ms, b, sxx, r2, float(resid @ resid),
                                              cov_var, noise_ss), scale, floor, n_eff_scale,
                               mask)


class SlopeSums(NamedTuple):
    """What a slope fit reads of its bins: their count, mean square creepage, the slope, Σŝ²
    (0 without spread), R², the residuals' Σ², the covariance's mean variance (0 without
    one) and the creepage noise's Σ (successive differences, NaN when not corrected)."""

    n: int
    ms: float
    b: float
    sxx: float
    r2: float
    res_ss: float
    cov_var: float
    noise_ss: float


def slope_fit_from_sums(cfg: DetectorConfig, sums: SlopeSums, scale: float, floor: float,
                        n_eff_scale: float, mask: np.ndarray | None = None) -> SlopeFit:
    """:func:`fit_slope` from the sums of its bins (an excited window's)."""
    n, ms, b, sxx, r2 = sums.n, sums.ms, sums.b, sums.sxx, sums.r2
    dof = max(n - (2 if cfg.fit_intercept else 1), 1)
    res_var = sums.res_ss / dof
    n_eff = max(n * n_eff_scale, 1.0)
    se_force = (math.sqrt(max(res_var, sums.cov_var) * n / n_eff / sxx) if sxx > 0
                else math.inf)
    gain = 1.0
    fit_ok = r2 >= cfg.min_fit_r2
    if cfg.creepage_noise_correction:
        # the moment correction divides by the signal fraction; a window whose creepage
        # is mostly noise has no usable excitation (UNKNOWN, not LOW)
        frac = 1.0 - sums.noise_ss / sxx if sxx > 0 else 0.0
        fit_ok = frac >= cfg.min_signal_fraction
        gain = 1.0 / frac if frac > 0 else math.nan
    ratio = b / scale * gain
    se = se_force / abs(scale) * gain
    # A slope of the wrong sign (force along the creepage) is no creep law at all:
    # estimate lag in a transient, not a condition (§2.1: the force opposes creepage).
    ok = fit_ok and math.isfinite(ratio) and ratio > 0.0
    return SlopeFit(ms, ok, ratio, math.hypot(se, floor), mask, r2)


# ---------------------------------------------------------------------------------------------
# Friction limit (§8.3, §8.5)


def _wheel_forces_n(vehicle, arr: Mapping[str, np.ndarray], flange: bool) -> np.ndarray:
    """Per-bin wheel force |(M̂_z/(2a), F̂_y/2)|, in flange contact |M̂_z|/(2a) alone [N]."""
    wheel_x = arr["m_z"] / (2.0 * vehicle.half_contact_spacing_m)
    return np.abs(wheel_x) if flange else np.hypot(wheel_x, 0.5 * arr["f_y"])


def wheel_force_statistic_n(cfg: DetectorConfig, vehicle, arr: Mapping[str, np.ndarray],
                            flange: bool) -> float:
    """The ``saturation_quantile`` of the per-bin wheel force [N]: the statistic the friction
    limit is checked on."""
    return quantile_linear(_wheel_forces_n(vehicle, arr, flange), cfg.saturation_quantile)


def friction_limit_loglik(cfg: DetectorConfig, vehicle, presets: Mapping[str, AdhesionPreset],
                          arr: Mapping[str, np.ndarray], flange: bool, cov_scale: float,
                          n_eff_scale: float, hard_flange: bool = False) -> np.ndarray:
    """log P(force statistic ≤ μ0 Q (1 + margin)) per preset (§8.3, §8.5).

    |F_wheel| ≤ μ0 Q whatever the creepage (§2.1): a high quantile of the per-bin wheel
    force above a preset's friction limit excludes that preset. A quantile, not the mean:
    under irregularity the force of a saturated contact swings between 0 and μ0 Q, so its
    mean says little about μ0 (Low vs Very Low). σ = the bin force noise from the estimate
    covariance (or the bin spread without it). In flange contact only M̂_z/(2a) is a creep
    force (the flange force is in F̂_y). In hard flange contact with
    ``hard_flange_tread_limit`` the median per-bin wheel force |(M̂_z/(2a), F̂_y/2)|, the
    tread's between the flange's impacts, is checked against μ0 Q (1 + margin) as well."""
    a = vehicle.half_contact_spacing_m
    wheel = _wheel_forces_n(vehicle, arr, flange)
    f_stat = quantile_linear(wheel, cfg.saturation_quantile)
    var_m = arr["var_m"]
    if np.isfinite(var_m).any():
        noise = math.sqrt(nanmean(var_m) * cov_scale) / (2.0 * a)
    else:
        n_eff = max(wheel.size * n_eff_scale, 1.0)
        noise = (float(wheel.std(ddof=1)) if wheel.size > 1 else 0.0) / math.sqrt(n_eff)
    sig = math.sqrt(noise**2 + 1e-6 * f_stat**2) + 1e-9
    q = vehicle.wheel_load_n
    # in hard flange contact M̂_z also holds the flange's own friction moment (measured up
    # to 0.1 Q inside Low patches): the tread's μ0 Q is exceeded by that much more (§8.5)
    extra = cfg.flange_friction_allowance * q if hard_flange else 0.0
    limit = np.array([presets[c].mu0 * q * (1.0 + cfg.saturation_margin) for c in CONDITIONS])
    out = np.array([log_norm_cdf((lim + extra - f_stat) / sig) for lim in limit])
    if hard_flange and cfg.hard_flange_tread_limit:
        # thrown onto the flange: between the impacts, in most bins, the wheel force F_y/2
        # and M_z/2a is the tread's alone, so its median is bounded by μ0 Q (§8.5)
        tread = quantile_linear(_wheel_forces_n(vehicle, arr, False), 0.5)
        sig_t = math.sqrt(noise**2 + 1e-6 * tread**2) + 1e-9
        out = out + np.array([log_norm_cdf((lim - tread) / sig_t) for lim in limit])
    return out


# ---------------------------------------------------------------------------------------------
# Response bank (§8.4)

ResponseStats = tuple[np.ndarray, np.ndarray, float]


def response_stats(cfg: DetectorConfig, arr: Mapping[str, np.ndarray]) -> ResponseStats | None:
    """(summed log-likelihood, mean NIS, tempering weight) per hypothesis over the
    window's bank samples, or None when the bank is off or covers less than
    ``response_min_coverage``. The weight = sample interval / ``response_correlation_time_s``
    (≤ 1): the per-sample log-likelihoods count every sample as independent, but the model
    errors behind them are correlated over ~τ, so a window carries ≈ T/τ independent
    pieces of evidence, not T/Δt."""
    if not cfg.use_response_bank:
        return None
    n = float(arr["n"].sum())
    n_bank = float(arr["n_bank"].sum())
    if not bank_covers(cfg, n, n_bank):
        return None
    return stats_from_sums(cfg, n, n_bank, float(np.max(arr["t_last"]) - np.min(arr["t_first"])),
                           np.array([float(arr[k].sum()) for k in LL]),
                           np.array([float(arr[k].sum()) for k in NIS]))


def bank_covers(cfg: DetectorConfig, n: float, n_bank: float) -> bool:
    """Whether ``n_bank`` of a window's ``n`` samples carry the bank's outputs enough."""
    return not (n_bank <= 0 or n_bank < cfg.response_min_coverage * n)


def stats_from_sums(cfg: DetectorConfig, n: float, n_bank: float, span_s: float,
                    ll: np.ndarray, nis_sums: np.ndarray) -> ResponseStats:
    """:func:`response_stats` of a covered window from its sums and its time span."""
    dt = span_s / (n - 1.0) if n > 1 and span_s > 0 else 0.0
    weight = min(1.0, dt / cfg.response_correlation_time_s)
    return ll, nis_sums / n_bank, weight


def response_misfit(cfg: DetectorConfig, stats: ResponseStats | None) -> bool:
    """True when the bank covers the window and even its best hypothesis misfits (mean
    NIS above ``response_max_nis_ratio`` × 5 dof): no linear creep law explains the
    motion — flange contact (§4.2), the case the bank is not built for, or a sensor fault.
    The threshold is ``response_flange_nis_ratio`` × 5 dof, above the usability limit: the
    bank's noise model is the estimator's, and noisier sensors alone raise the NIS."""
    return stats is not None and float(stats[1].min()) > (
        cfg.response_flange_nis_ratio * BANK_DOF)


def hard_flange(cfg: DetectorConfig, stats: ResponseStats | None) -> bool:
    """True when even the bank's best hypothesis misfits by more than
    ``hard_flange_nis_ratio`` × 5 dof: the wheelset is thrown onto the flange, as a nearly
    free wheelset of a Low contact is (tuning_mismatch, flange windows: best mean NIS median
    1000 in Low and Very Low patches, 77 on Dry and Wet, where the flange is touched in
    steady curving; docs/detection.md "Detection under mismatch: the flange windows")."""
    return stats is not None and float(stats[1].min()) > cfg.hard_flange_nis_ratio * BANK_DOF


def response_evidence(cfg: DetectorConfig, stats: ResponseStats | None) -> np.ndarray | None:
    """Tempered log-likelihoods of the response bank over the window (§8.4 alternative to
    the slope fits) from :func:`response_stats`, or None when it cannot be used.

    Usable when ≥ ``response_min_coverage`` of the window's samples carry bank outputs and
    the best hypothesis is consistent (mean NIS ≤ ``response_max_nis_ratio`` × 5 dof; in
    flange contact every hypothesis misfits by orders of magnitude). Dry and Wet have
    nearly the same slope (§8.3), so they share the better of their two log-likelihoods
    and their split is left to the other evidence; Low and Very Low keep their own with
    ``response_split_low`` (their tangent slopes differ by 2×; the bank leans toward Very
    Low in saturated Low contact, which the tempering keeps from dominating), else they
    share theirs too. The log-likelihoods are tempered by the weight of the stats."""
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


def shift_bank_pairs(bank: np.ndarray, offset: float) -> np.ndarray:
    """The bank's tempered log-likelihoods with {Low, Very Low} lowered by ``offset`` (the
    vehicle's persistent share of its odds, :class:`~rail_adhesion.detection.creep_scale.
    BankBaseline`), the best again at 0."""
    if not offset > 0.0:
        return bank
    out = bank.copy()
    out[2:4] -= offset
    return out - out.max()


def combine_with_response(ll: np.ndarray, bank: np.ndarray) -> np.ndarray:
    """Slope-fit log-likelihoods ``ll`` combined with the response bank's ``bank``: the bank
    decides between the pairs {Dry, Wet} and {Low, Very Low} (raw readings, no
    errors-in-variables bias, §8.4), the slope fits keep only the split inside each pair
    (Dry/Wet through saturation §8.3, Low/Very Low through the ratios)."""
    out = ll.copy()
    for idx in (np.array([0, 1]), np.array([2, 3])):
        out[idx] -= out[idx].max()
    return out + bank


def fits_without_bank(ll: np.ndarray, pair_weight: float) -> np.ndarray:
    """Slope-fit log-likelihoods ``ll`` where the response bank gives no evidence: the split
    inside each pair as with the bank, the split between the pairs {Dry, Wet} and {Low, Very
    Low} weighted by ``pair_weight`` (1: as the fits say). The fits read the estimated force
    against the estimated creepage, whose errors bias the slope toward LOW (§8.4); with the
    bank that bias never decides between the pairs, without it (the bank restarting at every
    change of its speed model while the train brakes, accelerates or its odometry speed is
    noisy) it called Dry curves Low (docs/detection.md "False alarms without the response
    bank")."""
    out = ll.copy()
    pair = np.zeros(ll.size)
    for idx in (np.array([0, 1]), np.array([2, 3])):
        pair[idx] = out[idx].max()
        out[idx] -= pair[idx]
    return out + pair_weight * (pair - pair.max())

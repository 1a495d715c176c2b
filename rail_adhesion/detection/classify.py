"""One window's adhesion class (docs/detection.md §8): the window's bins → slope fits and flange
flags
→ per-preset log-likelihoods (slope ratios, response bank, friction limit, flange evidence) →
posterior over Dry, Wet, Low, Very Low (the module docstring of
:mod:`rail_adhesion.detection.detector` walks through the steps)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from rail_adhesion.detection.evidence import (
    SlopeFit,
    combine_with_response,
    creep_only_cant_deficiency_limit_mps2,
    fit_slope,
    fits_without_bank,
    friction_limit_loglik,
    hard_flange,
    predicted_slope_ratios,
    response_evidence,
    response_misfit,
    response_stats,
    shift_bank_pairs,
    wheel_force_statistic_n,
)
from rail_adhesion.detection.flange_level import flange_moment_level
from rail_adhesion.detection.outputs import LOW_CODES, NORMAL_CODE, AdhesionState, WindowResult
from rail_adhesion.detection.settings import DetectorConfig
from rail_adhesion.detection.stats import mean
from rail_adhesion.physics.contact import CONDITIONS, AdhesionPreset

__all__ = ["WindowClassifier", "window_speed_mps"]


@dataclass
class _WindowFits:
    """What a window's bins say before the class likelihoods: the usable slope fits ("y"
    lateral, "x" longitudinal), the flange flag, the excitation, the mean cant deficiency, the
    creep-only curving limit per preset and the response bank's evidence (None: unusable)."""

    fits: dict[str, SlopeFit]
    flange: bool
    excitation: float
    cant_deficiency_mps2: float
    limits_mps2: np.ndarray
    bank: np.ndarray | None
    tangent: bool = False  # straighter than longitudinal_min_curvature_per_m (no M_z fit)
    hard: bool = False  # thrown onto the flange: the bank's misfit above hard_flange_nis_ratio

    @property
    def ratio_y(self) -> float:
        return self.fits["y"].ratio if "y" in self.fits else math.nan

    @property
    def ratio_x(self) -> float:
        return self.fits["x"].ratio if "x" in self.fits else math.nan


class WindowClassifier:
    """Classifies windows of bin means (:meth:`rail_adhesion.detection.bins.BinStore.arrays`).

    ``track`` supplies κ(x) and a_nc(x); ``presets`` has one preset per condition, in
    :data:`~rail_adhesion.physics.contact.CONDITIONS` order."""

    def __init__(self, config: DetectorConfig, vehicle, track,
                 presets: Mapping[str, AdhesionPreset]) -> None:
        self.config, self.vehicle, self.track, self.presets = config, vehicle, track, presets
        self._prior = np.array(config.prior_probabilities, float)
        self._limit_cache: dict[float, np.ndarray] = {}
        self._last_stamp_s = 0.0  # the stamp of the last window with a sample
        bl = config.bin_length_m
        self._n_eff_scale = min(1.0, config.residual_correlation_length_m / bl)
        self._cov_scale = min(1.0, config.estimate_correlation_length_m / bl)
        # flange contact on straight track: the creep forces of Dry and Wet centre the
        # wheelset against irregularity, those of Low and Very Low (≤ μ0 Q, a few per cent
        # of Q, physics.md §2.5) may not
        self._tangent_flange_ll = np.array([
            0.0 if code in LOW_CODES else math.log(config.tangent_flange_evidence_factor)
            for code in range(len(CONDITIONS))])
        self._hard_flange_ll = np.array([
            0.0 if code in LOW_CODES else math.log(config.hard_flange_evidence_factor)
            for code in range(len(CONDITIONS))])

    def limits(self, speed_mps: float) -> np.ndarray:
        """The creep-only cant-deficiency limit per preset at this speed (to 0.1 m/s)."""
        key = round(speed_mps, 1)
        if key not in self._limit_cache:
            self._limit_cache[key] = np.array([
                creep_only_cant_deficiency_limit_mps2(self.vehicle, self.presets[c], key)
                for c in CONDITIONS])
        return self._limit_cache[key]

    def bank_usable(self, arr: Mapping[str, np.ndarray]) -> bool:
        """Whether the response bank gives evidence over these bins."""
        cfg = self.config
        return response_evidence(cfg, response_stats(cfg, arr)) is not None

    def classify(self, arr: dict[str, np.ndarray], start: int, end: int,
                 braking: np.ndarray | None = None, creep_scale: float = 1.0,
                 bank_offset: float = 0.0) -> WindowResult:
        """The window of bins [start, end): its state (class, probabilities, ratios, flange);
        ``braking``: the traction/braking channel's log-likelihood per class (§8.6), added to
        the others, and deciding alone where they say nothing; ``creep_scale``: the vehicle's
        creep-coefficient scale the presets' slopes are predicted with, ``bank_offset``: the
        bank's persistent log-odds for {Low, Very Low} taken off its evidence
        (:mod:`~rail_adhesion.detection.creep_scale`)."""
        cfg = self.config
        nb = arr["n"].size
        # a window without a sample (estimates held back, docs/estimator.md §7.13) takes the
        # stamp of the last window that had one
        stamp = float(np.max(arr["t_last"])) if nb else self._last_stamp_s
        self._last_stamp_s = stamp

        def unknown(w: _WindowFits | None = None) -> WindowResult:
            if w is None:
                return WindowResult.unknown(stamp, start, end, cfg.bin_length_m)
            return WindowResult.unknown(stamp, start, end, cfg.bin_length_m, w.excitation,
                                        w.ratio_y, w.ratio_x, w.flange)

        arr = self._covered_bins(arr, end - start)
        speed = window_speed_mps(arr) if arr is not None else math.nan
        if arr is None or not speed >= cfg.min_speed_mps:
            if braking is None or not math.isfinite(stamp):
                return unknown()
            none = np.full(len(CONDITIONS), math.nan)
            return self._decide(_WindowFits({}, False, 0.0, math.nan, none, None),
                                braking, stamp, start, end)
        w = self._fits(arr, speed)
        if w.bank is not None:
            w.bank = shift_bank_pairs(w.bank, bank_offset)
        ll = None if not w.fits and w.bank is None and not w.flange else self._class_loglik(
            w, arr, speed, creep_scale)
        if ll is None and braking is None:
            return unknown(w)
        if braking is not None:
            ll = braking if ll is None else ll + braking
        # utilised adhesion F/Q of a window without flange contact (the event's Low / Very
        # Low call, events.py): in flange contact M_z also holds the flange's moment
        util = math.nan if w.flange else wheel_force_statistic_n(
            self.config, self.vehicle, arr, False) / self.vehicle.wheel_load_n
        return self._decide(w, ll, stamp, start, end, util)

    def _covered_bins(self, arr: dict[str, np.ndarray], window_bins: int
                      ) -> dict[str, np.ndarray] | None:
        """The bins with finite means, or None when they cover too little of the window."""
        nb = arr["n"].size
        finite = (np.isfinite(arr["s_y"]) & np.isfinite(arr["s_x"]) & np.isfinite(arr["f_y"])
                  & np.isfinite(arr["m_z"])) if nb else np.zeros(0, bool)
        if nb == 0 or finite.sum() < self.config.min_window_coverage * window_bins:
            return None
        return {k: v[finite] for k, v in arr.items()}

    def _fits(self, arr: Mapping[str, np.ndarray], speed: float) -> _WindowFits:
        """Slope fits and flange flags: (a) the caller's hint, (b) the quasi-static lateral
        displacement implied by ŝ_xL, (d) every hypothesis of the response bank misfits."""
        cfg, veh = self.config, self.vehicle
        a, patch = veh.half_contact_spacing_m, veh.patch
        centres = (arr["index"] + 0.5) * cfg.bin_length_m
        kappa = np.asarray(self.track.curvature(centres), float)
        a_nc = mean(np.asarray(self.track.cant_deficiency_mps2(centres, speed,
                                                               veh.gravity_mps2), float))
        limits = self.limits(speed)
        fy, mz, sy, sx = arr["f_y"], arr["m_z"], arr["s_y"], arr["s_x"]
        hint = arr["hint"]
        flange = bool(hint.mean() >= cfg.flange_window_fraction) if hint.size else False
        response = response_stats(cfg, arr)
        flange = flange or response_misfit(cfg, response)
        use_x = mean(np.abs(kappa)) >= cfg.longitudinal_min_curvature_per_m
        fits: dict[str, SlopeFit] = {}
        cx = self._fit(mz, sx, 2.0 * a * patch.f11_n, arr["var_m"],
                       cfg.slope_ratio_model_std_longitudinal,
                       np.ones(sy.size, bool)) if use_x else None
        if cx is not None and cx.ok:
            y_qs = veh.rolling_radius_m * (a * mean(kappa) - mean(sx)) / veh.conicity
            if abs(y_qs) >= cfg.flange_clearance_fraction * veh.flange_clearance_m:
                flange = True
            fits["x"] = cx
        cy = None if flange else self._fit(fy, sy, -2.0 * patch.f22_n, arr["var_f"],
                                           cfg.slope_ratio_model_std_lateral, ~hint)
        if cy is not None and cy.ok:
            fits["y"] = cy
        excitation = mean(sy * sy) + (mean(sx * sx) if use_x else 0.0)
        # the bank is not skipped on the flange flags above: those come from the estimated
        # creepages, which can be biased (§8.4); true flange contact shows as the bank's own
        # misfit (NIS), which response_evidence checks
        # slower than response_min_speed_mps the bank's hypotheses no longer tell the pairs
        # apart (they all follow the track nearly kinematically; docs/detection.md "False
        # alarms without the response bank"): its misfit still flags the flange, its evidence
        # is not used
        bank = response_evidence(cfg, response) if speed >= cfg.response_min_speed_mps else None
        return _WindowFits(fits, flange, excitation, a_nc, limits, bank, not use_x,
                           hard_flange(cfg, response))

    def _fit(self, force, creep, scale, var, floor, mask) -> SlopeFit | None:
        return fit_slope(self.config, force, creep, scale, var, floor, mask, self._cov_scale,
                         self._n_eff_scale)

    def _class_loglik(self, w: _WindowFits, arr: Mapping[str, np.ndarray],
                      speed: float, creep_scale: float = 1.0) -> np.ndarray | None:
        """Log-likelihood per class: slope ratios against each preset's prediction at the
        observed creepages (§8.2), the response bank, the friction limit and the flange
        evidence; None when the fits are off every preset and the bank cannot decide."""
        cfg = self.config
        preds = self._predicted_ratios(w, arr, speed, creep_scale)
        self._flange_from_disagreement(w, preds)
        ll = _ratio_loglik(w.fits, preds, w.fits)
        # consistency: the data must be explained by at least one preset
        z2 = np.zeros(len(CONDITIONS))
        for k, ch in w.fits.items():
            z2 += ((ch.ratio - preds[k]) / ch.sigma) ** 2
        if w.fits and math.sqrt(float(z2.min()) / len(w.fits)) > cfg.max_model_distance_sigma:
            if w.bank is None:
                return None
            ll = np.zeros(len(CONDITIONS))  # the fits are off (estimate error): the bank decides
        if w.bank is not None:
            ll = combine_with_response(ll, w.bank)
        elif w.fits:
            ll = fits_without_bank(ll, cfg.fit_pair_weight_without_bank)
        # saturation check (§8.3, §8.5): per-wheel force vs μ0 Q
        if cfg.saturation_check:
            ll = ll + friction_limit_loglik(cfg, self.vehicle, self.presets, arr, w.flange,
                                            self._cov_scale, self._n_eff_scale, w.hard)
        if w.hard:  # thrown onto the flange: the nearly free wheelset of a Low contact
            ll = ll + self._hard_flange_ll
        elif w.flange:
            can_creep = w.limits_mps2 >= abs(w.cant_deficiency_mps2)
            if can_creep.any() and not can_creep.all():
                ll = ll + np.where(can_creep, math.log(cfg.flange_evidence_factor), 0.0)
            elif w.tangent and can_creep.all():  # straight track: no curving pushes it out
                ll = ll + self._tangent_flange_ll
        if w.flange and cfg.flange_tread_min_share > 0.0:
            ll = ll + self._tread_level_ll(arr)
        return ll

    def _tread_level_ll(self, arr: Mapping[str, np.ndarray]) -> np.ndarray:
        """Flange contact: the wheelset at the flangeway clearance runs its treads at large
        longitudinal creepage, so their moment between the flange's impacts (the tread
        moment level, :func:`~rail_adhesion.detection.flange_level.flange_moment_level`)
        is a share of the railhead's μ0 Q; a level under ``flange_tread_min_share`` × μ0
        speaks against that preset (factor ``flange_tread_evidence_factor``; §8.5)."""
        cfg = self.config
        level = flange_moment_level(self.vehicle, arr)
        mu0 = np.array([self.presets[c].mu0 for c in CONDITIONS])
        return np.where(level < cfg.flange_tread_min_share * mu0,
                        math.log(cfg.flange_tread_evidence_factor), 0.0)

    def _predicted_ratios(self, w: _WindowFits, arr: Mapping[str, np.ndarray],
                          speed: float, creep_scale: float = 1.0) -> dict[str, np.ndarray]:
        """Per channel, the slope ratio each preset predicts at the fit's creepages (§8.2), on
        a contact whose creep coefficients are ``creep_scale`` × the nominal ones: Polach's
        force depends on the creep coefficient through ε ∝ C s only, so that contact's force
        at s is the nominal one's at ``creep_scale`` × s, and its ratio to the nominal slope
        ``creep_scale`` × the nominal ratio there."""
        preds = {}
        for key, ch in w.fits.items():
            m = ch.mask
            pr = predicted_slope_ratios(creep_scale * arr["s_y"][m], creep_scale * arr["s_x"][m],
                                        self.vehicle, speed, self.presets,
                                        self.config.fit_intercept)
            preds[key] = creep_scale * np.array([pr[c][0 if key == "y" else 1]
                                                 for c in CONDITIONS])
        return preds

    def _flange_from_disagreement(self, w: _WindowFits, preds: dict[str, np.ndarray]) -> None:
        """Flange (c): the longitudinal channel alone favours a preset that cannot curve
        creep-only at this |a_nc|, the lateral alone one that can: the lateral force is the
        flange's, so the lateral fit is dropped."""
        if "x" not in w.fits or "y" not in w.fits:
            return
        log_prior = np.log(self._prior + 1e-300)
        bx = int(np.argmax(_ratio_loglik(w.fits, preds, ["x"]) + log_prior))
        by = int(np.argmax(_ratio_loglik(w.fits, preds, ["y"]) + log_prior))
        if w.limits_mps2[bx] < abs(w.cant_deficiency_mps2) <= w.limits_mps2[by]:
            w.flange = True
            del w.fits["y"]

    def _decide(self, w: _WindowFits, ll: np.ndarray, stamp: float, start: int,
                end: int, utilised_adhesion: float = math.nan) -> WindowResult:
        """Posterior ∝ prior × likelihood; the class is the most probable one."""
        bl = self.config.bin_length_m
        logp = ll + np.log(self._prior + 1e-300)
        logp -= logp.max()
        p = np.exp(logp) * (self._prior > 0)
        p /= p.sum()
        cls = int(np.argmax(p))
        probs = tuple(float(v) for v in p)
        reported, confidence = cls, probs[cls]
        dry_wet = probs[0] + probs[1]
        if cls in (0, 1) and probs[cls] < self.config.normal_min_dry_wet_share * dry_wet:
            reported, confidence = NORMAL_CODE, dry_wet  # Dry or Wet, which one undecided
        ry, rx = w.ratio_y, w.ratio_x
        st = AdhesionState(stamp, "track", end * bl, start * bl, reported, probs, True,
                           w.excitation, float(ry), float(rx), confidence, bool(w.flange))
        ratios = [r for r in (ry, rx) if math.isfinite(r)]
        return WindowResult(st, start, end, cls in LOW_CODES, min(ratios) if ratios else math.nan,
                            float(utilised_adhesion))


def window_speed_mps(arr: Mapping[str, np.ndarray]) -> float:
    """Mean speed over the window: chainage span over time span (NaN without a time span)."""
    dt = float(arr["t_last"].max() - arr["t_first"].min())
    dx = float(arr["x_last"].max() - arr["x_first"].min())
    return dx / dt if dt > 0 else math.nan


def _ratio_loglik(fits: Mapping[str, SlopeFit], preds: Mapping[str, np.ndarray],
                  keys) -> np.ndarray:
    """Σ over the channels ``keys`` of −½((r̂ − r^c)/σ)² per class."""
    ll = np.zeros(len(CONDITIONS))
    for k in keys:
        ch = fits[k]
        ll += -0.5 * ((ch.ratio - preds[k]) / ch.sigma) ** 2
    return ll

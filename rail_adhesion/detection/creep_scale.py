"""The vehicle's creep-coefficient scale identified on line (docs/detection.md §8.5 "The creep
coefficient identified on line").

At small creepage a lower creep coefficient and a lower adhesion (Polach's k_A) both lower the
creep slope, so one window cannot tell them apart; what does is persistence: the creep
coefficient is the vehicle's (the whole run), a low-adhesion patch tens to hundreds of metres.
The identifier keeps, over the last ``creep_scale_max_windows`` windows that qualify, the ratio
of the lateral slope fit r̂_y to the Dry preset's prediction at the same creepages (§8.2), and
takes its running median in log: a patch fills a minority of the baseline and moves a median
little. The estimate is bounded to the physical range ``creep_scale_min`` – ``creep_scale_max``
(measured Kalker coefficients of real contacts: 0.5–1.0 of the theory) and used only once
``creep_scale_min_windows`` windows are in and its standard error is under
``creep_scale_max_sigma``; before that the nominal coefficients hold (scale 1)."""

from __future__ import annotations

import bisect
import math
from collections import deque
from collections.abc import Mapping
from typing import NamedTuple

import numpy as np

from rail_adhesion.detection.bins import LL, NIS
from rail_adhesion.detection.evidence import (
    SlopeFit,
    SlopeSums,
    bank_covers,
    fit_slope,
    predicted_slope_ratios,
    response_evidence,
    response_misfit,
    response_stats,
    slope_fit_from_sums,
    slope_from_sums,
    stats_from_sums,
    wheelset_lateral_force_n,
)
from rail_adhesion.detection.settings import DetectorConfig
from rail_adhesion.detection.stats import segment_dots, segment_sums, segments_by_length
from rail_adhesion.physics.contact import AdhesionPreset

__all__ = ["MAD_TO_SIGMA", "MEDIAN_EFFICIENCY", "BankBaseline", "CreepScale",
           "CreepScaleIdentifier", "RunningMedian", "bank_pair_log_odds", "median_deviation",
           "part_window_values", "window_baseline",
           "window_log_ratio"]

MAD_TO_SIGMA = 1.4826      # σ of a normal sample from its median absolute deviation
MEDIAN_EFFICIENCY = 1.2533  # standard error of a median / that of a mean, normal sample (√(π/2))


class CreepScale(NamedTuple):
    """The identified scale: ``value`` (the one in use: 1 until ``used``), the bounded median
    ``estimate``, its standard error in log ``sigma_log``, the windows behind it."""

    value: float
    estimate: float
    sigma_log: float
    windows: int
    used: bool


NOMINAL = CreepScale(1.0, math.nan, math.nan, 0, False)


def window_log_ratio(cfg: DetectorConfig, vehicle, presets: Mapping[str, AdhesionPreset],
                     arr: Mapping[str, np.ndarray], speed_mps: float, cov_scale: float,
                     n_eff_scale: float, stats=None) -> float:
    """ln(r̂_y / r_y^Dry) of one window's covered bins, NaN when the window does not qualify:
    no flange (hint, the bank's misfit), a usable lateral fit (§8.2) whose RMS creepage is at
    most ``creep_scale_max_rms_creepage`` (the linear range: there the slope is the creep
    coefficient's, not the friction's), faster than ``response_min_speed_mps``. Independent
    of the scale itself: the measured fit and the nominal Dry prediction. ``stats``: the
    window's :func:`response_stats`, if already formed."""
    if not _fast_enough(cfg, speed_mps):
        return math.nan
    hint = arr["hint"]
    if hint.size == 0 or hint.mean() >= cfg.flange_window_fraction:
        return math.nan
    if response_misfit(cfg, response_stats(cfg, arr) if stats is None else stats):
        return math.nan
    mask = ~hint
    fit = fit_slope(cfg, arr["f_y"], arr["s_y"], -2.0 * vehicle.patch.f22_n, arr["var_f"],
                    cfg.slope_ratio_model_std_lateral, mask, cov_scale, n_eff_scale)
    if not _in_linear_range(cfg, fit):
        return math.nan
    dry = {"dry": presets["dry"]}
    pred = predicted_slope_ratios(arr["s_y"][mask], arr["s_x"][mask], vehicle, speed_mps, dry,
                                  cfg.fit_intercept)["dry"][0]
    return math.log(fit.ratio / pred) if pred > 0.0 else math.nan


def _fast_enough(cfg: DetectorConfig, speed_mps: float) -> bool:
    return speed_mps >= max(cfg.min_speed_mps, cfg.response_min_speed_mps)


def _in_linear_range(cfg: DetectorConfig, fit: SlopeFit | None) -> bool:
    """A usable lateral fit at most ``creep_scale_max_rms_creepage`` of RMS creepage."""
    return not (fit is None or not fit.ok
                or math.sqrt(fit.ms) > cfg.creep_scale_max_rms_creepage)


class RunningMedian:
    """The median and its standard error over the latest ``size`` finite values (a sorted copy
    kept beside the arrival order: O(size) per value, a few thousand at most; the median read
    from its middle, the spread (:func:`median_deviation`) once per new value)."""

    def __init__(self, size: int, independent: float) -> None:
        self.size, self.independent = size, independent
        self._recent: deque[float] = deque()
        self._sorted: list[float] = []
        self._result: tuple[float, float, float] | None = None  # of the values as they are

    def __len__(self) -> int:
        return len(self._sorted)

    def add(self, value: float) -> None:
        """One value (NaN: nothing to add)."""
        if not math.isfinite(value):
            return
        self._result = None
        self._recent.append(value)
        bisect.insort(self._sorted, value)
        if len(self._recent) > self.size:
            old = self._recent.popleft()
            del self._sorted[bisect.bisect_left(self._sorted, old)]

    def median(self) -> tuple[float, float, float]:
        """(median, its standard error, the values' spread): spread = 1.4826 MAD (a normal
        sample's σ), standard error = 1.2533 spread / √(independent values)."""
        if self._result is None:
            self._result = self._compute()
        return self._result

    def centre(self) -> float:
        """The median alone (NaN without values): the middle of the sorted values, numpy's
        median, the two middle ones' mean."""
        s = self._sorted
        n = len(s)
        if n == 0:
            return math.nan
        return s[n // 2] if n % 2 else (s[n // 2 - 1] + s[n // 2]) / 2.0

    def _compute(self) -> tuple[float, float, float]:
        s = self._sorted
        n = len(s)
        if n == 0:
            return math.nan, math.nan, math.nan
        centre = self.centre()
        spread = MAD_TO_SIGMA * median_deviation(s, centre)
        sigma = MEDIAN_EFFICIENCY * spread / math.sqrt(max(n * self.independent, 1.0))
        return centre, sigma, spread


def median_deviation(values: list[float], centre: float) -> float:
    """``np.median(np.abs(np.asarray(values) - centre))`` of sorted finite ``values``, read off
    the two sorted runs of deviations either side of ``centre`` in O(log n) (no array, no
    partition: the same elements, the same mean of the middle two)."""
    n = len(values)
    largest, second = _smallest_deviations(values, bisect.bisect_left(values, centre), centre,
                                           n // 2)
    return largest if n % 2 else (second + largest) / 2.0


def _smallest_deviations(values: list[float], split: int, centre: float, k: int
                         ) -> tuple[float, float]:
    """The k-th and (k − 1)-th smallest (from 0) |v − centre|: left of ``split`` the
    deviations centre − v rise going down, right of it v − centre rise going up
    (fl(a − b) = −fl(b − a), so both are numpy's |v − centre|); the k + 1 smallest take i from
    the left run, k + 1 − i from the right, i the least with left[i] ≥ right[k − i]; the two
    largest of them are the last one or two of either run."""
    n_left, n_right = split, len(values) - split
    lo, hi = max(0, k + 1 - n_right), min(k + 1, n_left)
    while lo < hi:
        i = (lo + hi) // 2
        if centre - values[split - 1 - i] < values[split + k - i] - centre:
            lo = i + 1
        else:
            hi = i
    j = k + 1 - lo

    def left(m):  # the m-th smallest deviation left of the split, −∞ before the run
        return centre - values[split - 1 - m] if m >= 0 else -math.inf

    def right(m):
        return values[split + m] - centre if m >= 0 else -math.inf

    if left(lo - 1) >= right(j - 1):
        return left(lo - 1), max(left(lo - 2), right(j - 1))
    return right(j - 1), max(left(lo - 1), right(j - 2))


def window_baseline(config: DetectorConfig) -> RunningMedian:
    """The running median over the latest ``creep_scale_max_windows`` windows' values;
    overlapping windows share their bins, so hop / length of them are independent."""
    return RunningMedian(config.creep_scale_max_windows,
                         min(1.0, config.window_hop_m / config.window_length_m))


class CreepScaleIdentifier:
    """Running median of the qualifying windows' ln(r̂_y / r_y^Dry) (module docstring)."""

    def __init__(self, config: DetectorConfig) -> None:
        self.config = config
        self._values = window_baseline(config)

    def add(self, log_ratio: float) -> None:
        """One window's log ratio (NaN: the window does not qualify)."""
        self._values.add(log_ratio)

    def estimate(self) -> CreepScale:
        """The scale to judge the next window with."""
        cfg = self.config
        n = len(self._values)
        if n == 0 or not cfg.creep_scale_identification:
            return NOMINAL
        centre, sigma, _ = self._values.median()
        bounded = min(max(math.exp(centre), cfg.creep_scale_min), cfg.creep_scale_max)
        used = n >= cfg.creep_scale_min_windows and sigma <= cfg.creep_scale_max_sigma
        return CreepScale(bounded if used else 1.0, bounded, sigma, n, used)


def bank_pair_log_odds(cfg: DetectorConfig, arr: Mapping[str, np.ndarray],
                       speed_mps: float, stats=None) -> float:
    """The response bank's tempered log-odds of {Low, Very Low} against {Dry, Wet} over one
    window's covered bins (the better hypothesis of each pair, as the detector reads them,
    §8.5), NaN where the bank gives no evidence."""
    if not _fast_enough(cfg, speed_mps):
        return math.nan
    return _pair_log_odds(cfg, response_stats(cfg, arr) if stats is None else stats)


def _pair_log_odds(cfg: DetectorConfig, stats) -> float:
    ev = response_evidence(cfg, stats)
    return math.nan if ev is None else float(max(ev[2], ev[3]) - ev[0])


class BankBaseline:
    """The response bank's persistent preference: the running median of its pair log-odds
    (:func:`bank_pair_log_odds`) over the latest ``creep_scale_max_windows`` windows. The bank's
    hypotheses are the nominal vehicle's creep coefficients; on a vehicle apart from them its
    odds shift on every window of the run, while a patch shifts them over tens to hundreds of
    metres. A median that favours {Low, Very Low} is the vehicle's, so it is taken off each
    window's odds (bounded to ``bank_baseline_max``; used after ``creep_scale_min_windows``
    windows; a median favouring {Dry, Wet} changes nothing). What is taken off is the median
    plus ``bank_baseline_spread`` × the odds' spread (1.4826 MAD): the windows of the vehicle
    scatter about its level, a patch's stand out of that scatter."""

    def __init__(self, config: DetectorConfig) -> None:
        self.config = config
        self._values = window_baseline(config)

    def add(self, log_odds: float) -> None:
        self._values.add(log_odds)

    def offset(self) -> float:
        """The log-odds to take off the next window's {Low, Very Low} pair (≥ 0)."""
        cfg = self.config
        if not cfg.bank_baseline_correction or len(self._values) < cfg.creep_scale_min_windows:
            return 0.0
        if not self._values.centre() > 0.0:  # the spread only when it matters
            return 0.0
        centre, _, spread = self._values.median()
        # the vehicle's level and its window-to-window scatter: a window is a patch's
        # evidence only beyond the run's own spread
        return min(centre + cfg.bank_baseline_spread * spread, cfg.bank_baseline_max)


# ---------------------------------------------------------------------------------------------
# Many windows at once


def part_window_values(cfg: DetectorConfig, vehicle, presets: Mapping[str, AdhesionPreset],
                       arr: Mapping[str, np.ndarray], pos: np.ndarray, offsets: np.ndarray,
                       speed_mps: np.ndarray, cov_scale: float, n_eff_scale: float
                       ) -> tuple[np.ndarray, np.ndarray]:
    """(:func:`window_log_ratio`, :func:`bank_pair_log_odds`) of many windows, bit for bit
    (tests/test_creep_scale.py): window w's covered bins are ``arr``'s bins
    ``pos[offsets[w]:offsets[w + 1]]``, its speed ``speed_mps[w]``. Each window's sums are
    numpy's of that window alone (:func:`~rail_adhesion.detection.stats.segment_sums`,
    ``segment_dots``), the Dry preset's forces are formed for every window in one call, the
    scalar steps are the readable form's own functions."""
    nw = speed_mps.size
    cols = {k: np.asarray(arr[k])[pos] for k in ("n", "n_bank", "t_first", "t_last", "hint",
                                                  "f_y", "s_y", "s_x", "var_f", *LL, *NIS)}
    groups = segments_by_length(offsets)
    stats = _part_response_stats(cfg, cols, offsets, groups, nw)
    fast = [_fast_enough(cfg, v) for v in speed_mps.tolist()]
    log_odds = np.array([_pair_log_odds(cfg, st) if ok else math.nan
                         for ok, st in zip(fast, stats, strict=True)])
    hinted = segment_sums(cols["hint"].astype(float), groups, nw) / np.diff(offsets)
    lateral = np.array([ok and hinted[w] < cfg.flange_window_fraction
                        and not response_misfit(cfg, stats[w]) for w, ok in enumerate(fast)],
                       dtype=bool)
    log_ratio = np.full(nw, math.nan)
    if lateral.any():
        log_ratio[lateral] = _part_log_ratios(cfg, vehicle, presets["dry"], cols, offsets,
                                              lateral, speed_mps, cov_scale, n_eff_scale)
    return log_ratio, log_odds


def _part_response_stats(cfg: DetectorConfig, cols, offsets, groups, nw: int) -> list:
    """:func:`response_stats` of each window (None where it gives none)."""
    if not cfg.use_response_bank:
        return [None] * nw
    n = segment_sums(cols["n"], groups, nw).tolist()
    n_bank = segment_sums(cols["n_bank"], groups, nw).tolist()
    span = (np.maximum.reduceat(cols["t_last"], offsets[:-1])
            - np.minimum.reduceat(cols["t_first"], offsets[:-1])).tolist()
    sums = segment_sums(np.array([cols[k] for k in (*LL, *NIS)]), groups, nw)
    return [stats_from_sums(cfg, n[w], n_bank[w], span[w], sums[:4, w].copy(), sums[4:, w])
            if bank_covers(cfg, n[w], n_bank[w]) else None for w in range(nw)]


def _part_log_ratios(cfg: DetectorConfig, vehicle, dry: AdhesionPreset, cols, offsets,
                     lateral: np.ndarray, speed_mps: np.ndarray, cov_scale: float,
                     n_eff_scale: float) -> np.ndarray:
    """:func:`window_log_ratio` of the ``lateral`` windows (no flange, fast enough) over their
    bins off the flange hint: the lateral fit's sums, then the Dry prediction's slope."""
    keep = np.repeat(lateral, np.diff(offsets)) & ~cols["hint"]
    idx = np.flatnonzero(keep)
    n = segment_sums(keep.astype(float), segments_by_length(offsets), lateral.size)[lateral]
    n = n.astype(np.int64)
    sub = np.concatenate([np.zeros(1, np.int64), np.cumsum(n)])
    groups = segments_by_length(sub)
    f, s, var = cols["f_y"][idx], cols["s_y"][idx], cols["var_f"][idx]
    fits = _part_lateral_fits(cfg, vehicle, f, s, var, n, groups, cov_scale, n_eff_scale)
    sc = s - np.repeat(_means(s, groups, n), n) if cfg.fit_intercept else s
    force = wheelset_lateral_force_n(s, cols["s_x"][idx], vehicle,
                                     np.repeat(speed_mps[lateral], n), {"dry": dry})[0]
    if cfg.fit_intercept:
        force = force - np.repeat(_means(force, groups, n), n)
    fs = segment_dots(force, sc, groups, n.size).tolist()
    sxx = segment_dots(sc, sc, groups, n.size).tolist()
    out = np.full(n.size, math.nan)
    for j, fit in enumerate(fits):
        if fit is None or sxx[j] <= 0.0:
            continue
        pred = -(fs[j] / sxx[j]) / (2.0 * vehicle.patch.f22_n)
        out[j] = math.log(fit.ratio / pred) if pred > 0.0 else math.nan
    return out


def _means(values: np.ndarray, groups, n: np.ndarray) -> np.ndarray:
    """``values.mean()`` of each segment (non-empty)."""
    return segment_sums(values, groups, n.size) / np.maximum(n, 1)


def _part_lateral_fits(cfg: DetectorConfig, vehicle, f, s, var, n, groups, cov_scale: float,
                       n_eff_scale: float) -> list[SlopeFit | None]:
    """:func:`fit_slope` of the lateral channel per window where :func:`_in_linear_range`
    holds, else None."""
    k = n.size
    ms = (segment_sums(s * s, groups, k) / np.maximum(n, 1)).tolist()
    fc, sc = f, s
    if cfg.fit_intercept:
        fc, sc = f - np.repeat(_means(f, groups, n), n), s - np.repeat(_means(s, groups, n), n)
    sxx = segment_dots(sc, sc, groups, k).tolist()
    sff = segment_dots(fc, fc, groups, k).tolist()
    fs = segment_dots(fc, sc, groups, k).tolist()
    fitted = [n[j] >= cfg.min_bins_per_fit and math.sqrt(ms[j]) >= cfg.min_rms_creepage
              and sxx[j] > 0.0 for j in range(k)]
    slope = [slope_from_sums(sxx[j], sff[j], fs[j]) if fitted[j] else (0.0, 0.0)
             for j in range(k)]
    resid = fc - np.repeat([b for b, _ in slope], n) * sc
    res_ss = segment_dots(resid, resid, groups, k).tolist()
    nan = np.isnan(var)
    has_var = segment_sums(np.isfinite(var).astype(float), groups, k) > 0
    var_mean = (segment_sums(np.where(nan, 0.0, var), groups, k)
                / np.maximum(n - segment_sums(nan.astype(float), groups, k), 1)).tolist()
    noise = _noise_sums(cfg, s, groups, n)
    fits: list[SlopeFit | None] = []
    for j in range(k):
        fit = None
        if fitted[j]:
            sums = SlopeSums(int(n[j]), ms[j], slope[j][0], sxx[j], slope[j][1], res_ss[j],
                             var_mean[j] * cov_scale if has_var[j] else 0.0, noise[j])
            fit = slope_fit_from_sums(cfg, sums, -2.0 * vehicle.patch.f22_n,
                                      cfg.slope_ratio_model_std_lateral, n_eff_scale)
        fits.append(fit if _in_linear_range(cfg, fit) else None)
    return fits


def _noise_sums(cfg: DetectorConfig, s: np.ndarray, groups, n: np.ndarray) -> list[float]:
    """The creepage noise's Σ of :func:`fit_slope` per window (NaN when not corrected)."""
    out = np.full(n.size, math.nan if not cfg.creepage_noise_correction else math.inf)
    if cfg.creepage_noise_correction:
        d2 = np.diff(s) ** 2
        for w, idx in groups:
            length = idx.shape[1]
            if length > 2:
                out[w] = 0.5 * (np.add.reduce(d2[idx[:, :-1]], axis=-1) / (length - 1)) * length
    return out.tolist()

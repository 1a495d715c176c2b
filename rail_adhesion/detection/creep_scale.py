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

from rail_adhesion.detection.evidence import (
    fit_slope,
    predicted_slope_ratios,
    response_evidence,
    response_misfit,
    response_stats,
)
from rail_adhesion.detection.settings import DetectorConfig
from rail_adhesion.physics.contact import AdhesionPreset

__all__ = ["MAD_TO_SIGMA", "MEDIAN_EFFICIENCY", "BankBaseline", "CreepScale",
           "CreepScaleIdentifier", "RunningMedian", "bank_pair_log_odds", "window_baseline",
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
    if not speed_mps >= max(cfg.min_speed_mps, cfg.response_min_speed_mps):
        return math.nan
    hint = arr["hint"]
    if hint.size == 0 or hint.mean() >= cfg.flange_window_fraction:
        return math.nan
    if response_misfit(cfg, response_stats(cfg, arr) if stats is None else stats):
        return math.nan
    mask = ~hint
    fit = fit_slope(cfg, arr["f_y"], arr["s_y"], -2.0 * vehicle.patch.f22_n, arr["var_f"],
                    cfg.slope_ratio_model_std_lateral, mask, cov_scale, n_eff_scale)
    if fit is None or not fit.ok or math.sqrt(fit.ms) > cfg.creep_scale_max_rms_creepage:
        return math.nan
    dry = {"dry": presets["dry"]}
    pred = predicted_slope_ratios(arr["s_y"][mask], arr["s_x"][mask], vehicle, speed_mps, dry,
                                  cfg.fit_intercept)["dry"][0]
    return math.log(fit.ratio / pred) if pred > 0.0 else math.nan


class RunningMedian:
    """The median and its standard error over the latest ``size`` finite values (a sorted copy
    kept beside the arrival order: O(size) per value, a few thousand at most; the median read
    from its middle, the spread computed once per new value)."""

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

    def _compute(self) -> tuple[float, float, float]:
        s = self._sorted
        n = len(s)
        if n == 0:
            return math.nan, math.nan, math.nan
        # the middle of the sorted values: numpy's median, the two middle ones' mean
        centre = s[n // 2] if n % 2 else (s[n // 2 - 1] + s[n // 2]) / 2.0
        spread = MAD_TO_SIGMA * float(np.median(np.abs(np.asarray(s) - centre)))
        sigma = MEDIAN_EFFICIENCY * spread / math.sqrt(max(n * self.independent, 1.0))
        return centre, sigma, spread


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
    if not speed_mps >= max(cfg.min_speed_mps, cfg.response_min_speed_mps):
        return math.nan
    ev = response_evidence(cfg, response_stats(cfg, arr) if stats is None else stats)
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
        centre, _, spread = self._values.median()
        if not centre > 0.0:
            return 0.0
        # the vehicle's level and its window-to-window scatter: a window is a patch's
        # evidence only beyond the run's own spread
        return min(centre + cfg.bank_baseline_spread * spread, cfg.bank_baseline_max)

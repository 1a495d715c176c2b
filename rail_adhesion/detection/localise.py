"""Where inside a window adhesion changes (docs/detection.md §9.2 localisation): the start and end
of
an event, from the response bank's evidence per bin or, without it, a two-slope change point
of the slope fits; the window midpoint when neither finds a significant change."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping

import numpy as np

from rail_adhesion.detection.outputs import WindowResult
from rail_adhesion.detection.settings import DetectorConfig
from rail_adhesion.detection.stats import mean, prefix_sse

__all__ = ["ChangePointLocaliser"]


class ChangePointLocaliser:
    """Chainage of the adhesion change inside a window, over its bins plus half a window
    either side (``bin_arrays(start, end)``: bin means; ``bank_usable(arr)``: whether the
    response bank gives evidence there)."""

    def __init__(self, config: DetectorConfig,
                 bin_arrays: Callable[[int, int], dict[str, np.ndarray]],
                 bank_usable: Callable[[Mapping[str, np.ndarray]], bool]) -> None:
        self.config, self._bin_arrays, self._bank_usable = config, bin_arrays, bank_usable

    def locate(self, win: WindowResult, edge: str) -> float:
        """Chainage of the adhesion change inside ``win`` (``edge``: "start" or "end" of an
        event): the response bank's split when it covers the bins, else the two-slope change
        point, else the window's fallback point (:meth:`_fallback`)."""
        cfg = self.config
        mid = self._fallback(win, edge)
        if not cfg.localise_change_point:
            return mid
        half = cfg.window_bins // 2
        arr = self._bin_arrays(win.start_bin - half, win.end_bin + half)
        if arr["n"].size >= 2 and self._bank_usable(arr):
            return self._response_split(arr, edge)
        split = self._slope_change(arr, win)
        return mid if split is None else split

    def _fallback(self, win: WindowResult, edge: str) -> float:
        """Where the change is put without a significant split: ``localise_fallback_fraction``
        of the window from its leading edge (its start for an event's start, its end for the
        event's end; 0.5 = the midpoint). A window turns low only once the patch covers
        nearly all of it, so the change lies near that edge rather than at the middle."""
        x0, x1 = win.state.window_start_m, win.state.chainage_m
        f = self.config.localise_fallback_fraction
        return x0 + f * (x1 - x0) if edge == "start" else x1 - f * (x1 - x0)

    def _response_split(self, arr: Mapping[str, np.ndarray], edge: str) -> float:
        """Change point of the response-bank evidence (maximum-likelihood split): with d_i =
        the bin's log-likelihood of {Low, Very Low} over {Dry, Wet}, the start of a patch is
        the split k maximising Σ_{i≥k} d_i − Σ_{i<k} d_i over the window's bins ± half a
        window (the end: the mirror)."""
        d = np.maximum(arr["ll_2"], arr["ll_3"]) - np.maximum(arr["ll_0"], arr["ll_1"])
        sign = 1.0 if edge == "start" else -1.0
        # score(k) = Σ_{i≥k} d_i − Σ_{i<k} d_i = total − 2 prefix_k (start edge)
        prefix = np.concatenate([[0.0], np.cumsum(d)])
        score = sign * (prefix[-1] - 2.0 * prefix)
        # over the window ± half a window (the first/last low window may start up to a hop
        # after the true edge)
        best = int(np.argmax(score))
        return self._split_chainage(arr["index"], best)

    def _slope_change(self, arr: Mapping[str, np.ndarray], win: WindowResult) -> float | None:
        """Two-slope change point: for each split the lateral and longitudinal channels are
        fitted separately on each side; the split minimising the summed, variance-normalised
        SSE wins if it improves on one slope by ``change_point_min_gain`` (a χ²-like gain);
        None otherwise."""
        cfg = self.config
        ok = np.isfinite(arr["s_y"]) & np.isfinite(arr["f_y"]) & np.isfinite(arr["m_z"]) \
            & np.isfinite(arr["s_x"])
        idx = arr["index"][ok]
        if idx.size < 2 * cfg.change_point_min_bins:
            return None
        pairs = [(arr["m_z"][ok], arr["s_x"][ok])]
        if not win.state.flange_contact:
            pairs.append((np.where(arr["hint"][ok], 0.0, arr["f_y"][ok]),
                          np.where(arr["hint"][ok], 0.0, arr["s_y"][ok])))
        total, base = self._split_sse(pairs, idx.size)
        m = cfg.change_point_min_bins
        cand = np.arange(idx.size + 1)
        lo_c = np.searchsorted(idx, win.start_bin)
        hi_c = np.searchsorted(idx, win.end_bin)
        valid = (cand >= m) & (cand <= idx.size - m) & (cand >= lo_c) & (cand <= hi_c)
        if not valid.any() or base == 0.0:
            return None
        best = int(cand[valid][np.argmin(total[valid])])
        if base - total[best] < cfg.change_point_min_gain:
            return None
        return self._split_chainage(idx, best)

    def _split_sse(self, pairs, n: int) -> tuple[np.ndarray, float]:
        """Variance-normalised SSE of two slopes split at k = 0..n, summed over the excited
        channels, and of one slope over all n bins."""
        cfg = self.config
        total = np.zeros(n + 1)
        base = 0.0
        for f, s in pairs:
            if math.sqrt(mean(s * s)) < cfg.min_rms_creepage:
                continue
            sse_l = prefix_sse(f, s, cfg.fit_intercept)
            sse_r = prefix_sse(f[::-1], s[::-1], cfg.fit_intercept)[::-1]
            sse_all = sse_l[-1]
            split = sse_l + sse_r
            scale = max(float(split.min()) / max(n - 2, 1), 1e-30)
            total += split / scale
            base += sse_all / scale
        return total, base

    def _split_chainage(self, index: np.ndarray, k: int) -> float:
        """Chainage of the split before bin position ``k`` (after the last bin for k = n)."""
        bl = self.config.bin_length_m
        return float(index[k] * bl) if k < index.size else float((index[-1] + 1) * bl)

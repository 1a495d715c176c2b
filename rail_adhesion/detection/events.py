"""Low-adhesion events from the window results (docs/detection.md §8.5, §9.2):
``open_after_windows``
consecutive low windows open an event (if it is at least ``min_event_length_m`` long), each
further low window updates it, ``close_after_windows`` consecutive windows that are not low
close it (hysteresis); start and end are localised inside the first and last low window."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from rail_adhesion.detection.outputs import (
    EVENT_CLOSED,
    EVENT_OPEN,
    EVENT_UPDATE,
    AdhesionEvent,
    WindowResult,
)
from rail_adhesion.detection.settings import DetectorConfig
from rail_adhesion.physics.contact import CONDITION_CODES

__all__ = ["EventTracker"]


@dataclass
class _OpenEvent:
    event_id: int
    start_m: float
    end_m: float
    windows: list[WindowResult]
    last_low: WindowResult = field(init=False)

    def __post_init__(self) -> None:
        self.last_low = self.windows[-1]


class EventTracker:
    """The event state machine; ``localise(window, edge)`` gives the chainage of the change
    inside a window, ``track.latlon`` the event's ends on the map."""

    def __init__(self, config: DetectorConfig, track,
                 localise: Callable[[WindowResult, str], float]) -> None:
        self.config, self.track, self._localise = config, track, localise
        self._next_id = 1
        self._open: _OpenEvent | None = None
        self._run: list[WindowResult] = []  # consecutive low windows (before opening)
        self._not_low = 0

    def add(self, res: WindowResult) -> list[AdhesionEvent]:
        """The event messages one more window makes due."""
        if self._open is None:
            return self._maybe_open(res)
        ev = self._open
        if res.low:
            self._not_low = 0
            ev.windows.append(res)
            ev.last_low = res
            ev.end_m = res.state.chainage_m
            return [self._message(EVENT_UPDATE, res.state.stamp_s)]
        self._not_low += 1
        if self._not_low >= self.config.close_after_windows:
            return [self._close(res.state.stamp_s)]
        return []

    def finish(self) -> list[AdhesionEvent]:
        """End of run: close an open event (stamped with its last low window)."""
        out = [self._close()] if self._open is not None else []
        self._run = []
        return out

    def _maybe_open(self, res: WindowResult) -> list[AdhesionEvent]:
        cfg = self.config
        if not res.low:
            self._run = []
            return []
        self._run.append(res)
        if len(self._run) < cfg.open_after_windows:
            return []
        if _median_utilised(self._run) > cfg.low_max_utilised_adhesion:
            return []  # a force no Low contact carries: wait for more windows
        start = self._localise(self._run[0], "start")
        end = self._run[-1].state.chainage_m
        if end - start < cfg.min_event_length_m:
            return []
        self._open = _OpenEvent(self._next_id, start, end, list(self._run))
        self._next_id += 1
        self._run = []
        self._not_low = 0
        return [self._message(EVENT_OPEN, res.state.stamp_s)]

    def _close(self, stamp_s: float | None = None) -> AdhesionEvent:
        ev = self._open
        assert ev is not None
        end = self._localise(ev.last_low, "end")
        # a change point before the start cannot be the end: keep the evidence end instead
        ev.end_m = end if end > ev.start_m else ev.last_low.state.chainage_m
        stamp = stamp_s if stamp_s is not None else ev.last_low.state.stamp_s
        msg = self._message(EVENT_CLOSED, stamp)
        self._open = None
        self._not_low = 0
        return msg

    def _message(self, status: int, stamp_s: float) -> AdhesionEvent:
        ev = self._open
        assert ev is not None
        wins = ev.windows
        worst = self._worst_condition(wins)
        same = [w.state.probabilities[worst] for w in wins if w.state.condition == worst]
        low_p = [w.state.probabilities[2] + w.state.probabilities[3] for w in wins]
        conf = float(np.mean(same)) if same else float(np.mean(low_p))
        ratios = [w.min_ratio for w in wins if math.isfinite(w.min_ratio)]
        lat0, lon0 = self.track.latlon(ev.start_m)
        lat1, lon1 = self.track.latlon(ev.end_m)
        return AdhesionEvent(float(stamp_s), "map", ev.event_id, status, worst,
                             float(ev.start_m), float(ev.end_m), float(lat0), float(lon0),
                             float(lat1), float(lon1), conf,
                             float(min(ratios)) if ratios else math.nan)

    def _worst_condition(self, wins: list[WindowResult]) -> int:
        """Low or Very Low for the whole event. With at least utilised_adhesion_min_windows
        windows without flange contact: VERY_LOW when the median of their utilised adhesion
        F/Q is at most very_low_max_utilised_adhesion (0: this rule off), the level of the
        force itself, which the errors of the estimated creepages do not move (§8.5 "Low or
        Very Low for an event"). Else, with windows in flange contact: VERY_LOW when the
        median of their tread moment level (median |M̂_z|/(2a Q) of each window's bins) is
        at most very_low_max_flange_moment_level (0: off; §8.5 "Low or Very Low in flange
        contact"). Otherwise the worst condition *sustained*: VERY_LOW only if
        worst_condition_min_windows consecutive windows said so, each with at least
        worst_condition_min_probability (a window at the Low/Very Low boundary does not make
        the event Very Low, as one low window does not make an event). Before all of these,
        with braking_slide_condition and at least worst_condition_min_windows windows decided
        with braking evidence in which the WSP acted: the sustained rule over those windows
        (the sliding force splits Low from Very Low, §8.6)."""
        cfg = self.config
        vl = CONDITION_CODES["very_low"]
        slide = [w for w in wins if w.braking_slide]
        if cfg.braking_slide_condition and len(slide) >= cfg.worst_condition_min_windows:
            # under a braking slide the sliding force splits Low from Very Low (§8.6)
            return self._sustained(slide)
        if cfg.very_low_max_utilised_adhesion > 0.0 and sum(
                math.isfinite(w.utilised_adhesion) for w in wins) >= \
                cfg.utilised_adhesion_min_windows:
            level = _median_utilised(wins)
            return vl if level <= cfg.very_low_max_utilised_adhesion else CONDITION_CODES["low"]
        flange = [w.flange_moment_level for w in wins if math.isfinite(w.flange_moment_level)]
        if cfg.very_low_max_flange_moment_level > 0.0 and flange:
            level = float(np.median(flange))
            return vl if level <= cfg.very_low_max_flange_moment_level else CONDITION_CODES["low"]
        return self._sustained(wins)

    def _sustained(self, wins: list[WindowResult]) -> int:
        """VERY_LOW if worst_condition_min_windows consecutive windows said so, each with at
        least worst_condition_min_probability; else LOW."""
        cfg = self.config
        vl = CONDITION_CODES["very_low"]
        run = longest = 0
        for w in wins:
            hit = (w.state.condition == vl
                   and w.state.probabilities[vl] >= cfg.worst_condition_min_probability)
            run = run + 1 if hit else 0
            longest = max(longest, run)
        return vl if longest >= cfg.worst_condition_min_windows else CONDITION_CODES["low"]


def _median_utilised(wins: list[WindowResult]) -> float:
    """Median utilised adhesion F/Q of the windows without flange contact (NaN without one)."""
    util = [w.utilised_adhesion for w in wins if math.isfinite(w.utilised_adhesion)]
    return float(np.median(util)) if util else math.nan

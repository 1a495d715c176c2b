"""The event's Low / Very Low under a braking slide (docs/detection.md §8.6, config/detector.yaml
``braking_slide_condition``): windows decided with braking evidence in which the WSP acted
carry the sliding force's split, which the event takes before the utilised adhesion."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.detection.braking import BRAKING_FIELDS, BrakingEvidence
from rail_adhesion.detection.detector import load_detector_config
from rail_adhesion.detection.events import EventTracker
from rail_adhesion.detection.outputs import AdhesionState, WindowResult
from rail_adhesion.detection.settings import detector_config_from_dict
from rail_adhesion.physics.contact import CONDITION_CODES, PAPER_PRESETS
from rail_adhesion.physics.vehicle import load_vehicle

LOW, VERY_LOW = CONDITION_CODES["low"], CONDITION_CODES["very_low"]


class _Track:
    def latlon(self, chainage_m):
        return 0.0, 0.0


def _window(k: int, cls: int, utilised: float, slide: bool) -> WindowResult:
    probs = [0.0, 0.0, 0.03, 0.97] if cls == VERY_LOW else [0.0, 0.0, 0.97, 0.03]
    st = AdhesionState(float(k), "track", 20.0 + 5.0 * k, 5.0 * k, cls, tuple(probs), True,
                       1e-6, math.nan, 0.3, 0.97, False)
    return WindowResult(st, 5 * k, 5 * k + 20, True, 0.3, utilised, braking_slide=slide)


def _event_condition(windows, **changes) -> int:
    cfg = dataclasses.replace(load_detector_config(), very_low_max_utilised_adhesion=0.012,
                              worst_condition_min_windows=3, **changes)
    tracker = EventTracker(cfg, _Track(), lambda w, edge: w.state.window_start_m)
    out = [m for w in windows for m in tracker.add(w)] + tracker.finish()
    assert out, "the windows open an event"
    return out[-1].condition


def test_slide_windows_split_low_from_very_low_before_the_force_level():
    # every window says Very Low under a slide; their lateral force level (0.02 Q) is above
    # the 0.012 Q split, which alone would make the event Low
    wins = [_window(k, VERY_LOW, 0.02, True) for k in range(5)]
    assert _event_condition(wins) == VERY_LOW
    assert _event_condition(wins, braking_slide_condition=False) == LOW
    # and the other way: the slide says Low, the force level (0.004 Q) Very Low
    wins = [_window(k, LOW, 0.004, True) for k in range(5)]
    assert _event_condition(wins) == LOW
    assert _event_condition(wins, braking_slide_condition=False) == VERY_LOW


def test_too_few_slide_windows_leave_it_to_the_force_level():
    # two slide windows of five (fewer than worst_condition_min_windows = 3)
    wins = [_window(k, VERY_LOW, 0.02, k >= 3) for k in range(5)]
    assert _event_condition(wins) == LOW


def _bins(evidence: BrakingEvidence, n_all: float, n: float, n_wsp: float) -> None:
    # 20 one-metre bins of 10 samples each: 6 kN per sample, creepage 8e-4, 25 m/s
    row = dict(n_all=n_all, n=n, f=6000.0 * n, s=8e-4 * n, v=25.0 * n, n_wsp=n_wsp,
               d=6000.0 * n)
    evidence.extend(np.arange(20), np.tile([row[k] for k in BRAKING_FIELDS], (20, 1)))


@pytest.mark.parametrize("n, n_wsp, expected", [
    (10.0, 1.0, True),    # every sample braking, the WSP in some: a slide window
    (10.0, 0.0, False),   # braking without WSP: a held brake
    (7.0, 7.0, False),    # 70 % of the samples brake, under braking_min_fraction (0.8)
])
def test_slide_window_is_braking_evidence_with_wsp(n, n_wsp, expected):
    evidence = BrakingEvidence(load_detector_config(), load_vehicle(), PAPER_PRESETS)
    _bins(evidence, 10.0, n, n_wsp)
    assert evidence.slide(0, 20) is expected
    assert (evidence.loglik(0, 20) is not None) is (n >= 8.0)


def test_bad_braking_slide_condition_is_refused_naming_the_key():
    d = load_yaml(default_config_dir() / "detector.yaml")
    d["detector"]["ros__parameters"]["braking_slide_condition"] = "sometimes"
    with pytest.raises(ConfigError, match="braking_slide_condition"):
        detector_config_from_dict(d)

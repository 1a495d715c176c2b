"""The event's Low / Very Low call from the utilised adhesion F/Q of its windows
(rail_adhesion.detection.events, docs/detection.md §8.5 "Low or Very Low for an event")."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rail_adhesion.detection.bins import LL, NIS
from rail_adhesion.detection.classify import WindowClassifier
from rail_adhesion.detection.detector import Detector, load_detector_config
from rail_adhesion.detection.events import EventTracker
from rail_adhesion.detection.outputs import AdhesionState, WindowResult
from rail_adhesion.physics.contact import CONDITION_CODES
from rail_adhesion.physics.vehicle import load_vehicle

LOW, VERY_LOW = CONDITION_CODES["low"], CONDITION_CODES["very_low"]


class _Track:
    def latlon(self, chainage_m):
        return 0.0, 0.0


def _window(k: int, cls: int, p_cls: float, utilised: float, flange: bool) -> WindowResult:
    probs = [0.0, 0.0, 0.0, 0.0]
    probs[cls] = p_cls
    probs[LOW if cls == VERY_LOW else VERY_LOW] = 1.0 - p_cls
    st = AdhesionState(float(k), "track", 20.0 + 5.0 * k, 5.0 * k, cls, tuple(probs), True,
                       1e-6, math.nan, 0.3, p_cls, flange)
    return WindowResult(st, 5 * k, 5 * k + 20, True, 0.3, utilised)


def _event_condition(cfg, windows) -> int:
    tracker = EventTracker(cfg, _Track(), lambda w, edge: w.state.window_start_m)
    out = [m for w in windows for m in tracker.add(w)] + tracker.finish()
    assert out, "the windows open an event"
    return out[-1].condition


def _cfg(**changes):
    return dataclasses.replace(load_detector_config(), **changes)


@pytest.mark.parametrize("utilised, expected", [(0.004, VERY_LOW), (0.02, LOW)])
def test_force_level_decides_against_the_windows_classes(utilised, expected):
    """Windows all called the other class with certainty: the median force level alone
    decides (0.004 Q is below a 0.01 Q split, 0.02 Q above it)."""
    cls = LOW if expected == VERY_LOW else VERY_LOW
    wins = [_window(k, cls, 1.0, utilised, False) for k in range(6)]
    assert _event_condition(_cfg(very_low_max_utilised_adhesion=0.01), wins) == expected


def test_median_not_one_window():
    """One window far above the split does not make a Very Low event Low."""
    util = [0.004, 0.005, 0.2, 0.006, 0.005]
    wins = [_window(k, LOW, 0.6, u, False) for k, u in enumerate(util)]
    assert _event_condition(_cfg(very_low_max_utilised_adhesion=0.01), wins) == VERY_LOW


def test_flange_windows_fall_back_to_the_sustained_rule():
    """Every window in flange contact (no utilised adhesion): the consecutive-windows rule
    decides, as with the force rule off."""
    wins = [_window(k, VERY_LOW, 0.9, math.nan, True) for k in range(5)]
    assert _event_condition(_cfg(very_low_max_utilised_adhesion=0.01), wins) == VERY_LOW
    wins = [_window(k, VERY_LOW, 0.9, math.nan, True) if k % 2 else
            _window(k, LOW, 0.9, math.nan, True) for k in range(6)]
    assert _event_condition(_cfg(very_low_max_utilised_adhesion=0.01), wins) == LOW
    too_few = _cfg(very_low_max_utilised_adhesion=0.01, utilised_adhesion_min_windows=3)
    wins = [_window(k, VERY_LOW, 0.9, 0.02 if k < 2 else math.nan, False) for k in range(5)]
    assert _event_condition(too_few, wins) == VERY_LOW


def test_rule_off_keeps_the_sustained_rule():
    wins = [_window(k, LOW, 0.9, 0.001, False) for k in range(5)]
    assert _event_condition(_cfg(very_low_max_utilised_adhesion=0.0), wins) == LOW


def test_utilised_adhesion_is_the_wheel_force_over_the_load():
    """A window of constant forces: F/Q = |(M_z/(2a), F_y/2)| / Q by hand, and NaN in
    flange contact."""
    vehicle = load_vehicle()
    cfg = load_detector_config()
    a, q = vehicle.half_contact_spacing_m, vehicle.wheel_load_n
    fx, fy = 0.003 * q, 0.004 * q  # per wheel: |F| = 0.005 Q
    n = cfg.window_bins
    rng = np.random.default_rng(3)
    # creepage against the force, at a slope ratio of 0.4 (a Low-like slope): a usable fit
    s_y = -2.0 * fy / (0.8 * vehicle.patch.f22_n) * (1.0 + 0.1 * rng.standard_normal(n))
    arr = {"index": np.arange(n), "n": np.full(n, 10.0), "t_first": np.arange(n) * 0.05,
           "t_last": np.arange(n) * 0.05 + 0.04, "x_first": np.arange(n) * 1.0,
           "x_last": np.arange(n) * 1.0 + 0.9, "f_y": np.full(n, 2.0 * fy),
           "m_z": np.full(n, 2.0 * a * fx), "s_y": s_y, "s_x": np.full(n, 1e-5),
           "var_f": np.full(n, 1.0), "var_m": np.full(n, 1.0), "hint": np.zeros(n, bool),
           "n_bank": np.zeros(n)}
    for key in (*LL, *NIS):
        arr[key] = np.zeros(n)

    class Straight:
        def curvature(self, x):
            return np.zeros_like(np.asarray(x, float))

        def cant_deficiency_mps2(self, x, v, g):
            return np.zeros_like(np.asarray(x, float))

    det = Detector(vehicle, Straight(), cfg)
    clf = WindowClassifier(cfg, vehicle, Straight(), det.presets)
    res = clf.classify(arr, 0, n)
    assert res.state.excitation_ok
    assert res.utilised_adhesion == pytest.approx(0.005, rel=1e-9)
    arr["hint"] = np.ones(n, bool)
    assert math.isnan(clf.classify(arr, 0, n).utilised_adhesion)


def _events(cfg, windows) -> list:
    tracker = EventTracker(cfg, _Track(), lambda w, edge: w.state.window_start_m)
    return [m for w in windows for m in tracker.add(w)] + tracker.finish()


@pytest.mark.parametrize("utilised, opens", [(0.05, False), (0.02, True), (math.nan, True)])
def test_no_event_on_a_force_no_low_contact_carries(utilised, opens):
    """Low windows whose median F/Q (0.05) is above a 0.035 limit open no event; at 0.02,
    or all in flange contact (NaN), they do."""
    cfg = _cfg(low_max_utilised_adhesion=0.035)
    wins = [_window(k, LOW, 0.9, utilised, not math.isfinite(utilised)) for k in range(6)]
    assert bool(_events(cfg, wins)) is opens
    assert _events(_cfg(low_max_utilised_adhesion=1.0), wins)  # 1 = off


def test_event_opens_once_the_median_falls():
    """Two high windows first, then low ones: the event opens when the median of the run
    comes under the limit, not before."""
    cfg = _cfg(low_max_utilised_adhesion=0.035)
    util = [0.05, 0.05, 0.02, 0.02, 0.02, 0.02]
    wins = [_window(k, LOW, 0.9, u, False) for k, u in enumerate(util)]
    tracker = EventTracker(cfg, _Track(), lambda w, edge: w.state.window_start_m)
    opened = [k for k, w in enumerate(wins) if tracker.add(w)]
    # runs: [.05 .05 .02] median .05, [.05 .05 .02 .02] median .035 (not above): opens at 3
    assert opened[0] == 3

"""Low or Very Low in flange contact: the tread's moment level of a window (median
|M̂_z|/(2a Q) of its bins, rail_adhesion.detection.flange_level) and the event's call from it
(rail_adhesion.detection.events, docs/detection.md §8.5 "Low or Very Low in flange contact")."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rail_adhesion.detection.detector import load_detector_config
from rail_adhesion.detection.events import EventTracker
from rail_adhesion.detection.flange_level import flange_moment_level
from rail_adhesion.detection.outputs import AdhesionState, WindowResult
from rail_adhesion.physics.contact import CONDITION_CODES
from rail_adhesion.physics.vehicle import load_vehicle

LOW, VERY_LOW = CONDITION_CODES["low"], CONDITION_CODES["very_low"]


class _Track:
    def latlon(self, chainage_m):
        return 0.0, 0.0


def _cfg(**changes):
    return dataclasses.replace(load_detector_config(), **changes)


def _window(k: int, cls: int, level: float, utilised: float = math.nan,
            flange: bool = True) -> WindowResult:
    probs = [0.0, 0.0, 0.0, 0.0]
    probs[cls] = 0.9
    probs[LOW if cls == VERY_LOW else VERY_LOW] = 0.1
    st = AdhesionState(float(k), "track", 20.0 + 5.0 * k, 5.0 * k, cls, tuple(probs), True,
                       1e-6, math.nan, 0.3, 0.9, flange)
    return WindowResult(st, 5 * k, 5 * k + 20, True, 0.3, utilised, level)


def _event_condition(cfg, windows) -> int:
    tracker = EventTracker(cfg, _Track(), lambda w, edge: w.state.window_start_m)
    out = [m for w in windows for m in tracker.add(w)] + tracker.finish()
    assert out, "the windows open an event"
    return out[-1].condition


def test_level_is_the_median_tread_moment_between_impacts():
    """20 bins: 14 at the tread's moment 2a·0.004 Q (either sign), 6 flange impacts at
    2a·0.2 Q: the median reads the tread, 0.004 by hand; the mean would be 0.0628."""
    vehicle = load_vehicle()
    a, q = vehicle.half_contact_spacing_m, vehicle.wheel_load_n
    tread = 2.0 * a * 0.004 * q
    m_z = np.array([tread, -tread] * 7 + [2.0 * a * 0.2 * q] * 6)
    np.random.default_rng(5).shuffle(m_z)
    assert flange_moment_level(vehicle, {"m_z": m_z}) == pytest.approx(0.004, rel=1e-12)
    assert np.mean(np.abs(m_z)) / (2.0 * a * q) == pytest.approx(0.0628, rel=1e-12)
    assert math.isnan(flange_moment_level(vehicle, {"m_z": np.zeros(0)}))


@pytest.mark.parametrize("level, expected", [(0.004, VERY_LOW), (0.02, LOW)])
def test_flange_event_called_from_the_tread_level(level, expected):
    """Every window in flange contact and called the other class: the level decides
    (0.004 below a 0.01 split, 0.02 above it)."""
    cls = LOW if expected == VERY_LOW else VERY_LOW
    wins = [_window(k, cls, level) for k in range(6)]
    assert _event_condition(_cfg(very_low_max_flange_moment_level=0.01), wins) == expected


def test_median_over_the_windows():
    """One window's swing (an impact-rich window at 0.05) does not make a Very Low event
    Low: median of 0.004, 0.005, 0.05, 0.006, 0.005 is 0.005."""
    wins = [_window(k, LOW, lv) for k, lv in enumerate([0.004, 0.005, 0.05, 0.006, 0.005])]
    assert _event_condition(_cfg(very_low_max_flange_moment_level=0.01), wins) == VERY_LOW


def test_windows_outside_the_flange_decide_first():
    """An event with a window outside flange contact keeps the utilised-adhesion rule: its
    F/Q 0.004 (below 0.012) says Very Low, the flange windows' level 0.02 would say Low."""
    wins = [_window(k, LOW, 0.02) for k in range(4)]
    wins.append(_window(4, LOW, math.nan, utilised=0.004, flange=False))
    cfg = _cfg(very_low_max_flange_moment_level=0.01, very_low_max_utilised_adhesion=0.012)
    assert _event_condition(cfg, wins) == VERY_LOW


def test_rule_off_keeps_the_consecutive_windows_rule():
    """0 turns the rule off: five windows called Low stay Low whatever their level."""
    wins = [_window(k, LOW, 0.001) for k in range(5)]
    assert _event_condition(_cfg(very_low_max_flange_moment_level=0.0), wins) == LOW
    assert _event_condition(_cfg(very_low_max_flange_moment_level=0.01), wins) == VERY_LOW


@pytest.mark.parametrize("level, expected", [(0.004, VERY_LOW), (0.02, LOW)])
def test_detector_calls_a_bouncing_flange_patch_from_its_tread_level(level, expected):
    """The flange case of tests/test_detector.py (a Low-like patch of a curve above its
    creep-only limit: F̂_y = −m a_nc, creep plus flange; the same creepages) with a wheelset
    bouncing between the flanges: |M̂_z| = 2a·level·Q of alternating sign each metre, and every
    fourth metre an impact at 2a·0.05 Q. The median of a window's bins reads the tread level,
    so the event is Very Low at 0.004 (below the 0.0085 split) and Low at 0.02; every window
    is the same with the rule off (0), which leaves the consecutive-windows rule: Low."""
    from test_detector import SPEED, curve_track, patch_map, synthetic  # the shared stream

    from rail_adhesion.detection.detector import detect_batch

    vehicle = load_vehicle()
    track = curve_track()
    t, x, f_y, m_z, s_y, s_x = synthetic(vehicle, track, patch_map(500.0, 600.0, "low"))[:6]
    inside = (x >= 500.0) & (x < 600.0)
    a, q = vehicle.half_contact_spacing_m, vehicle.wheel_load_n
    curve = np.asarray(track.curvature(x)) * 800.0
    s_x = np.where(inside, -1.3e-3 * curve, s_x)
    s_y = np.where(inside, 2.1e-4 * curve, s_y)
    metre = np.floor(x).astype(int)
    bouncing = np.where(metre % 2 == 0, 1.0, -1.0) * 2.0 * a * level * q
    bouncing = np.where(metre % 4 == 0, 2.0 * a * 0.05 * q, bouncing)
    m_z = np.where(inside, bouncing, m_z)
    a_nc = np.asarray(track.cant_deficiency_mps2(x, SPEED))
    f_y = np.where(inside, -vehicle.total_mass_kg * a_nc, f_y)
    outs = {}
    for split in (0.0085, 0.0):
        # the stream has no response bank, so the packaged hard-flange evidence (the bank's
        # misfit) cannot open the event: the curve's flange contact counts for Low as it did
        # before that rule (flange_evidence_factor 0.3); this test is about the event's call
        cfg = _cfg(very_low_max_flange_moment_level=split, flange_evidence_factor=0.3)
        outs[split] = detect_batch(vehicle, track, cfg, t, x, f_y, m_z, s_y, s_x,
                                   flange_hint=inside)
    closed = {k: [o for o in out if not isinstance(o, AdhesionState) and o.status == 2]
              for k, out in outs.items()}
    assert len(closed[0.0085]) == 1 and abs(closed[0.0085][0].start_chainage_m - 500.0) <= 15.0
    assert closed[0.0085][0].condition == expected
    assert closed[0.0][0].condition == LOW
    windows = {k: [o for o in out if isinstance(o, AdhesionState)] for k, out in outs.items()}
    assert windows[0.0085] == windows[0.0]
    assert all(w.flange_contact for w in windows[0.0] if 505.0 <= w.window_start_m
               and w.chainage_m <= 595.0)

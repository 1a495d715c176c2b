"""The tread moment level as evidence in flange-contact windows and the event edge without a
change point (docs/detection.md "Detection apart from the model: the tread on the flange and
the event edge"; config/detector.yaml ``flange_tread_min_share``,
``flange_tread_evidence_factor``, ``localise_fallback_fraction``).

Hand-built windows of constant |M_z|: the tread moment level |M_z|/(2a Q) is known by hand, and
so is which preset's ``flange_tread_min_share`` × μ0 (Dry 0.55, Wet 0.3, Low 0.06, Very Low
0.03) it falls under."""

from __future__ import annotations

import copy
import dataclasses

import pytest
from curve_bins import curve_bins

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.detection.bins import BinStore
from rail_adhesion.detection.classify import WindowClassifier
from rail_adhesion.detection.detector import load_detector_config
from rail_adhesion.detection.localise import ChangePointLocaliser
from rail_adhesion.detection.outputs import WindowResult
from rail_adhesion.detection.settings import detector_config_from_dict
from rail_adhesion.physics.contact import preset_family
from rail_adhesion.physics.track import Section, Track
from rail_adhesion.physics.vehicle import load_vehicle

VEHICLE = load_vehicle()
PRESETS = preset_family("paper")
SPEED_MPS = 30.0


def _flange_bins(level: float, best_nis: float = 100.0, length_m: int = 40,
                 lateral_over_q: float = 0.0) -> BinStore:
    """1 m bins in a curve: no creepage (no slope fit), |M_z|/(2a Q) = ``level`` in every bin,
    a bank whose four hypotheses misfit equally (mean NIS ``best_nis`` > 10 × 5 dof: flange
    contact; < 60 × 5: touched, not hard), F_y/2 = ``lateral_over_q`` × Q in every bin."""
    return curve_bins(VEHICLE, SPEED_MPS, level, best_nis, length_m, lateral_over_q)


def _config(**changes):
    base = dict(hard_flange_nis_ratio=60.0, hard_flange_evidence_factor=0.3,
                flange_friction_allowance=0.05, flange_evidence_factor=1.0,
                saturation_margin=0.1, prior_probabilities=(0.25, 0.25, 0.25, 0.25),
                flange_tread_min_share=0.033, flange_tread_evidence_factor=0.3,
                hard_flange_tread_limit=False)
    base.update(changes)
    return dataclasses.replace(load_detector_config(), **base)


@pytest.mark.parametrize("level, changes, expected", [
    # under Wet's 0.033 x 0.3 = 0.0099 and Dry's 0.033 x 0.55 = 0.01815, over Low's 0.00198:
    # Dry and Wet x 0.3
    (0.005, {}, (0.3 / 2.6, 0.3 / 2.6, 1.0 / 2.6, 1.0 / 2.6)),
    (0.015, {}, (0.3 / 3.3, 1.0 / 3.3, 1.0 / 3.3, 1.0 / 3.3)),   # under Dry's bound only
    (0.03, {}, (0.25, 0.25, 0.25, 0.25)),   # over every bound, under Very Low's 0.033 limit
    (0.001, {}, (0.3 / 1.9, 0.3 / 1.9, 0.3 / 1.9, 1.0 / 1.9)),   # under Low's 0.00198 too
    (0.005, {"flange_tread_min_share": 0.0}, (0.25, 0.25, 0.25, 0.25)),   # the rule off
    (0.005, {"flange_tread_evidence_factor": 1.0}, (0.25, 0.25, 0.25, 0.25)),
])
def test_tread_level_in_a_touched_flange_window(level, changes, expected):
    """A flange-contact window in a curve touched in steady curving (no hard-flange factor,
    ``flange_evidence_factor`` 1, every level under the friction limits): its posterior by hand
    from the tread level alone (uniform prior)."""
    track = Track([Section("curve", 100.0, radius_m=600.0, cant_mm=150.0, direction="right")])
    classifier = WindowClassifier(_config(**changes), VEHICLE, track, PRESETS)
    res = classifier.classify(_flange_bins(level).arrays(10, 30), 10, 30)
    assert res.state.flange_contact
    assert res.state.probabilities == pytest.approx(expected, abs=1e-3)


def test_tread_level_needs_flange_contact():
    """The same bins with a bank that fits (NIS 2 per dof): not flange contact, the tread
    level is no evidence; the bank's equal log-likelihoods leave the prior."""
    track = Track([Section("curve", 100.0, radius_m=600.0, cant_mm=150.0, direction="right")])
    classifier = WindowClassifier(_config(), VEHICLE, track, PRESETS)
    res = classifier.classify(_flange_bins(0.005, best_nis=10.0).arrays(10, 30), 10, 30)
    assert not res.state.flange_contact
    assert res.state.probabilities == pytest.approx((0.25,) * 4, abs=1e-3)


@pytest.mark.parametrize("fraction, start_m, end_m", [(0.0, 100.0, 120.0), (0.5, 110.0, 110.0),
                                                      (0.25, 105.0, 115.0)])
def test_fallback_point_from_the_leading_edge(fraction, start_m, end_m):
    """The window [100, 120) m without a change point: an event's start at ``fraction`` × 20 m
    after the window's start, its end as far before the window's end."""
    cfg = dataclasses.replace(load_detector_config(), localise_change_point=False,
                              localise_fallback_fraction=fraction)
    loc = ChangePointLocaliser(cfg, lambda a, b: {}, lambda arr: False)
    win = WindowResult.unknown(1.0, 100, 120, 1.0)
    assert loc.locate(win, "start") == pytest.approx(start_m)
    assert loc.locate(win, "end") == pytest.approx(end_m)


@pytest.mark.parametrize("key, value", [("flange_tread_min_share", -0.1),
                                        ("flange_tread_min_share", 1.5),
                                        ("flange_tread_evidence_factor", 0.0),
                                        ("localise_fallback_fraction", 1.2),
                                        ("hard_flange_tread_limit", 0.5)])
def test_settings_validated_at_load(key, value):
    data = copy.deepcopy(load_yaml(default_config_dir() / "detector.yaml"))
    data["detector"]["ros__parameters"][key] = value
    with pytest.raises(ConfigError, match=key):
        detector_config_from_dict(data)


@pytest.mark.parametrize("lateral_over_q, tread_limit, expected", [
    # |(0.02, 0.08)| = 0.0825 Q > Low's 0.066 Q: Low and Very Low excluded; Dry, Wet x 0.3 alike
    (0.08, True, (0.5, 0.5, 0.0, 0.0)),
    # |(0.02, 0.05)| = 0.0539 Q: under Low's limit, over Very Low's 0.033 Q
    (0.05, True, (0.3 / 1.6, 0.3 / 1.6, 1.0 / 1.6, 0.0)),
    # the check off: |M_z|/2a = 0.02 Q alone is under every limit, Dry and Wet x 0.3
    (0.08, False, (0.3 / 2.6, 0.3 / 2.6, 1.0 / 2.6, 1.0 / 2.6)),
])
def test_hard_flange_tread_limit_on_the_median_wheel_force(lateral_over_q, tread_limit, expected):
    """A hard flange-contact window (NIS 400 > 60 × 5 dof) in a curve with |M_z|/(2a Q) = 0.02
    (over every tread-level bound, under every friction limit with the flange allowance) and a
    steady F_y/2 in every bin: with ``hard_flange_tread_limit`` the median wheel force
    |(M_z/2a, F_y/2)| is checked against μ0 Q (1 + 0.1); its posterior by hand."""
    track = Track([Section("curve", 100.0, radius_m=600.0, cant_mm=150.0, direction="right")])
    cfg = _config(hard_flange_tread_limit=tread_limit)
    classifier = WindowClassifier(cfg, VEHICLE, track, PRESETS)
    bins = _flange_bins(0.02, best_nis=400.0, lateral_over_q=lateral_over_q)
    res = classifier.classify(bins.arrays(10, 30), 10, 30)
    assert res.state.flange_contact
    assert res.state.probabilities == pytest.approx(expected, abs=1e-3)

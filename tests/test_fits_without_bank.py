"""The slope fits where the response bank gives no evidence, and the bank's minimum speed
(docs/detection.md "False alarms without the response bank"; config/detector.yaml
``fit_pair_weight_without_bank``, ``response_min_speed_mps``).

Hand-built windows: the fits' split between {Dry, Wet} and {Low, Very Low} is scaled by the
weight while the split inside each pair is kept (log-odds known from the weight alone); a bank
favouring Low by a known log-likelihood gives the posterior 1/(1 + 3 e^(-w L)) at or above the
minimum speed and nothing below it, where its misfit still marks flange contact."""

from __future__ import annotations

import copy
import dataclasses
import math

import numpy as np
import pytest

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.detection.bins import BinStore
from rail_adhesion.detection.classify import WindowClassifier
from rail_adhesion.detection.evidence import fits_without_bank
from rail_adhesion.detection.outputs import UNKNOWN_CODE
from rail_adhesion.detection.settings import detector_config_from_dict, load_detector_config
from rail_adhesion.physics.contact import preset_family
from rail_adhesion.physics.track import Section, Track
from rail_adhesion.physics.vehicle import load_vehicle

VEHICLE = load_vehicle()
PRESETS = preset_family("paper")
TRACK = Track([Section("straight", 200.0)])
BINS = 20  # one 20 m window
SAMPLES = 12.0  # per bin


@pytest.mark.parametrize("weight, expected", [
    (1.0, [-100.0, -95.0, 0.0, -20.0]),          # as the fits say
    (0.0, [-5.0, 0.0, 0.0, -20.0]),              # inside the pairs only
    (0.05, [-5.0 - 4.75, -4.75, 0.0, -20.0]),    # the pairs' gap of 95 counts 4.75
])
def test_pair_split_is_weighted_and_the_split_inside_each_pair_kept(weight, expected):
    got = fits_without_bank(np.array([-100.0, -95.0, 0.0, -20.0]), weight)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


def _bins(speed_mps: float, lateral_ratio: float = 0.0, bank_low_ll: float = 0.0,
          nis: float = 2.0, bank: bool = True) -> BinStore:
    """1 m bins on straight track at ``speed_mps``: lateral creepage 2e-4 (1 + 0.5 sin) with
    F_y = −2 ``lateral_ratio`` f22 s_y (0: no force, no creepage); bank log-likelihood sums
    (0, 0, ``bank_low_ll``, 0) per bin and mean NIS ``nis`` per hypothesis."""
    x = np.arange(BINS) + 0.5
    n = SAMPLES * np.ones(BINS)
    s_y = (2e-4 * (1.0 + 0.5 * np.sin(x / 3.0))) if lateral_ratio > 0 else 0.0 * x
    f_y = -2.0 * lateral_ratio * VEHICLE.patch.f22_n * s_y
    cols = {"n": n, "t_first": (x - 0.45) / speed_mps, "t_last": (x + 0.45) / speed_mps,
            "x_first": x - 0.45, "x_last": x + 0.45, "f_y": f_y * n, "m_z": 0.0 * n,
            "s_y": s_y * n, "s_x": 0.0 * n, "var_f": 1e4 * n, "var_m": 2e4 * n, "n_var": n,
            "n_hint": n, "n_hint_true": 0.0 * n, "n_bank": n if bank else 0.0 * n,
            "index": np.arange(BINS)}
    for j in range(4):
        cols[f"ll_{j}"] = (bank_low_ll if j == 2 else 0.0) * np.ones(BINS) * bank
        cols[f"nis_{j}"] = nis * n * bank
    store = BinStore()
    store.set_columns(cols)
    store.final = BINS - 1
    return store


def _classify(store: BinStore, **changes):
    cfg = dataclasses.replace(load_detector_config(), prior_probabilities=(0.25,) * 4,
                              **changes)
    classifier = WindowClassifier(cfg, VEHICLE, TRACK, PRESETS)
    return classifier.classify(store.arrays(0, BINS), 0, BINS).state


def test_without_the_bank_the_fits_pair_log_odds_scale_with_the_weight():
    # a lateral slope at half Dry's: the fits favour {Low, Very Low}; no bank, no friction limit
    store = _bins(25.0, lateral_ratio=0.5, bank=False)
    full = _classify(store, fit_pair_weight_without_bank=1.0, saturation_check=False)
    part = _classify(store, fit_pair_weight_without_bank=0.25, saturation_check=False)
    p1, p2 = np.array(full.probabilities), np.array(part.probabilities)
    assert math.isfinite(full.slope_ratio_lateral)
    # inside each pair: unchanged
    assert math.log(p2[0] / p2[1]) == pytest.approx(math.log(p1[0] / p1[1]), abs=1e-9)
    assert math.log(p2[2] / p2[3]) == pytest.approx(math.log(p1[2] / p1[3]), abs=1e-9)
    # between the pairs' best: a quarter of the log-odds
    odds1 = math.log(max(p1[2:]) / max(p1[:2]))
    odds2 = math.log(max(p2[2:]) / max(p2[:2]))
    assert odds1 > 1.0
    assert odds2 == pytest.approx(0.25 * odds1, rel=1e-9)


@pytest.mark.parametrize("speed_mps", [15.0, 20.0])
def test_the_bank_decides_at_or_above_the_minimum_speed(speed_mps):
    low_ll = 1.0  # per bin: the window's Low hypothesis ahead by 20 x 1 before tempering
    state = _classify(_bins(speed_mps, bank_low_ll=low_ll), response_min_speed_mps=15.0)
    # tempering: sample interval / 0.1 s, the interval = span / (samples - 1)
    span_s = (BINS - 0.1) / speed_mps
    weight = span_s / (BINS * SAMPLES - 1.0) / 0.1
    p_low = 1.0 / (1.0 + 3.0 * math.exp(-weight * BINS * low_ll))
    assert state.probabilities[2] == pytest.approx(p_low, rel=1e-6)
    assert state.condition == 2


def test_below_the_minimum_speed_the_bank_gives_no_evidence():
    state = _classify(_bins(14.0, bank_low_ll=50.0), response_min_speed_mps=15.0)
    assert state.condition == UNKNOWN_CODE  # nothing else in the window
    assert _classify(_bins(14.0, bank_low_ll=50.0), response_min_speed_mps=0.0).condition == 2


def test_below_the_minimum_speed_the_banks_misfit_still_marks_flange_contact():
    # mean NIS 100 > response_flange_nis_ratio (10) x 5 dof
    state = _classify(_bins(14.0, nis=100.0), response_min_speed_mps=15.0)
    assert state.flange_contact


@pytest.mark.parametrize("key, value", [("fit_pair_weight_without_bank", 1.5),
                                        ("fit_pair_weight_without_bank", -0.1),
                                        ("response_min_speed_mps", -1.0)])
def test_bad_settings_name_the_key(key, value):
    raw = copy.deepcopy(load_yaml(default_config_dir() / "detector.yaml"))
    raw["detector"]["ros__parameters"][key] = value
    with pytest.raises(ConfigError, match=key):
        detector_config_from_dict(raw)

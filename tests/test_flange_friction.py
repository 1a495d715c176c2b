"""The friction limit in flange-contact windows (docs/detection.md "Detection under mismatch:
the flange windows"; config/detector.yaml ``flange_friction_allowance``).

Hand-built windows of constant forces: the wheel force the check reads is known by hand
(|M_z|/2a in flange contact, |(M_z/2a, F_y/2)| outside it), and so is which preset's
μ0 Q (1 + margin) (+ the allowance × Q in flange contact) it exceeds."""

from __future__ import annotations

import copy
import dataclasses

import numpy as np
import pytest
from curve_bins import curve_bins

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.detection.bins import BinStore
from rail_adhesion.detection.classify import WindowClassifier
from rail_adhesion.detection.detector import load_detector_config
from rail_adhesion.detection.evidence import friction_limit_loglik, hard_flange
from rail_adhesion.detection.settings import detector_config_from_dict
from rail_adhesion.physics.contact import CONDITIONS, preset_family
from rail_adhesion.physics.track import Section, Track
from rail_adhesion.physics.vehicle import load_vehicle

VEHICLE = load_vehicle()
PRESETS = preset_family("paper")


def _window(wheel_over_q: float, n: int = 20) -> dict[str, np.ndarray]:
    """Bins whose wheel force is ``wheel_over_q`` × Q from M_z alone (F_y = 0)."""
    q, a = VEHICLE.wheel_load_n, VEHICLE.half_contact_spacing_m
    return {"m_z": np.full(n, wheel_over_q * q * 2.0 * a), "f_y": np.zeros(n),
            "var_m": np.full(n, 1.0)}


def _excluded(cfg, wheel_over_q: float, flange: bool) -> set[str]:
    ll = friction_limit_loglik(cfg, VEHICLE, PRESETS, _window(wheel_over_q), flange, 1.0, 1.0,
                               hard_flange=flange)
    return {c for c, v in zip(CONDITIONS, ll, strict=True) if v < np.log(1e-3)}


@pytest.mark.parametrize("allowance, excluded", [(0.0, {"low", "very_low"}),
                                                 (0.05, {"very_low"}), (0.1, set())])
def test_allowance_moves_the_limit_in_flange_contact_only(allowance, excluded):
    """0.09 Q of |M_z|/2a: above Low's 0.06 × 1.1 = 0.066 Q and Very Low's 0.033 Q. With
    0.05 Q allowed for the flange's moment, Low's limit is 0.116 Q (kept), Very Low's 0.083 Q
    (still excluded); with 0.1 Q both are kept. Outside the flange nothing moves."""
    cfg = dataclasses.replace(load_detector_config(), saturation_margin=0.1,
                              flange_friction_allowance=allowance,
                              hard_flange_tread_limit=False)  # the allowance alone
    assert {PRESETS[c].mu0 for c in ("low", "very_low")} == {0.06, 0.03}
    assert _excluded(cfg, 0.09, flange=True) == excluded
    assert _excluded(cfg, 0.09, flange=False) == {"low", "very_low"}
    assert _excluded(cfg, 0.02, flange=True) == set()


def test_allowance_is_validated_at_load():
    data = copy.deepcopy(load_yaml(default_config_dir() / "detector.yaml"))
    data["detector"]["ros__parameters"]["flange_friction_allowance"] = -0.1
    with pytest.raises(ConfigError, match="flange_friction_allowance"):
        detector_config_from_dict(data)


def _stats(best_nis: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Response-bank statistics of a window whose best hypothesis has mean NIS ``best_nis``."""
    return np.zeros(4), np.array([best_nis * 2.0, best_nis, best_nis * 3.0, best_nis * 4.0]), 0.02


@pytest.mark.parametrize("best_nis, hard", [(250.0, False), (350.0, True)])
def test_hard_flange_by_the_best_hypothesis_misfit(best_nis, hard):
    """Hard flange contact: the *best* hypothesis' mean NIS above ratio × 5 dof (60 × 5 =
    300); the other hypotheses' larger NIS do not count."""
    cfg = dataclasses.replace(load_detector_config(), hard_flange_nis_ratio=60.0)
    assert hard_flange(cfg, _stats(best_nis)) is hard
    assert hard_flange(cfg, None) is False  # no bank over the window: never hard


def test_hard_flange_ratio_not_below_the_flange_ratio():
    data = copy.deepcopy(load_yaml(default_config_dir() / "detector.yaml"))
    params = data["detector"]["ros__parameters"]
    params["hard_flange_nis_ratio"] = params["response_flange_nis_ratio"] / 2.0
    with pytest.raises(ConfigError, match="hard_flange_nis_ratio"):
        detector_config_from_dict(data)


def _curve_bins(best_nis: float, wheel_over_q: float, length_m: int = 40) -> BinStore:
    """1 m bins of a window in a curve: no creepage (no slope fit), |M_z|/2a = ``wheel_over_q``
    × Q in every bin, a bank whose four hypotheses fit equally badly (mean NIS ``best_nis``,
    equal log-likelihoods)."""
    return curve_bins(VEHICLE, SPEED_MPS, wheel_over_q, best_nis, length_m)


SPEED_MPS = 30.0


@pytest.mark.parametrize("best_nis, wheel_over_q, expected", [
    (400.0, 0.09, (0.3 / 1.6, 0.3 / 1.6, 1.0 / 1.6, 0.0)),  # hard: Dry, Wet × 0.3; Very Low
    #                                                          over its limit
    (100.0, 0.09, (0.5, 0.5, 0.0, 0.0)),         # touched: no flange evidence; Low and Very Low
    (400.0, 0.02, (0.3 / 2.6, 0.3 / 2.6, 1.0 / 2.6, 1.0 / 2.6))])  # hard, under every limit
def test_hard_flange_window_in_a_curve(best_nis, wheel_over_q, expected):
    """A flange-contact window in a curve (the bank misfits: NIS 100 or 400 > 10 × 5 dof)
    with no slope fit: its posterior by hand (uniform prior). Hard (400 > 60 × 5): Dry and
    Wet × 0.3, the limits with 0.05 Q for the flange: Low's 0.116 Q holds 0.09 Q, Very Low's
    0.083 Q not.
    Touched (100): the limits without the allowance exclude both (0.066, 0.033 Q < 0.09 Q),
    and the curve's flange contact is no evidence (flange_evidence_factor 1)."""
    cfg = dataclasses.replace(load_detector_config(), hard_flange_nis_ratio=60.0,
                              hard_flange_evidence_factor=0.3, flange_friction_allowance=0.05,
                              flange_evidence_factor=1.0, saturation_margin=0.1,
                              prior_probabilities=(0.25, 0.25, 0.25, 0.25),
                              hard_flange_tread_limit=False)  # tests/test_flange_tread.py
    track = Track([Section("curve", 100.0, radius_m=600.0, cant_mm=150.0, direction="right")])
    classifier = WindowClassifier(cfg, VEHICLE, track, PRESETS)
    res = classifier.classify(_curve_bins(best_nis, wheel_over_q).arrays(10, 30), 10, 30)
    assert res.state.flange_contact
    assert res.state.probabilities == pytest.approx(expected, abs=1e-3)

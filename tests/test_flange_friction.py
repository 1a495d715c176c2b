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

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.detection.detector import load_detector_config
from rail_adhesion.detection.evidence import friction_limit_loglik, hard_flange
from rail_adhesion.detection.settings import detector_config_from_dict
from rail_adhesion.physics.contact import CONDITIONS, preset_family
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
                              flange_friction_allowance=allowance)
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

"""NORMAL (Dry or Wet, undecided; §8.3): a window whose Dry and Wet probabilities are close is
reported NORMAL with the per-condition probabilities kept; a clear one keeps its class."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rail_adhesion.detection.classify import WindowClassifier, _WindowFits
from rail_adhesion.detection.outputs import NORMAL_CODE
from rail_adhesion.detection.settings import load_detector_config


def _decide(log_likelihood):
    config = load_detector_config()
    clf = WindowClassifier(config, None, None, {})
    fits = _WindowFits({}, False, 1e-6, 0.0, np.zeros(4), None)
    return clf._decide(fits, np.array(log_likelihood, float), 1.0, 0, 10).state, config


def test_close_dry_and_wet_is_normal_with_the_probabilities_kept():
    # P(Dry) : P(Wet) = e^0.2 : 1 ≈ 0.55 : 0.45 of their sum, Low and Very Low far behind
    state, config = _decide([0.2, 0.0, -30.0, -30.0])
    assert config.normal_min_dry_wet_share > 0.55
    assert state.condition == NORMAL_CODE
    p = state.probabilities
    assert p[0] / (p[0] + p[1]) == pytest.approx(math.exp(0.2) / (1 + math.exp(0.2)))
    assert sum(p) == pytest.approx(1.0)
    assert state.confidence == pytest.approx(p[0] + p[1])


def test_a_clear_dry_window_stays_dry_and_low_is_never_normal():
    state, _ = _decide([5.0, 0.0, -30.0, -30.0])  # Dry share 1/(1 + e^-5) ≈ 0.993
    assert state.condition == 0
    state, _ = _decide([-30.0, -30.0, 0.0, -0.1])  # Low and Very Low close: still Low
    assert state.condition == 2

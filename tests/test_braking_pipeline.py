"""A stop and a restart with the longitudinal channel active (the reference speed calibrated
while cruising first): no NaN where a number is defined, no false alarm on Dry, and the
braking windows' evidence on the Dry/Wet side (physics.md §4.6, detection.md §8.6)."""

from __future__ import annotations

import numpy as np
import pytest

from rail_adhesion.config import default_config_dir
from rail_adhesion.detection.outputs import AdhesionState
from rail_adhesion.scenario.loader import scenario_from_dict

SCENARIO = {
    "name": "cruise_stop_and_go", "seed": 8,
    # 8 s cruising at 25 m/s, 1.0 m/s² to a stop at 512.5 m, 4 s standing, 0.84 m/s² to 20 m/s
    "speed_profile": [{"chainage_m": 0, "speed_mps": 25}, {"chainage_m": 200, "speed_mps": 25},
                      {"chainage_m": 512.5, "speed_mps": 0, "dwell_s": 4},
                      {"chainage_m": 750, "speed_mps": 20}],
    "track": {"sections": [{"kind": "straight", "length_m": 820}],
              "irregularity": {"kind": "psd", "level": "low"}},
    "sensors": {"rate_hz": 200, "noise_scale": 1.0},
}


@pytest.fixture(scope="module")
def result():
    from rail_adhesion.pipeline.engine import run_offline

    return run_offline(scenario_from_dict(SCENARIO, default_config_dir() / "scenarios"))


def test_stop_and_restart_with_the_braking_channel_no_nan_no_false_alarm(result):
    est, truth = result.estimates, result.simulation.truth
    assert np.isfinite(est.lateral_force_n).all() and np.isfinite(est.state).all()
    lon = est.longitudinal
    assert lon is not None and lon.shape == (len(est), 6)
    # the truth at the estimates' stamps (no estimate before the filter has its first input)
    k = np.searchsorted(np.round(np.asarray(truth.t_s) * 1e9).astype(np.int64), est.t_ns)
    moving = np.asarray(truth.speed_mps)[k] >= 1.0
    calibrated = np.asarray(truth.t_s)[k] >= 2.5  # 2 s of cruising averaged
    assert np.isfinite(lon[moving & calibrated, :4]).all()  # speed, accel, force, creepage
    assert np.isfinite(lon[:, 4]).all()  # the demand is always there
    assert result.events == []
    # the braking windows (the demand at 11.4 kN, above braking_min_demand_n) say Dry or Wet
    brake = [s for s in result.detections if isinstance(s, AdhesionState)
             and 260.0 <= s.window_start_m and s.chainage_m <= 480.0]
    assert len(brake) >= 20
    assert all(s.probabilities[0] + s.probabilities[1] > 0.9 for s in brake)

"""Cold start (docs/estimator.md §7.13): which estimates may be judged, and a run that starts
in a curve at 55 m/s — no Low call in its first metres, the forces within their accuracy from
the stated distance on."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import rail_adhesion.pipeline.stages as stages
from rail_adhesion.config import ConfigError
from rail_adhesion.detection.outputs import AdhesionEvent, AdhesionState
from rail_adhesion.estimation.start_up import (
    StartUpConfig,
    StartUpValidity,
    load_start_up_config,
)
from rail_adhesion.pipeline.engine import detect, estimate, simulate
from rail_adhesion.scenario.loader import scenario_from_dict

CONFIG = Path(__file__).resolve().parents[1] / "config"
LOW, VERY_LOW = 2, 3  # AdhesionState.condition


def test_settling_counts_from_the_start_and_from_a_restart_not_from_a_reset():
    v = StartUpValidity(StartUpConfig(settle_m=50.0), zeroes=True)
    x = np.arange(0.0, 300.0, 1.0) + 7.0
    reset = np.zeros(x.size, bool)
    reset[120] = True  # a divergence reset at 127 m: the filter re-converges in ≈ 0.1 s
    expected = x >= 57.0
    np.testing.assert_array_equal(v.many(x, reset, np.zeros(x.size, bool)), expected)
    # one estimate at a time, and in two parts, give the same
    one = StartUpValidity(StartUpConfig(settle_m=50.0), zeroes=True)
    assert [one.one(a, b, False) for a, b in zip(x, reset, strict=True)] == expected.tolist()
    parts = StartUpValidity(StartUpConfig(settle_m=50.0), zeroes=True)
    both = np.concatenate([parts.many(x[:100], reset[:100], np.zeros(100, bool)),
                           parts.many(x[100:], reset[100:], np.zeros(x.size - 100, bool))])
    np.testing.assert_array_equal(both, expected)
    parts.restart()  # the stream restarts (a time jump): the settling starts again
    np.testing.assert_array_equal(parts.many(x, reset, np.zeros(x.size, bool)), x >= 57.0)


def test_calibration_is_required_only_when_asked_and_when_something_is_zeroed():
    x, reset = np.arange(100.0), np.zeros(100, bool)
    calibrated = x >= 80.0
    strict = StartUpValidity(StartUpConfig(settle_m=10.0, require_calibration=True), True)
    np.testing.assert_array_equal(strict.many(x, reset, calibrated), x >= 80.0)
    nothing_zeroed = StartUpValidity(StartUpConfig(10.0, True), zeroes=False)
    np.testing.assert_array_equal(nothing_zeroed.many(x, reset, calibrated), x >= 10.0)


def test_a_bad_setting_names_its_key(tmp_path):
    text = (CONFIG / "start_up.yaml").read_text().replace("settle_m: 50.0", "settle_m: -5")
    (tmp_path / "start_up.yaml").write_text(text)
    with pytest.raises(ConfigError, match=r"start_up\.settle_m"):
        load_start_up_config(tmp_path / "start_up.yaml")


def _curve_start(tmp_path: Path, seed: int):
    """A Dry run that starts in the body of an R = 3000 m curve at 55 m/s (cant 70 % of the
    equilibrium cant: a_nc ≈ 0.3 m/s²), then a transition and a straight."""
    speed, radius = 55.0, 3000.0
    cant_mm = round(0.7 * 1500.0 * speed**2 / (9.81 * radius))
    return scenario_from_dict({
        "name": "curve_start", "seed": seed, "speed_mps": speed,
        "vehicle": str(CONFIG / "vehicle.yaml"),
        "track": {"sections": [
            {"kind": "curve", "length_m": 400, "radius_m": radius, "cant_mm": cant_mm,
             "direction": "left"},
            {"kind": "transition", "length_m": 90}, {"kind": "straight", "length_m": 300}],
            "irregularity": {"kind": "psd", "level": "low"}},
        "adhesion": {"default": "dry"}}, tmp_path)


def _low_windows(outputs) -> list[float]:
    return [o.chainage_m for o in outputs
            if isinstance(o, AdhesionState) and o.condition in (LOW, VERY_LOW)]


@pytest.mark.parametrize("seed", [1, 2])
def test_a_run_starting_in_a_curve_raises_no_false_alarm(tmp_path, monkeypatch, seed):
    run = simulate(_curve_start(tmp_path, seed))
    held = estimate(run)
    outputs = detect(run, held)
    assert not _low_windows(outputs)
    assert not [o for o in outputs if isinstance(o, AdhesionEvent)]
    # without the settling these seeds' first windows (ending 20–35 m in) were called Low;
    # with the cant-deficiency error state (docs/estimator.md §7.2) the start-up transient
    # is smaller and may raise none, but whatever it raises lies within the settling distance
    monkeypatch.setattr(stages, "load_start_up_config", lambda: StartUpConfig(settle_m=0.0))
    judged = estimate(run)
    assert judged.valid.all()
    early = _low_windows(detect(run, judged))
    assert max(early, default=0.0) <= load_start_up_config().settle_m


def test_forces_reach_their_accuracy_within_the_settling_distance(tmp_path):
    run = simulate(_curve_start(tmp_path, 1))
    record = estimate(run)
    tr = run.truth
    settle_m = load_start_up_config().settle_m
    first_valid = float(record.chainage_m[np.argmax(record.valid)])
    assert settle_m <= first_valid < settle_m + 1.0  # 1 m: one sample at 55 m/s is 0.11 m
    body = (tr.chainage_m >= settle_m) & (tr.chainage_m < 400.0)
    rms = math.sqrt(float(np.mean(tr.lateral_force_n[body] ** 2)))

    def error(sel, est, true):
        return math.sqrt(float(np.mean((est[sel] - true[sel]) ** 2)))

    # from settle_m on the curve body is within the curve-body target of §9.2 (10 %),
    # uncalibrated offsets included
    assert error(body, record.lateral_force_n, tr.lateral_force_n) < 0.1 * rms
    mz_rms = math.sqrt(float(np.mean(tr.yaw_moment_nm[body] ** 2)))
    assert error(body, record.yaw_moment_nm, tr.yaw_moment_nm) < 0.1 * mz_rms

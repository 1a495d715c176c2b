"""The detection scores split the start error into the position's part and the detector's
(rail_adhesion/evaluation/detection.py, docs/detection.md §9.2). With the train's position left
at the odometry (positioning off), the simulated odometry reports
b + (1 + e)·x for the true chainage x (b: the odometry sensor's constant bias, config/sensors.yaml;
e: the scenario's positioning.odometry_scale_error), so the position error at a patch start p0
is b + e·p0, and an event reported to start at x_e starts at (x_e − b)/(1 + e) in true
chainage (closed forms; b is read off one patch and checked on the others)."""

from __future__ import annotations

import copy
import dataclasses

from rail_adhesion.config import default_config_dir, load_yaml
from rail_adhesion.estimation.positioning import load_positioning_config
from rail_adhesion.evaluation.detection import aggregate, score_run
from rail_adhesion.pipeline.engine import PipelineRun, detect, estimate, simulate
from rail_adhesion.scenario.loader import scenario_from_dict

SUITE = default_config_dir() / "scenarios" / "suite"
ROUTE = "s01_straight_dry_low_verylow.yaml"  # patches at 800 m (Low, 60 m), 1100 m (VL, 100 m)
TOL_M = 0.1  # the odometry's white noise (0.1 m) is averaged away by the interpolation


def _found(scale_error: float, fixes: bool = False, gnss_noise_m: float = 0.0) -> list[dict]:
    """Found patches of the route with the scale error; ``fixes`` false: the train's
    position left at the odometry (positioning.enabled false), so its error is the closed
    form's."""
    data = copy.deepcopy(load_yaml(SUITE / ROUTE))
    data["positioning"] = {"odometry_scale_error": scale_error, "gnss_noise_m": gnss_noise_m}
    sim = simulate(scenario_from_dict(data, base_dir=SUITE))
    if not fixes:
        sim.positioning = dataclasses.replace(load_positioning_config(), enabled=False)
    est = estimate(sim)
    scores = score_run(PipelineRun(sim, est, detect(sim, est)))
    found = [p for p in scores["patches"] if p["detected"]]
    assert len(found) >= 2
    assert aggregate([scores])["position_error_abs_m"]["n"] == len(found)
    return found


def test_position_error_and_the_detectors_own_start_error_follow_the_odometry_scale():
    e = 0.01
    found = _found(e)
    bias = found[0]["position_error_m"] - e * found[0]["start_m"]
    assert abs(bias) < 5.0  # bias_std 1 m
    for p in found:
        p0 = p["start_m"]
        assert abs(p["position_error_m"] - (bias + e * p0)) < 2 * TOL_M
        reported_start = p0 + p["start_error_m"]
        true_start = (reported_start - bias) / (1.0 + e)
        assert abs(p["detector_start_error_m"] - (true_start - p0)) < 2 * TOL_M


def test_without_a_scale_error_the_position_error_is_the_odometrys_bias():
    found = _found(0.0)
    bias = found[0]["position_error_m"]
    for p in found:
        assert abs(p["position_error_m"] - bias) < 2 * TOL_M
        assert abs(p["detector_start_error_m"] - (p["start_error_m"] - bias)) < 2 * TOL_M


def test_with_gnss_fixes_the_position_error_is_the_fixes_not_the_odometrys():
    """The same route with 1 % of scale error and fixes of 3 m noise (docs/estimator.md
    §7.14): at the patches (800 and 1100 m) the odometry is 8–11 m out (the closed form above);
    the reported position within 2 m, so the start error is the detector's own."""
    found = _found(0.01, fixes=True, gnss_noise_m=3.0)
    for p in found:
        assert abs(p["position_error_m"]) < 2.0
        assert abs(p["start_error_m"] - p["detector_start_error_m"]) < 2.0

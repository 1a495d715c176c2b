"""On-board curvature and cant, map matching of the track database and the track sources
(docs/estimator.md §7.11): checked against the scenario's own numbers (the true track, the
database errors it sets), never against the code's output."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rail_adhesion.estimation.track_inputs import TrackLookup
from rail_adhesion.estimation.track_matching import (
    GridTrack,
    grid_track,
    load_track_match_config,
    onboard_profile,
)
from rail_adhesion.pipeline.engine import estimate, simulate, track_in_use
from rail_adhesion.scenario.loader import scenario_from_dict

RADIUS_M, CANT_MM, RAIL_SPACING_M = 800.0, 100.0, 1.5
ROUTE = {
    "name": "matching",
    "seed": 21,
    "speed_mps": 30.0,
    "track": {"sections": [
        {"kind": "straight", "length_m": 500},
        {"kind": "transition", "length_m": 60},
        {"kind": "curve", "length_m": 300, "radius_m": RADIUS_M, "cant_mm": CANT_MM,
         "direction": "right"},
        {"kind": "transition", "length_m": 60},
        {"kind": "straight", "length_m": 100},
    ]},
    "adhesion": {"default": "dry"},
    "track_database": {"chainage_offset_m": 15.0, "radius_scale": 1.08, "cant_offset_mm": 10.0},
}
CURVE_BODY_M = (620.0, 860.0)  # the body, a filter length and more past its ends


@pytest.fixture(scope="module")
def run():
    return simulate(scenario_from_dict(ROUTE, "."))


def _profile(run):
    r = run.readings
    return onboard_profile(r["odometry_chainage"], r["odometry_speed"], r["bogie_gyro"],
                           r["bogie_accelerometer"], load_track_match_config())


def _odometry_error_m(run) -> float:
    """Reported − true chainage (the odometry's per-run bias), from the truth."""
    return float(np.mean(run.readings["odometry_chainage"] - run.truth.chainage_m))


def test_onboard_curvature_and_cant_match_the_true_curve(run):
    p = _profile(run)
    lo, hi = (round(x) for x in CURVE_BODY_M)
    # κ = 1/R and θ_c = arcsin(h / 2b) of the true curve (the database is 8 % and 10 mm off)
    assert np.mean(p.curvature_per_m[lo:hi]) == pytest.approx(1.0 / RADIUS_M, rel=0.02)
    theta = math.asin(CANT_MM / 1000.0 / RAIL_SPACING_M)
    assert np.mean(p.cant_rad[lo:hi]) == pytest.approx(theta, abs=2.0 / 1000 / RAIL_SPACING_M)
    # on the straight after the start-up the estimate is straight
    assert np.max(np.abs(p.curvature_per_m[100:480])) < 1.0 / 20000


def test_matched_chainage_offset_converges_to_the_scenario_offset(run):
    cfg = load_track_match_config()
    track, match = grid_track("matched", _profile(run), run.scenario.database_track, cfg)
    assert match.updates > 0
    end = len(match.offset_m) - 1
    # stored = true + 15 m, odometry = true + e: the database is read at odometry + (15 − e)
    expected = ROUTE["track_database"]["chainage_offset_m"] - _odometry_error_m(run)
    sigma = math.sqrt(match.offset_variance_m2[end])
    assert sigma < 3.0
    assert abs(match.offset_m[end] - expected) <= 3.0 * sigma
    # before the curve nothing was known: the prior
    assert match.offset_m[200] == 0.0
    # radius and cant errors of the database, learnt in the curve
    assert match.radius_scale[end] == pytest.approx(1.08, rel=0.02)
    assert match.cant_offset_rad[end] * RAIL_SPACING_M * 1000 == pytest.approx(10.0, abs=2.0)
    # the matched track in the curve body is the true one
    x = np.arange(*CURVE_BODY_M)
    assert np.mean(track.curvature(x)) == pytest.approx(1.0 / RADIUS_M, rel=0.02)


def test_grid_track_is_read_like_a_track():
    grid = np.arange(5) * 2.0
    t = GridTrack(grid, np.array([0.0, 1e-3, 2e-3, 2e-3, 0.0]), np.zeros(5),
                  np.array([True, False, False, False, True]))
    assert TrackLookup.of(t) is not None  # the estimator's look-up reproduces it exactly
    assert t.curvature(3.0) == pytest.approx(1.5e-3)  # halfway from 1e-3 at 2 m to 2e-3 at 4 m
    assert t.curvature_gradient(3.0) == pytest.approx(0.5e-3)
    assert [s.kind for s in t.sections] == ["straight", "curve", "straight"]
    assert list(t.section_breakpoints_m) == [0.0, 2.0, 8.0, 10.0]
    assert np.isnan(t.latlon(3.0)[0])  # no database: no position


def test_estimates_without_a_track_database_follow_the_curve(run):
    no_db = dataclasses.replace(run, track_source="on_board")
    no_db._track = None
    track = track_in_use(no_db)[0]
    assert isinstance(track, GridTrack)
    est = estimate(no_db)
    tr = run.truth
    body = ((tr.chainage_m > CURVE_BODY_M[0]) & (tr.chainage_m < CURVE_BODY_M[1])
            & (tr.flange_force_n == 0))
    err = est.lateral_force_n[body] - tr.lateral_force_n[body]
    rms_true = math.sqrt(float(np.mean(tr.lateral_force_n[body] ** 2)))
    assert math.sqrt(float(np.mean(err**2))) < 0.15 * rms_true


def test_the_bag_carries_the_track_in_use(tmp_path, run):
    from rail_adhesion.io.bag import BagReader
    from rail_adhesion.pipeline.engine import PipelineRun, detect
    from rail_adhesion.pipeline.recording import record_pipeline

    matched = dataclasses.replace(run, track_source="matched")
    matched._track = None
    est = estimate(matched)
    record_pipeline(tmp_path / "bag", PipelineRun(matched, est, detect(matched, est)))
    reader = BagReader(tmp_path / "bag")
    assert reader.topics["/track/estimate"] == "rail_adhesion_msgs/msg/TrackEstimate"
    msgs = [m for _, _, m in reader.messages(["/track/estimate"])]
    # one a metre of the route the odometry covered
    assert len(msgs) == pytest.approx(run.scenario.track.length_m, abs=3)
    last = msgs[-1]
    assert last.source == last.MATCHED
    expected = ROUTE["track_database"]["chainage_offset_m"] - _odometry_error_m(run)
    assert abs(last.chainage_offset_m - expected) <= 3.0 * math.sqrt(
        last.chainage_offset_variance_m2)
    body = [m for m in msgs if CURVE_BODY_M[0] < m.chainage_m < CURVE_BODY_M[1]]
    assert np.mean([m.curvature_per_m for m in body]) == pytest.approx(1 / RADIUS_M, rel=0.02)

"""``evaluate``'s scores accumulated while a run streams (evaluation/stream_scores.py) against
the whole-run scores of the same run, and the accumulators against hand computations."""

from __future__ import annotations

import itertools
import json
import math
import textwrap
from types import SimpleNamespace

import numpy as np
import pytest

from rail_adhesion.config import default_config_dir
from rail_adhesion.evaluation import stream_scores
from rail_adhesion.evaluation.batch import RunTask, _whole_run_scores, run_one, scenario_with_seed
from rail_adhesion.evaluation.braking import BRAKE_DEMAND_N, SampleFacts
from rail_adhesion.evaluation.stream_scores import (
    ExactSum,
    ForceTally,
    StreamScorer,
    _BrakingTally,
)
from rail_adhesion.pipeline.stream import run_stream
from rail_adhesion.scenario.loader import load_scenario

# a curve with its transitions, a Low and a Very Low patch, a wet patch, irregularity: every
# score has something to count
ROUTE = textwrap.dedent("""\
    name: scores_route
    seed: 11
    speed_mps: 30.0
    track:
      geo_origin: {lat_deg: 52.7650, lon_deg: -1.2300, heading_deg: 90.0}
      sections:
        - {kind: straight, length_m: 650}
        - {kind: transition, length_m: 80}
        - {kind: curve, length_m: 400, radius_m: 800, cant_mm: 120, direction: right}
        - {kind: transition, length_m: 80}
        - {kind: straight, length_m: 300}
      irregularity: {kind: psd, level: low}
    adhesion:
      default: dry
      patches:
        - {start_m: 420, end_m: 520, condition: low}
        - {start_m: 800, end_m: 900, condition: wet}
        - {start_m: 1000, end_m: 1080, condition: very_low}
    sensors: {rate_hz: 500, noise_scale: 1.0}
    """)

# braking through the Low patch and on (the braking measures, the longitudinal channel)
PROFILE = textwrap.dedent("""\
    speed_profile:
      - {chainage_m: 0, speed_mps: 30}
      - {chainage_m: 380, speed_mps: 30}
      - {chainage_m: 700, speed_mps: 16}
    """)


@pytest.fixture(scope="module")
def route(tmp_path_factory):
    path = tmp_path_factory.mktemp("scores") / "route.yaml"
    path.write_text(ROUTE)
    return path


@pytest.fixture(scope="module")
def profile_route(tmp_path_factory):
    path = tmp_path_factory.mktemp("scores") / "profile.yaml"
    path.write_text(ROUTE.replace("name: scores_route\n", "name: scores_profile\n")
                    .replace("speed_mps: 30.0\n", PROFILE))
    return path


def _streamed(path, part_samples):
    scorer = StreamScorer()
    run_stream(load_scenario(path), None, part_samples=part_samples, observer=scorer)
    return scorer


def _json(scores: dict) -> str:
    return json.dumps(scores, sort_keys=True, indent=1)


@pytest.mark.parametrize("part_samples", [997, 4096])
def test_a_route_scored_in_parts_equals_the_whole_run_scores(route, tmp_path, part_samples):
    whole = _whole_run_scores(load_scenario(route), tmp_path / "bag", "database")
    scorer = _streamed(route, part_samples)
    streamed = scorer.scores()
    assert _json(streamed) == _json(whole)  # every score, bit for bit
    assert any(p["detected"] for p in whole["patches"])  # the look-ups were asked
    assert whole["forces"]["segments"]["curve"]["n_scored"] > 0
    assert not any(scorer.queries.pending.values())


def test_a_short_trail_is_trimmed_and_gives_the_same_scores(route, tmp_path, monkeypatch):
    # 60 m of truth behind the train (3 windows): the look-ups are answered as the truth
    # passes them, the trail is cut all the way, the scores are the whole run's
    whole = _whole_run_scores(load_scenario(route), tmp_path / "bag", "database")
    monkeypatch.setattr(stream_scores, "TRAIL_M", 60.0)
    spans = []
    scorer = StreamScorer()
    run_stream(load_scenario(route), None, part_samples=997, observer=scorer,
               on_part=lambda _p, _r: spans.append(np.ptp(scorer.trail.cols["x"])))
    assert _json(scorer.scores()) == _json(whole)
    assert scorer.trail.trimmed
    # while no event is open the trail is the last 60 m, a part (≈ 60 m at 30 m/s) and
    # the samples waiting for their estimate; an open event keeps its own length too
    assert min(spans[3:]) < 60.0 + 70.0
    assert max(spans) < 60.0 + 70.0 + 100.0 + 60.0


def _assert_close(a, b, path="", rtol=1e-9):
    """Equal structure and non-float values, floats within ``rtol``."""
    assert type(a) is type(b) or {type(a), type(b)} <= {int, float}, path
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            _assert_close(a[k], b[k], f"{path}.{k}", rtol)
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _assert_close(x, y, f"{path}[{i}]", rtol)
    elif isinstance(a, float):
        assert math.isclose(a, b, rel_tol=rtol, abs_tol=1e-9), (path, a, b)
    else:
        assert a == b, path


def test_a_speed_profile_scored_in_parts_gives_the_whole_run_braking_measures(
        profile_route, tmp_path):
    whole = _whole_run_scores(load_scenario(profile_route), tmp_path / "bag", "database")
    streamed = _streamed(profile_route, 997).scores()
    # the engines agree to 1e-9 with a speed profile (the response bank, tests/test_stream.py)
    _assert_close(streamed, whole)
    braking = whole["braking"]
    assert braking["braked_dry_wet_km"] > 0.0 and braking["patches"]
    assert sum(braking["windows"].values()) > 0


def test_an_event_reported_a_part_after_it_opened_is_scored(tmp_path):
    """An event's opening time is answered once its output comes (on this braking run of the
    tuning set, a part after it opened); the time at the true chainage it opened at is asked
    then and must be answered before the next trim drops that chainage: the whole run's
    scores."""
    path = default_config_dir() / "scenarios" / "tuning_braking" / "g3031_006.yaml"
    whole = _whole_run_scores(scenario_with_seed(path, 0), tmp_path / "bag", "database")
    scorer = StreamScorer()
    run_stream(scenario_with_seed(path, 0), None, observer=scorer)
    _assert_close(scorer.scores(), whole)
    assert scorer.trail.trimmed
    assert any(p["latency_s"] is not None for p in whole["patches"])


def test_evaluate_runs_stream_and_write_their_bag(route, tmp_path):
    out = run_one(RunTask(str(route), 0, str(tmp_path), plots=False))
    whole = _whole_run_scores(load_scenario(route), tmp_path / "whole", "database")
    scores = {k: v for k, v in out["run"].items()
              if k not in ("scenario_file", "seed_index", "bag")}
    assert _json(scores) == _json(whole)
    bag = tmp_path / out["run"]["bag"]
    assert (bag / "metadata.yaml").is_file()


# -- the accumulators by hand ---------------------------------------------------------------


def test_exact_sum_keeps_what_a_float_running_sum_loses():
    s = ExactSum()
    for part in ([1e16], [1.0, 1.0], [-1e16], [0.5]):
        s.add(np.array(part))
    assert s.value == 2.5  # a float running sum gives 2.0 (1e16 + 1 == 1e16)
    rng = np.random.default_rng(3)
    v = rng.normal(size=5000) * 10.0 ** rng.integers(-8, 8, size=5000)
    a, b = ExactSum(), ExactSum()
    for chunk in np.array_split(v, 7):
        a.add(chunk)
    for chunk in np.array_split(v[::-1], 3):
        b.add(chunk)
    assert a.value == b.value == math.fsum(v.tolist())


def _synthetic():
    """Ten samples 1 m apart: straight to 4 m, curve from 5 m; flange contact at 7 m; the
    auto-zero calibrated from the second sample; errors F_y = k N, M_z = 2k N m at sample k;
    curve truth F_y = 100 N, M_z = 200 N m."""
    n = 10
    truth = SimpleNamespace(
        t_s=np.arange(n) * 0.002, chainage_m=np.arange(n, dtype=float),
        segment=np.array([0] * 5 + [2] * 5, dtype=np.uint8),
        lateral_force_n=np.array([0.0] * 5 + [100.0] * 5),
        yaw_moment_nm=np.array([0.0] * 5 + [200.0] * 5),
        flange_force_n=np.array([0.0] * 7 + [5000.0] + [0.0] * 2))
    k = np.arange(n, dtype=float)
    record = SimpleNamespace(t_ns=np.arange(n, dtype=np.int64) * 2_000_000,
                             lateral_force_n=truth.lateral_force_n + k,
                             yaw_moment_nm=truth.yaw_moment_nm + 2.0 * k,
                             calibrated=k > 0)
    return truth, record


def _part(obj, lo, hi):
    return SimpleNamespace(**{name: v[lo:hi] for name, v in vars(obj).items()})


@pytest.mark.parametrize("cuts", [(0, 10), (0, 6, 10), (0, 3, 7, 8, 10)])
def test_force_tally_by_hand(cuts):
    # settle 2 m: sample 0 before calibration, 1 within 2 m of the start, 5 and 6 within
    # 2 m of the curve's start, 7 in flange contact, 8 within 2 m of its end: the straight
    # scores samples 2, 3, 4, the curve sample 9 only
    truth, record = _synthetic()
    tally = ForceTally(settle_m=2.0)
    for lo, hi in itertools.pairwise(cuts):
        tally.add(_part(truth, lo, hi), _part(record, lo, hi))
    s = tally.scores()
    straight, curve = s["segments"]["straight"], s["segments"]["curve"]
    assert straight["n_scored"] == 3 and curve["n_scored"] == 1
    assert s["segments"]["transition"]["n_scored"] == 0
    assert s["segments"]["transition"]["rms_err_fy_n"] is None
    assert straight["rms_err_fy_n"] == pytest.approx(math.sqrt((4 + 9 + 16) / 3), rel=1e-15)
    assert straight["rms_err_mz_nm"] == pytest.approx(2 * math.sqrt((4 + 9 + 16) / 3),
                                                      rel=1e-15)
    assert curve["rms_err_fy_n"] == 9.0 and curve["rms_err_mz_nm"] == 18.0
    assert curve["norm_err_fy"] == pytest.approx(9.0 / 100.0, rel=1e-15)
    assert curve["norm_err_mz"] == pytest.approx(18.0 / 200.0, rel=1e-15)
    assert s["flange_fraction_curve"] == 1 / 5 and not s["flange_case"]


@pytest.mark.parametrize("n", [3, 5, 64, 1000, 4097])
def test_crossings_of_a_series_that_goes_back_are_np_interps(n):
    # a reported chainage with set-backs (noise of 0.1 m on 0.06 m steps): each value is
    # crossed a few times, np.interp takes the crossing its bisection finds; the captured
    # samples around the crossings and the run's length give the same one
    rng = np.random.default_rng(n)
    x = np.cumsum(np.full(n, 0.06))
    rep = x + rng.normal(scale=0.1, size=n)
    trail = stream_scores._Trail()
    trail.extend({"i": np.arange(n, dtype=float), "t": x / 30.0, "x": x, "rep": rep,
                  "cond": np.zeros(n), "brk": np.zeros(n)})
    crossings = stream_scores._Crossings()
    keys = [*rng.uniform(rep.min() - 1.0, rep.max() + 1.0, size=200), *rep[::7],
            rep.min() - 5.0, rep.max() + 5.0, float(rep[0]), float(rep[-1])]
    for key in keys:
        crossings.ask(float(key))
    crossings.capture(trail, float(rep.max()), final=True)
    crossings.n_samples = n
    for key in keys:
        assert crossings.answer(float(key)) == float(np.interp(key, rep, x)), key
    assert math.isnan(crossings.answer(math.nan))


@pytest.mark.parametrize("cuts", [(0, 12), (0, 3, 12), (0, 1, 2, 5, 6, 9, 12)])
def test_braking_tally_in_parts_by_hand_and_against_the_whole_series(cuts):
    # 12 samples 2 m apart, braking at 1-3, 5 and 8-11; Low (code 2) from 16 m; a Low patch
    # 14-20 m: braked Dry/Wet chainage = the steps into samples 1, 2, 3, 5 (4 × 2 m)
    x = np.arange(12) * 2.0
    demand = np.where(np.isin(np.arange(12), [1, 2, 3, 5, 8, 9, 10, 11]), -5000.0, 0.0)
    cond = np.where(x >= 16.0, 2, 0)
    scenario = SimpleNamespace(adhesion=SimpleNamespace(patches=[(14.0, 20.0, "low")]))
    tally = _BrakingTally(scenario)
    for lo, hi in itertools.pairwise(cuts):
        tally.add({"x": x[lo:hi], "brk": demand[lo:hi] <= -BRAKE_DEMAND_N,
                   "cond": cond[lo:hi], "rep": x[lo:hi] + 0.5})
    facts = tally.facts(SimpleNamespace(true_x_of=lambda v: v))
    whole = SampleFacts(x, demand, cond, x + 0.5)
    assert facts.stretches == whole.stretches == [(2.0, 6.0), (10.0, 10.0), (16.0, 22.0)]
    assert facts.braked_km == whole.braked_km == 8.0 / 1e3
    # samples at 14, 16, 18 m lie in the patch; 16 and 18 brake
    assert facts.patch_braking(14.0, 20.0) == whole.patch_braking(14.0, 20.0) == 2 / 3
    assert facts.position_error(14.0) == whole.position_error(14.0) == 0.5

"""The vehicle's creep-coefficient scale and the response bank's persistent odds identified on
line (rail_adhesion.detection.creep_scale; docs/detection.md "The creep coefficient identified
on line"): hand-built windows whose lateral slope is k × the linear-range Dry slope, the
running median's convergence within its stated uncertainty, its minimum evidence and bounds, a
patch inside the baseline, the bank offset by hand, bad settings named."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.detection.bins import LL, NIS
from rail_adhesion.detection.classify import WindowClassifier, window_speed_mps
from rail_adhesion.detection.creep_scale import (
    BankBaseline,
    CreepScaleIdentifier,
    bank_pair_log_odds,
    median_deviation,
    part_window_values,
    window_log_ratio,
)
from rail_adhesion.detection.evidence import response_stats, shift_bank_pairs
from rail_adhesion.detection.settings import detector_config_from_dict, load_detector_config
from rail_adhesion.detection.stats import segment_dots, segment_sums, segments_by_length
from rail_adhesion.physics.contact import PAPER_PRESETS
from rail_adhesion.physics.track import Section, Track
from rail_adhesion.physics.vehicle import load_vehicle

SPEED = 30.0
BINS = 20


def _window(k: float, rng, noise_n: float = 0.0) -> dict[str, np.ndarray]:
    """One window of 1 m bins, lateral creepage a slow ramp of 1e-5..5e-5 (the linear range),
    F_y = −2 k f22 (k_A + k_S)/2 ŝ_y: k × the Dry slope at small creepage (physics.md §2.3)."""
    vehicle = load_vehicle()
    dry = PAPER_PRESETS["dry"]
    s_y = np.linspace(1e-5, 5e-5, BINS)
    f_y = -2.0 * k * vehicle.patch.f22_n * 0.5 * (dry.k_a + dry.k_s) * s_y
    f_y = f_y + rng.normal(0.0, noise_n, BINS)
    return {"hint": np.zeros(BINS, bool), "f_y": f_y, "s_y": s_y, "s_x": np.zeros(BINS),
            "var_f": np.full(BINS, np.nan), "n": np.full(BINS, 10.0),
            "n_bank": np.zeros(BINS)}


def _log_ratio(cfg, arr, speed=SPEED) -> float:
    vehicle = load_vehicle()
    track = Track([Section("straight", 100.0)])
    cl = WindowClassifier(cfg, vehicle, track, PAPER_PRESETS)
    return window_log_ratio(cfg, vehicle, PAPER_PRESETS, arr, speed, cl._cov_scale,
                            cl._n_eff_scale)


def _config(**changes):
    return dataclasses.replace(load_detector_config(), creep_scale_identification=True,
                               bank_baseline_correction=True, **changes)


@pytest.mark.parametrize("k", [0.6, 0.8, 1.0, 1.15])
def test_one_window_reads_k(k):
    # the noise correction's gain for a ramp of 20 bins is 1/(1 − ½·d²·n/Σŝ²) ≈ 1.002
    got = math.exp(_log_ratio(_config(), _window(k, np.random.default_rng(0))))
    assert got == pytest.approx(k, rel=5e-3)


def test_windows_that_do_not_qualify():
    cfg = _config()
    rng = np.random.default_rng(1)
    flange = _window(0.8, rng)
    flange["hint"][:] = True
    big = _window(0.8, rng)
    big["s_y"] = big["s_y"] * 20.0  # RMS 6e-4 > creep_scale_max_rms_creepage
    assert math.isnan(_log_ratio(cfg, flange))
    assert math.isnan(_log_ratio(cfg, big))
    assert math.isnan(_log_ratio(cfg, _window(0.8, rng), speed=10.0))  # below the bank's speed


@pytest.mark.parametrize("k", [0.55, 0.73, 1.1])
def test_identified_scale_converges_to_k_within_its_uncertainty(k):
    cfg = _config()
    rng = np.random.default_rng(int(100 * k))
    ident = CreepScaleIdentifier(cfg)
    for i in range(300):
        ident.add(_log_ratio(cfg, _window(k, rng, noise_n=150.0)))
        if i + 1 < cfg.creep_scale_min_windows:
            # too little evidence yet: the nominal coefficients hold
            assert ident.estimate().value == 1.0 and not ident.estimate().used
    est = ident.estimate()
    assert est.used and est.windows == 300
    assert 0.0 < est.sigma_log <= cfg.creep_scale_max_sigma
    assert abs(math.log(est.value) - math.log(k)) <= 3.0 * est.sigma_log


def test_a_patch_inside_the_baseline_moves_the_scale_little_and_never_past_its_bound():
    cfg = _config()
    rng = np.random.default_rng(7)
    k, spread = 0.8, 0.1
    ident = CreepScaleIdentifier(cfg)
    values = rng.normal(math.log(k), spread, 400)
    values[100:160] = math.log(0.4 * k)  # a Low patch: 60 of 400 windows (15 %), 300 m
    for v in values:
        ident.add(float(v))
    # a median with 15 % of its values below: the normal quantile at 0.5/0.85, 0.22 spreads
    assert abs(math.log(ident.estimate().value) - math.log(k)) <= 0.22 * spread + 0.03
    # a run that is all patch: held at the physical bound, not at the patch's 0.32
    flooded = CreepScaleIdentifier(cfg)
    for v in rng.normal(math.log(0.32), 0.05, 200):
        flooded.add(float(v))
    assert flooded.estimate().value == cfg.creep_scale_min


def test_baseline_is_the_latest_windows():
    cfg = _config(creep_scale_max_windows=100, creep_scale_min_windows=50)
    ident = CreepScaleIdentifier(cfg)
    for _ in range(100):
        ident.add(math.log(1.1))
    for _ in range(100):
        ident.add(math.log(0.7))
    assert ident.estimate().value == pytest.approx(0.7)
    assert ident.estimate().windows == 100


def test_bank_offset_by_hand():
    cfg = _config(bank_baseline_spread=1.5, bank_baseline_max=10.0)
    base = BankBaseline(cfg)
    values = [2.0, 3.0, 4.0, 5.0, 6.0] * 20  # median 4, MAD 1 → spread 1.4826
    for v in values[:-1]:
        base.add(v)
    assert base.offset() == 4.0 + 1.5 * 1.4826  # 100 − 1 ≥ min windows: used
    favours_normal = BankBaseline(cfg)
    for v in values:
        favours_normal.add(v - 100.0)
    assert favours_normal.offset() == 0.0
    bounded = BankBaseline(cfg)
    for v in values:
        bounded.add(v + 50.0)
    assert bounded.offset() == 10.0
    few = BankBaseline(cfg)
    for v in values[:cfg.creep_scale_min_windows - 1]:
        few.add(v)
    assert few.offset() == 0.0


def test_shift_bank_pairs_by_hand():
    bank = np.array([-3.0, -3.0, 0.0, -1.0])
    assert shift_bank_pairs(bank, 0.0) is bank
    np.testing.assert_allclose(shift_bank_pairs(bank, 5.0), [0.0, 0.0, -2.0, -3.0])
    np.testing.assert_allclose(shift_bank_pairs(bank, 1.0), [-2.0, -2.0, 0.0, -1.0])


def test_bank_pair_log_odds_reads_the_tempered_better_of_each_pair():
    cfg = _config()
    n = np.full(BINS, 10.0)
    dt = 0.002 * 10  # ten 500 Hz samples a bin
    t0 = np.arange(BINS) * dt
    arr = {"n": n, "n_bank": n, "t_first": t0, "t_last": t0 + dt - 0.002}
    ll = [100.0, 90.0, 400.0, 300.0]
    for j in range(4):
        arr[f"ll_{j}"] = np.full(BINS, ll[j] / BINS)
        arr[f"nis_{j}"] = np.full(BINS, 5.0 * 10.0)
    weight = 0.002 / cfg.response_correlation_time_s
    assert bank_pair_log_odds(cfg, arr, SPEED) == pytest.approx(weight * (400.0 - 100.0))
    assert math.isnan(bank_pair_log_odds(cfg, arr, 10.0))


@pytest.mark.parametrize("key, value", [("creep_scale_min", 0.0), ("creep_scale_min", 1.5),
                                        ("creep_scale_max", 0.9),
                                        ("creep_scale_min_windows", 0),
                                        ("creep_scale_max_sigma", -0.1),
                                        ("bank_baseline_spread", -1.0),
                                        ("creep_scale_max_windows", 10)])
def test_bad_settings_are_named(key, value):
    raw = load_yaml(default_config_dir() / "detector.yaml")
    raw["detector"]["ros__parameters"][key] = value
    with pytest.raises(ConfigError, match=key):
        detector_config_from_dict(raw)


def test_median_deviation_is_numpys_median_of_the_deviations():
    # the running medians' spread, read off the sorted values, bit for bit numpy's
    rng = np.random.default_rng(11)
    for trial in range(3000):
        n = int(rng.integers(1, 40 if trial % 10 else 2100))
        values = rng.normal(0.0, 10.0 ** rng.uniform(-3, 3), n)
        if trial % 3 == 0:
            values = np.round(values, 1)  # ties
        s = sorted(values.tolist())
        middle = s[n // 2] if n % 2 else (s[n // 2 - 1] + s[n // 2]) / 2.0
        for centre in (middle, float(rng.normal()), s[0], s[-1]):
            assert median_deviation(s, centre) == float(np.median(np.abs(np.asarray(s) - centre)))


def test_segment_sums_and_dots_are_numpys_of_each_segment_alone():
    rng = np.random.default_rng(12)
    lengths = rng.integers(0, 40, 60)
    lengths[:3] = (0, 129, 300)  # empty, past numpy's pairwise block
    offsets = np.concatenate([[0], np.cumsum(lengths)])
    a, b = (rng.normal(4000.0, 10.0 ** rng.uniform(-3, 4, offsets[-1])) for _ in range(2))
    stacked = np.array([a, b, a * b])
    groups = segments_by_length(offsets)
    sums = segment_sums(stacked, groups, lengths.size)
    dots = segment_dots(a, b, groups, lengths.size)
    for w, (lo, hi) in enumerate(itertools.pairwise(offsets)):
        for row in range(3):
            assert sums[row, w] == stacked[row, lo:hi].copy().sum()
        assert dots[w] == a[lo:hi].copy() @ b[lo:hi].copy()


def _part_bins(rng, n_bins: int) -> dict[str, np.ndarray]:
    """Bins of a run's part with every case the identifiers tell apart: the linear range and
    beyond, flange hints, the covariance missing in places, the bank's coverage and misfit,
    a stop."""
    vehicle = load_vehicle()
    dry = PAPER_PRESETS["dry"]
    x = np.arange(n_bins) + 0.5
    speed = np.where(np.arange(n_bins) < 150, 25.0, 8.0)  # the last windows below the bank's
    t = np.cumsum(1.0 / speed)
    s_y = 1e-4 * np.sin(x / 7.0) * np.where(np.arange(n_bins) % 90 < 60, 1.0, 8.0)
    k = rng.uniform(0.6, 1.1)
    f_y = (-2.0 * k * vehicle.patch.f22_n * 0.5 * (dry.k_a + dry.k_s) * s_y
           + rng.normal(0.0, 200.0, n_bins))
    var_f = np.where(rng.random(n_bins) < 0.2, np.nan, rng.uniform(1e4, 1e5, n_bins))
    arr = {"n": rng.integers(8, 12, n_bins).astype(float), "t_first": t - 0.02, "t_last": t,
           "x_first": x - 0.4, "x_last": x + 0.4, "f_y": f_y, "s_y": s_y,
           "s_x": rng.normal(0.0, 2e-5, n_bins), "var_f": var_f,
           "hint": (np.arange(n_bins) % 70 > 60) | (rng.random(n_bins) < 0.05)}
    arr["n_bank"] = np.where(np.arange(n_bins) % 110 < 100, arr["n"], 0.0)
    for i, key in enumerate(LL):
        arr[key] = rng.normal(-50.0 * (1 + i % 2), 30.0, n_bins) * arr["n"]
    for key in NIS:
        arr[key] = rng.uniform(2.0, 8.0, n_bins) * np.where(np.arange(n_bins) % 130 > 120,
                                                           40.0, 1.0) * arr["n_bank"]
    return arr


@pytest.mark.parametrize("changes", [{}, {"fit_intercept": True},
                                     {"creepage_noise_correction": True},
                                     {"use_response_bank": False}])
def test_part_window_values_equal_the_readable_ones_bit_for_bit(changes):
    cfg = _config(**changes)
    vehicle = load_vehicle()
    cl = WindowClassifier(cfg, vehicle, Track([Section("straight", 500.0)]), PAPER_PRESETS)
    rng = np.random.default_rng(13)
    arr = _part_bins(rng, 200)
    starts = np.arange(0, 181, 5)
    lengths = np.minimum(rng.integers(6, 21, starts.size), 200 - starts)
    pos = np.concatenate([np.arange(a, a + n) for a, n in zip(starts, lengths, strict=True)])
    offsets = np.concatenate([[0], np.cumsum(lengths)])
    windows = [{k: v[a:a + n] for k, v in arr.items()}
               for a, n in zip(starts, lengths, strict=True)]
    speed = np.array([window_speed_mps(w) for w in windows])
    log_ratio, log_odds = part_window_values(cfg, vehicle, PAPER_PRESETS, arr, pos, offsets,
                                             speed, cl._cov_scale, cl._n_eff_scale)
    ref_ratio = [window_log_ratio(cfg, vehicle, PAPER_PRESETS, w, v, cl._cov_scale,
                                  cl._n_eff_scale, response_stats(cfg, w))
                 for w, v in zip(windows, speed, strict=True)]
    ref_odds = [bank_pair_log_odds(cfg, w, v) for w, v in zip(windows, speed, strict=True)]
    np.testing.assert_array_equal(log_ratio, ref_ratio)  # NaN where NaN, else the same bits
    np.testing.assert_array_equal(log_odds, ref_odds)
    assert np.isfinite(ref_ratio).sum() >= 5 and np.isnan(ref_ratio).sum() >= 5
    if cfg.use_response_bank:
        assert np.isfinite(ref_odds).sum() >= 5 and np.isnan(ref_odds).sum() >= 3

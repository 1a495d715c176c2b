"""rail_adhesion.detection.window_kernel: the detector's compiled window arithmetic held equal to
the readable one (WindowClassifier.classify, docs/detection.md §8), window for window, over bins
that reach every branch: curves and straights, flange hints, a bank that fits, misfits or is
absent, gaps, low speed, Low and Dry forces, and the configuration switches."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from rail_adhesion.detection.bins import FIELDS, BinStore
from rail_adhesion.detection.classify import WindowClassifier
from rail_adhesion.detection.detector import Detector
from rail_adhesion.detection.settings import load_detector_config
from rail_adhesion.detection.window_kernel import CompiledWindows
from rail_adhesion.physics.contact import PAPER_PRESETS, polach_force
from rail_adhesion.physics.track import Section, Track
from rail_adhesion.physics.vehicle import load_vehicle

SPEED = 30.0
SAMPLES_PER_BIN = 12


def _track() -> Track:
    return Track([Section("straight", 150.0), Section("transition", 80.0),
                  Section("curve", 700.0, radius_m=600.0, cant_mm=120.0, direction="right"),
                  Section("transition", 80.0), Section("straight", 190.0)])


def _bins(vehicle, track, seed: int) -> dict[str, np.ndarray]:
    """Bin sums (FIELDS, index) of 1 m bins: creepages following the curvature with noise,
    Polach forces of Low in 400-600 m and of Dry elsewhere plus noise, flange hints in
    700-760 m, the bank favouring Low in 400-600 m, misfitting in 800-850 m, absent in
    950-1000 m, empty-force (NaN) bins here and there, and a crawl (0.5 m/s) over 1100-1130 m."""
    rng = np.random.default_rng(seed)
    x = np.arange(0.0, track.length_m - 1.0) + 0.5
    m = x.size
    shape = np.asarray(track.curvature(x)) * 600.0
    s_y = 2.3e-4 * shape * (1 + 0.3 * np.sin(x / 6.0)) + rng.normal(0, 4e-5, m)
    s_x = -2.5e-4 * shape * (1 + 0.3 * np.cos(x / 7.0)) + rng.normal(0, 4e-5, m)
    low = (x >= 400) & (x < 600)
    q, patch = vehicle.wheel_load_n, vehicle.patch
    f_y, m_z = np.zeros(m), np.zeros(m)
    for name, sel in (("low", low), ("dry", ~low)):
        fx, fy = polach_force(np.concatenate([s_x[sel], -s_x[sel]]),
                              np.concatenate([s_y[sel], s_y[sel]]), q, SPEED,
                              PAPER_PRESETS[name], patch)
        k = int(sel.sum())
        f_y[sel] = fy[:k] + fy[k:]
        m_z[sel] = vehicle.half_contact_spacing_m * (fx[k:] - fx[:k])
    f_y += rng.normal(0, 300.0, m)
    m_z += rng.normal(0, 400.0, m)
    f_y[rng.random(m) < 0.03] = np.nan
    n = np.full(m, float(SAMPLES_PER_BIN))
    speed = np.where((x >= 1100) & (x < 1130), 0.5, SPEED)
    t_first = np.cumsum(1.0 / speed) - 1.0 / speed
    cols = {"n": n, "t_first": t_first, "t_last": t_first + 0.9 / speed,
            "x_first": x - 0.45, "x_last": x + 0.45}
    for name, v in (("f_y", f_y), ("m_z", m_z), ("s_y", s_y), ("s_x", s_x)):
        cols[name] = v * n
    var = rng.uniform(1e4, 4e4, m) * (rng.random(m) > 0.2)
    cols.update(var_f=var * n, var_m=2 * var * n, n_var=np.where(var > 0, n, 0.0))
    hint = (x >= 700) & (x < 760)
    cols.update(n_hint=n, n_hint_true=np.where(hint, n, 0.0))
    bank = ~((x >= 950) & (x < 1000))
    ll = np.where(low[:, None], [[0.0, 0.0, 2.0, 1.5]], [[2.0, 1.8, 0.0, 0.0]])
    nis = np.where(((x >= 800) & (x < 850))[:, None], 200.0, rng.uniform(3, 8, (m, 4)))
    cols["n_bank"] = np.where(bank, n, 0.0)
    for j in range(4):
        cols[f"ll_{j}"] = np.where(bank, ll[:, j] * n, 0.0)
        cols[f"nis_{j}"] = np.where(bank, nis[:, j] * n, 0.0)
    cols["index"] = np.floor(x).astype(int)
    assert set(cols) == {*FIELDS, "index"}
    return cols


def _same(a: float, b: float) -> bool:
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b)) + 1e-300


CONFIGS = {
    "default": {},
    "intercept": {"fit_intercept": True},
    "no noise correction": {"creepage_noise_correction": False},
    "no saturation check": {"saturation_check": False},
    "low pair shared": {"response_split_low": False},
    "no bank": {"use_response_bank": False},
    "no bank, fits decide the pairs": {"use_response_bank": False,
                                       "fit_pair_weight_without_bank": 1.0},
    "no bank, fits' pair split weighted": {"use_response_bank": False,
                                           "fit_pair_weight_without_bank": 0.3},
    # the bank is absent in 950-1000 m
    "fits inside the pairs only without the bank": {"fit_pair_weight_without_bank": 0.0},
    "no tangent flange evidence": {"tangent_flange_evidence_factor": 1.0},
    # the bins at 800-850 m misfit with NIS 200 = 40 x 5 dof: hard flange contact
    "hard flange": {"hard_flange_nis_ratio": 30.0, "hard_flange_evidence_factor": 0.2,
                    "flange_friction_allowance": 0.05},
    "hard flange, no tread limit": {"hard_flange_nis_ratio": 30.0,
                                    "hard_flange_tread_limit": False},
    "no hard flange": {"hard_flange_nis_ratio": 1.0e9, "flange_friction_allowance": 0.0},
    "no tread level": {"flange_tread_min_share": 0.0, "hard_flange_tread_limit": False},
    "tread level in most flange windows": {"flange_tread_min_share": 0.2,
                                           "flange_tread_evidence_factor": 0.2},
}


@pytest.mark.parametrize("changes", CONFIGS.values(), ids=CONFIGS.keys())
def test_compiled_windows_equal_the_readable_classifier(changes):
    vehicle = load_vehicle()
    track = _track()
    cfg = dataclasses.replace(load_detector_config(), **changes)
    presets = Detector(vehicle, track, cfg).presets
    classifier = WindowClassifier(cfg, vehicle, track, presets)
    store = BinStore()
    store.set_columns(_bins(vehicle, track, seed=len(changes)))
    store.final = store._columns["index"].size - 1
    ends = np.arange(cfg.window_bins, int(track.length_m), cfg.hop_bins, dtype=np.int64)
    starts = ends - cfg.window_bins
    got = CompiledWindows(classifier).classify(store.arrays(0, int(ends[-1])), starts, ends)
    seen = {"decided": 0, "unknown": 0, "low": 0, "flange": 0, "fits": 0, "utilised": 0}
    for s, e, g in zip(starts.tolist(), ends.tolist(), got, strict=True):
        r = classifier.classify(store.arrays(s, e), s, e)
        a, b = r.state, g.state
        where = f"window {s}-{e}: {a} vs {b}"
        assert (a.condition, a.excitation_ok, a.flange_contact, r.low) == (
            b.condition, b.excitation_ok, b.flange_contact, g.low), where
        for u, v in zip((a.stamp_s, a.excitation, a.slope_ratio_lateral,
                         a.slope_ratio_longitudinal, a.confidence, r.min_ratio,
                         r.utilised_adhesion, *a.probabilities),
                        (b.stamp_s, b.excitation, b.slope_ratio_lateral,
                         b.slope_ratio_longitudinal, b.confidence, g.min_ratio,
                         g.utilised_adhesion, *b.probabilities),
                        strict=True):
            assert _same(u, v), where
        assert (a.chainage_m, a.window_start_m) == (b.chainage_m, b.window_start_m)
        seen["decided" if a.excitation_ok else "unknown"] += 1
        seen["low"] += r.low
        seen["flange"] += a.flange_contact
        seen["utilised"] += math.isfinite(r.utilised_adhesion)
        seen["fits"] += math.isfinite(a.slope_ratio_lateral) + math.isfinite(
            a.slope_ratio_longitudinal)
    # the bins reach the branches the comparison is about
    assert all(v > 0 for v in seen.values()), seen


def test_compiled_windows_equal_the_readable_classifier_at_a_creep_scale_and_bank_offset():
    """Per window a creep-coefficient scale (0.6, 0.85, 1.2) and a bank offset (0, 2.5, 7):
    the compiled pass and the readable one agree window for window, and the scale and the
    offset change some windows' probabilities (they are not ignored)."""
    vehicle, track = load_vehicle(), _track()
    cfg = load_detector_config()
    presets = Detector(vehicle, track, cfg).presets
    classifier = WindowClassifier(cfg, vehicle, track, presets)
    store = BinStore()
    store.set_columns(_bins(vehicle, track, seed=3))
    store.final = store._columns["index"].size - 1
    ends = np.arange(cfg.window_bins, int(track.length_m), cfg.hop_bins, dtype=np.int64)
    starts = ends - cfg.window_bins
    scale = np.array([0.6, 0.85, 1.2])[np.arange(ends.size) % 3]
    offset = np.array([0.0, 2.5, 7.0])[(np.arange(ends.size) // 3) % 3]
    arr = store.arrays(0, int(ends[-1]))
    got = CompiledWindows(classifier).classify(arr, starts, ends, scale, offset)
    plain = CompiledWindows(classifier).classify(arr, starts, ends)
    changed = 0
    for k, (s, e) in enumerate(zip(starts.tolist(), ends.tolist(), strict=True)):
        r = classifier.classify(store.arrays(s, e), s, e, None, float(scale[k]),
                                float(offset[k]))
        a, b = r.state, got[k].state
        assert (a.condition, r.low, a.flange_contact) == (b.condition, got[k].low,
                                                          b.flange_contact), (s, e)
        for u, v in zip(a.probabilities, b.probabilities, strict=True):
            assert _same(u, v), (s, e)
        changed += a.probabilities != plain[k].state.probabilities
    assert changed > 0

"""Detector (docs/detection.md §8, §9.2) on synthetic creep-force estimate streams.

The streams are made from the contact law itself (Polach 2005 forces of a known preset at a
prescribed creepage trajectory, plus Gaussian estimate noise): the law is the independent
reference here, and every expectation (class, event extent) is set by the stream's
construction, not by running the detector.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from rail_adhesion.config import ConfigError, default_config_dir, load_yaml
from rail_adhesion.detection.detector import (
    EVENT_CLOSED,
    EVENT_OPEN,
    EVENT_UPDATE,
    AdhesionEvent,
    AdhesionState,
    Detector,
    creep_only_cant_deficiency_limit_mps2,
    detect_batch,
    detector_config_from_dict,
    load_detector_config,
    predicted_slope_ratios,
)
from rail_adhesion.detection.outputs import NORMAL_CODE
from rail_adhesion.detection.stats import mean, nanmean, quantile_linear
from rail_adhesion.physics.contact import (
    CONDITION_CODES,
    PAPER_PRESETS,
    UNKNOWN_CODE,
    AdhesionPreset,
    polach_force,
)
from rail_adhesion.physics.track import GeoOrigin, Section, Track
from rail_adhesion.physics.vehicle import load_vehicle

SPEED = 30.0
DRY, WET, LOW, VERY_LOW = (CONDITION_CODES[c] for c in ("dry", "wet", "low", "very_low"))


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


def curve_track(body_m: float = 800.0, radius_m: float = 800.0) -> Track:
    return Track([Section("straight", 100.0), Section("transition", 80.0),
                  Section("curve", body_m, radius_m=radius_m, cant_mm=120.0, direction="right"),
                  Section("transition", 80.0), Section("straight", 100.0)],
                 geo_origin=GeoOrigin(52.765, -1.23, 90.0))


def per_window_config():
    """The packaged detector without its run-level identification: for streams that are one
    condition from start to end, which that identification would take for the vehicle's
    creep coefficient (docs/detection.md "The creep coefficient identified on line", "What is
    left"); the tests using it are about each window's class."""
    return dataclasses.replace(load_detector_config(), creep_scale_identification=False,
                               bank_baseline_correction=False)


def straight_track(length_m: float = 600.0) -> Track:
    return Track([Section("straight", length_m)])


def synthetic(vehicle, track, condition_at, *, rate_hz=100.0, seed=0, s_y0=2.3e-4,
              s_x0=-2.5e-4, f_std=40.0, m_std=150.0, s_std=3e-6, presets=PAPER_PRESETS,
              wobble=0.25, creep_bias_x=None):
    """Estimate stream: creepages follow the curvature (steady-curving levels s_y0, s_x0 at
    R = 800 m, §8.3) with a ±wobble modulation; forces = Polach law of the condition at that
    creepage (left wheel (s_xL, s_y), right (−s_xL, s_y), Q = W/2, §8.2) plus white noise."""
    rng = np.random.default_rng(seed)
    x = np.arange(0.0, track.length_m, SPEED / rate_hz)
    t = x / SPEED
    shape = np.asarray(track.curvature(x)) * 800.0 * (1.0 + wobble * np.sin(2 * np.pi * x / 37.0))
    s_y, s_x = s_y0 * shape, s_x0 * shape
    names = np.asarray(condition_at(x))
    f_y = np.zeros_like(x)
    m_z = np.zeros_like(x)
    a = vehicle.half_contact_spacing_m
    q = vehicle.wheel_load_n
    for name, preset in presets.items():
        m = names == name
        if m.any():
            fxl, fyl = polach_force(s_x[m], s_y[m], q, SPEED, preset, vehicle.patch)
            fxr, fyr = polach_force(-s_x[m], s_y[m], q, SPEED, preset, vehicle.patch)
            f_y[m] = fyl + fyr
            m_z[m] = a * (fxr - fxl)
    est_sx = s_x + rng.normal(0.0, s_std, x.size)
    if creep_bias_x is not None:
        est_sx = est_sx + creep_bias_x(x)
    cov = np.tile(np.diag([f_std**2, m_std**2]), (x.size, 1, 1))
    return (t, x, f_y + rng.normal(0.0, f_std, x.size), m_z + rng.normal(0.0, m_std, x.size),
            s_y + rng.normal(0.0, s_std, x.size), est_sx, cov)


def patch_map(start, end, inside, outside="dry"):
    return lambda x: np.where((x >= start) & (x < end), inside, outside)


def states(out):
    return [o for o in out if isinstance(o, AdhesionState)]


def events(out):
    return [o for o in out if isinstance(o, AdhesionEvent)]


def in_body(s: AdhesionState, lo=190.0, hi=980.0) -> bool:
    return s.window_start_m >= lo and s.chainage_m <= hi


# --------------------------------------------------------------------------------------------
# Configuration


def test_packaged_config_loads_and_documents_every_key():
    cfg = load_detector_config()
    raw = load_yaml(default_config_dir() / "detector.yaml")["detector"]["ros__parameters"]
    text = (default_config_dir() / "detector.yaml").read_text()
    for key in raw:
        line = next(ln for ln in text.splitlines() if ln.strip().startswith(f"{key}:"))
        assert "#" in line, f"{key} has no comment"
    assert cfg.window_bins * cfg.bin_length_m == cfg.window_length_m


@pytest.mark.parametrize("key,value,needle", [
    ("window_length_mm", 30.0, "window_length_mm"),
    ("window_length_m", -5.0, "window_length_m"),
    ("window_hop_m", 2.5, "window_hop_m"),          # not a multiple of the 1 m bin? it is; >0 ok
    ("min_fit_r2", 1.5, "min_fit_r2"),
    ("open_after_windows", 0, "open_after_windows"),
    ("preset_family", "nonsense", "preset_family"),
    ("prior_probabilities", [1, 2], "prior_probabilities"),
    ("fit_intercept", "yes", "fit_intercept"),
])
def test_bad_config_names_the_key(key, value, needle):
    raw = load_yaml(default_config_dir() / "detector.yaml")
    inner = dict(raw["detector"]["ros__parameters"])
    inner[key] = value
    if key == "window_hop_m":
        inner["bin_length_m"] = 2.0  # 2.5 m is then not a whole number of bins
    with pytest.raises(ConfigError, match=needle):
        detector_config_from_dict({"detector": {"ros__parameters": inner}})


def test_missing_key_is_named():
    inner = dict(load_yaml(default_config_dir() / "detector.yaml")["detector"]["ros__parameters"])
    del inner["min_rms_creepage"]
    with pytest.raises(ConfigError, match="min_rms_creepage: missing"):
        detector_config_from_dict(inner)


# --------------------------------------------------------------------------------------------
# Preset-derived quantities (independent references)


def test_small_creepage_ratio_is_kalker_ratio(vehicle):
    """§2.3/§10 #8: secant ratio → (k_A + k_S)/2 as s → 0, both channels (pure creep)."""
    tiny = predicted_slope_ratios(1e-8, 0.0, vehicle, SPEED, PAPER_PRESETS)
    tinyx = predicted_slope_ratios(0.0, 1e-8, vehicle, SPEED, PAPER_PRESETS)
    for name, p in PAPER_PRESETS.items():
        assert tiny[name][0] == pytest.approx(p.kalker_slope_ratio, rel=1e-4)
        assert tinyx[name][1] == pytest.approx(p.kalker_slope_ratio, rel=1e-4)


def test_creep_only_limits_match_section_4_4(vehicle):
    """§4.4/§10 #22 (§6.3 defaults, V = 30 m/s): 2.55, 1.43, 0.072, 0.018 m/s²."""
    expected = {"dry": 2.55, "wet": 1.43, "low": 0.072, "very_low": 0.018}
    for name, value in expected.items():
        got = creep_only_cant_deficiency_limit_mps2(vehicle, PAPER_PRESETS[name], SPEED)
        assert got == pytest.approx(value, rel=0.03)


# --------------------------------------------------------------------------------------------
# Window classification


@pytest.mark.parametrize("condition,code", [("low", LOW), ("very_low", VERY_LOW)])
def test_low_conditions_classified_in_curve(vehicle, condition, code):
    cfg = per_window_config()
    track = curve_track()
    out = detect_batch(vehicle, track, cfg, *synthetic(vehicle, track, lambda x: np.full(
        x.shape, condition)))
    body = [s for s in states(out) if in_body(s)]
    assert len(body) > 100
    assert all(s.excitation_ok and s.condition == code for s in body)
    assert min(s.confidence for s in body) > 0.9


@pytest.mark.parametrize("condition", ["dry", "wet"])
def test_dry_wet_tied_at_small_creepage(vehicle, condition):
    """§8.3: at curving creepage ~2.5e-4, Dry and Wet share the slope: 'normal' is certain, the
    Dry/Wet split is not: the window is NORMAL, its confidence P(Dry) + P(Wet), and the
    per-condition probabilities say the split is even."""
    track = curve_track()
    out = detect_batch(vehicle, track, None, *synthetic(vehicle, track, lambda x: np.full(
        x.shape, condition)))
    body = [s for s in states(out) if in_body(s)]
    assert all(s.excitation_ok and s.condition == NORMAL_CODE for s in body)
    for s in body:
        p = s.probabilities
        assert p[DRY] + p[WET] > 0.99
        assert abs(p[DRY] - p[WET]) < 0.2
        assert s.confidence == pytest.approx(p[DRY] + p[WET])


@pytest.mark.parametrize("condition,code", [("dry", DRY), ("wet", WET)])
def test_dry_wet_separate_in_saturation(vehicle, condition, code):
    """§8.3: at |s| ~ 2e-3 the secant ratios differ (Dry 0.87, Wet 0.70, §8.2 table)."""
    track = curve_track()
    data = synthetic(vehicle, track, lambda x: np.full(x.shape, condition), s_y0=1.5e-3,
                     s_x0=1.5e-3, f_std=300.0, m_std=300.0)
    body = [s for s in states(detect_batch(vehicle, track, None, *data)) if in_body(s)]
    assert all(s.condition == code for s in body)
    assert np.median([s.confidence for s in body]) > 0.9


def test_unknown_on_zero_excitation(vehicle):
    """§8.4: ideal straight track, zero creepage and force: nothing to infer → UNKNOWN."""
    track = straight_track()
    out = detect_batch(vehicle, track, None, *synthetic(vehicle, track, lambda x: np.full(
        x.shape, "low")))
    st = states(out)
    assert len(st) > 50
    assert all(s.condition == UNKNOWN_CODE and not s.excitation_ok for s in st)
    assert all(s.probabilities == (0.0, 0.0, 0.0, 0.0) and s.confidence == 0.0 for s in st)
    assert not events(out)


def test_irregularity_on_straight_does_not_look_low(vehicle):
    """§8.4: on straight track the s_xL estimate misses −λ y_t/r0, which is uncorrelated with
    the creep moment; the detector must not read the errors-in-variables bias as LOW."""
    track = straight_track(800.0)
    rng = np.random.default_rng(3)
    lam, r0 = vehicle.conicity, vehicle.rolling_radius_m
    phases = rng.uniform(0, 2 * np.pi, 3)

    def y_t(x):  # a few mm of long-wave alignment
        return sum(1.5e-3 * np.cos(2 * np.pi * x / w + p) for w, p in zip((23.0, 41.0, 67.0),
                                                                          phases, strict=True))

    base = synthetic(vehicle, track, lambda x: np.full(x.shape, "dry"), s_y0=0.0, s_x0=0.0)
    t, x = base[0], base[1]
    # Dry dynamic creep response to the irregularity (in the forces and the s_y estimate) ...
    s_y = 3e-5 * np.sin(2 * np.pi * x / 23.0 + phases[0])
    s_x = 2e-5 * np.sin(2 * np.pi * x / 41.0 + phases[1])
    fxl, fyl = polach_force(s_x, s_y, vehicle.wheel_load_n, SPEED, PAPER_PRESETS["dry"],
                            vehicle.patch)
    fxr, fyr = polach_force(-s_x, s_y, vehicle.wheel_load_n, SPEED, PAPER_PRESETS["dry"],
                            vehicle.patch)
    a = vehicle.half_contact_spacing_m
    f_y = fyl + fyr + rng.normal(0, 40.0, x.size)
    m_z = a * (fxr - fxl) + rng.normal(0, 150.0, x.size)
    # ... but the s_xL estimate carries the unmeasured geometry offset (§8.4)
    est_sx = s_x - lam * y_t(x) / r0
    out = detect_batch(vehicle, track, None, t, x, f_y, m_z, s_y + rng.normal(0, 3e-6, x.size),
                       est_sx, base[6])
    st = states(out)
    assert not any(s.condition in (LOW, VERY_LOW) for s in st)
    assert all(math.isnan(s.slope_ratio_longitudinal) for s in st)
    ok = [s for s in st if s.excitation_ok]
    assert len(ok) > 50  # the lateral channel still works (and says normal)
    assert all(s.condition in (DRY, WET, NORMAL_CODE) for s in ok)
    assert not events(out)
    # Without the curvature gate the same data would indeed look low: the caveat is real.
    cfg = dataclasses.replace(load_detector_config(), longitudinal_min_curvature_per_m=0.0,
                              min_fit_r2=0.0)
    lowish = [s for s in states(detect_batch(vehicle, track, cfg, t, x, f_y, m_z, s_y, est_sx))
              if math.isfinite(s.slope_ratio_longitudinal)]
    assert np.median([s.slope_ratio_longitudinal for s in lowish]) < 0.3


# --------------------------------------------------------------------------------------------
# Events


def _one_event(out):
    ev = events(out)
    ids = {e.event_id for e in ev}
    assert ids == {1}, ev
    assert ev[0].status == EVENT_OPEN and ev[-1].status == EVENT_CLOSED
    assert all(e.status == EVENT_UPDATE for e in ev[1:-1])
    return ev[-1]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_low_patch_in_dry_curve_gives_one_localised_event(vehicle, seed):
    track = curve_track()
    start, end = 503.0, 563.0
    out = detect_batch(vehicle, track, None, *synthetic(vehicle, track,
                                                        patch_map(start, end, "low"), seed=seed))
    closed = _one_event(out)
    assert closed.condition == LOW
    assert abs(closed.start_chainage_m - start) <= 10.0
    assert abs(closed.end_chainage_m - end) <= 10.0
    assert closed.confidence > 0.8
    assert closed.min_slope_ratio < 0.5
    lat, lon = track.latlon(closed.start_chainage_m)
    assert (closed.latitude_deg, closed.longitude_deg) == (float(lat), float(lon))
    assert math.isfinite(closed.end_latitude_deg) and closed.end_longitude_deg > -1.23


def test_very_low_distinguished_from_low(vehicle):
    track = curve_track()
    out = detect_batch(vehicle, track, None, *synthetic(
        vehicle, track, lambda x: np.select([(x >= 300) & (x < 400), (x >= 650) & (x < 750)],
                                            ["very_low", "low"], "dry")))
    closed = [e for e in events(out) if e.status == EVENT_CLOSED]
    assert [e.event_id for e in closed] == [1, 2]
    assert [e.condition for e in closed] == [VERY_LOW, LOW]
    assert closed[0].min_slope_ratio < closed[1].min_slope_ratio


def test_hysteresis_prevents_chattering(vehicle):
    """A patch broken by short dry gaps (windows flip between LOW and normal) is one event."""
    track = curve_track()

    gap_m = 0.4 * load_detector_config().window_length_m  # short against a window

    def cond(x):
        inside = (x >= 350) & (x < 750)
        gap = ((x - 350) % 45.0) > 45.0 - gap_m  # dry gaps every 45 m
        return np.where(inside & ~gap, "low", "dry")

    data = synthetic(vehicle, track, cond)
    out = detect_batch(vehicle, track, None, *data)
    codes = [s.condition for s in states(out) if 350 <= s.chainage_m <= 780]
    flips = sum(1 for a, b in itertools.pairwise(codes)
                if (a in (LOW, VERY_LOW)) != (b in (LOW, VERY_LOW)))
    assert flips >= 4  # the window stream does chatter ...
    closed = [e for e in events(out) if e.status == EVENT_CLOSED]
    assert len(closed) == 1  # ... the events do not
    # and with no hysteresis (close after 1 window, open after 1) they would
    cfg = dataclasses.replace(load_detector_config(), close_after_windows=1,
                              open_after_windows=1, min_event_length_m=0.0)
    assert len([e for e in events(detect_batch(vehicle, track, cfg, *data))
                if e.status == EVENT_CLOSED]) > 1


def test_no_false_alarms_on_long_dry_runs(vehicle):
    track = Track([Section("straight", 100.0), Section("transition", 60.0),
                   Section("curve", 1200.0, radius_m=800.0, cant_mm=120.0, direction="right"),
                   Section("transition", 60.0), Section("straight", 200.0),
                   Section("transition", 60.0),
                   Section("curve", 1200.0, radius_m=800.0, cant_mm=120.0, direction="left"),
                   Section("transition", 60.0), Section("straight", 100.0)])
    for seed in range(3):
        out = detect_batch(vehicle, track, None, *synthetic(
            vehicle, track, lambda x: np.full(x.shape, "dry"), seed=seed, f_std=120.0,
            m_std=400.0, s_std=1e-5))
        assert not events(out)
        assert not any(s.condition in (LOW, VERY_LOW) for s in states(out))


def test_event_closed_at_end_of_run(vehicle):
    track = curve_track(body_m=400.0)
    data = synthetic(vehicle, track, lambda x: np.where(x >= 400.0, "low", "dry"))
    # cut the run inside the curve body, while the patch is still under the wheel
    cut = data[1] < 560.0
    out = detect_batch(vehicle, track, None, *(d[cut] for d in data))
    closed = _one_event(out)
    assert closed.end_chainage_m <= 560.0 and abs(closed.start_chainage_m - 400.0) <= 10.0


def test_thresholds_follow_the_presets(vehicle):
    """Nothing is hard-coded: swapping the Low and Very Low parameter sets swaps the verdict."""
    track = curve_track()
    data = synthetic(vehicle, track, lambda x: np.full(x.shape, "low"))
    swapped = dict(PAPER_PRESETS, low=PAPER_PRESETS["very_low"], very_low=PAPER_PRESETS["low"])
    body = [s for s in states(detect_batch(vehicle, track, per_window_config(), *data,
                                           presets=swapped)) if in_body(s)]
    assert all(s.condition == VERY_LOW for s in body)
    # a "low" preset with a slope ratio of 0.9 makes the same Dry-like data ambiguous/low
    soft = dict(PAPER_PRESETS, low=AdhesionPreset("soft", 0.9, 0.9, 0.3, 0.4, 0.2))
    dry = synthetic(vehicle, track, lambda x: np.full(x.shape, "dry"), s_y0=0.0, s_x0=-2e-3,
                    m_std=300.0)
    p_default = np.mean([s.probabilities[LOW] for s in states(detect_batch(
        vehicle, track, None, *dry)) if in_body(s)])
    p_soft = np.mean([s.probabilities[LOW] for s in states(detect_batch(
        vehicle, track, None, *dry, presets=soft)) if in_body(s)])
    assert p_default < 0.01 < p_soft


# --------------------------------------------------------------------------------------------
# Flange contact (§4.4, §8.5)


def test_flange_contact_lateral_excluded_and_low_detected(vehicle):
    """Low in a curve above its creep-only a_nc limit: the wheelset flanges, F̂_y = creep +
    flange ≈ the Dry-like total lateral force, while M̂_z saturates at the Low level."""
    track = curve_track()
    low, dry = PAPER_PRESETS["low"], PAPER_PRESETS["dry"]
    base = synthetic(vehicle, track, patch_map(500.0, 600.0, "low"))
    t, x = base[0], base[1]
    inside = (x >= 500.0) & (x < 600.0)
    s_y = np.where(inside, 2.1e-4, 2.3e-4) * np.asarray(track.curvature(x)) * 800.0
    s_x = np.where(inside, -1.3e-3, -2.5e-4) * np.asarray(track.curvature(x)) * 800.0
    a, q = vehicle.half_contact_spacing_m, vehicle.wheel_load_n
    f_y, m_z = np.zeros_like(x), np.zeros_like(x)
    for preset, m in ((dry, ~inside), (low, inside)):
        fxl, fyl = polach_force(s_x[m], s_y[m], q, SPEED, preset, vehicle.patch)
        fxr, fyr = polach_force(-s_x[m], s_y[m], q, SPEED, preset, vehicle.patch)
        f_y[m], m_z[m] = fyl + fyr, a * (fxr - fxl)
    m_t = vehicle.total_mass_kg
    a_nc = np.asarray(track.cant_deficiency_mps2(x, SPEED))
    f_y[inside] = -m_t * a_nc[inside]  # what the estimator reports: creep + flange (§7.2)
    rng = np.random.default_rng(5)
    f_y += rng.normal(0, 40.0, x.size)
    m_z += rng.normal(0, 150.0, x.size)
    out = detect_batch(vehicle, track, None, t, x, f_y, m_z, s_y, s_x)
    mid = [s for s in states(out) if s.window_start_m >= 510 and s.chainage_m <= 595]
    assert mid and all(s.flange_contact and s.condition == LOW for s in mid)
    assert all(math.isnan(s.slope_ratio_lateral) for s in mid)
    closed = _one_event(out)
    assert closed.condition == LOW and abs(closed.start_chainage_m - 500.0) <= 10.0
    # a caller's flange hint alone also flags the window
    hint = inside.copy()
    out2 = detect_batch(vehicle, track, None, *synthetic(vehicle, track,
                                                         patch_map(500.0, 600.0, "low")),
                        flange_hint=hint)
    assert all(s.flange_contact for s in states(out2) if 505 <= s.window_start_m
               and s.chainage_m <= 595)


# --------------------------------------------------------------------------------------------
# Streaming = batch


def test_batch_equals_streaming(vehicle):
    track = curve_track()
    data = synthetic(vehicle, track, patch_map(480.0, 560.0, "very_low"), seed=9)
    hint = np.zeros(data[0].size, dtype=object)
    hint[:] = None
    hint[(data[1] > 700) & (data[1] < 720)] = True
    batch = detect_batch(vehicle, track, None, *data, flange_hint=hint)
    det = Detector(vehicle, track)
    stream = []
    for k in range(data[0].size):
        stream += det.update(data[0][k], data[1][k], data[2][k], data[3][k], data[4][k],
                             data[5][k], covariance=data[6][k], flange_hint=hint[k])
    stream += det.finish()
    assert len(events(stream)) >= 3
    assert len(stream) == len(batch)
    for a, b in zip(stream, batch, strict=True):
        assert type(a) is type(b)
        for fa, fb in zip(dataclasses.astuple(a), dataclasses.astuple(b), strict=True):
            assert fa == fb or (isinstance(fa, float) and math.isnan(fa) and math.isnan(fb))


def test_stream_rejects_decreasing_chainage(vehicle):
    det = Detector(vehicle, curve_track())
    det.update(0.0, 10.0, 0.0, 0.0, 0.0, 0.0)
    assert det.update(0.1, 9.0, 0.0, 0.0, 0.0, 0.0) == []
    assert det.rejected_samples == 1


# --------------------------------------------------------------------------------------------
# End to end: truth simulator → sensors → Kalman–Bucy estimator → detector


@pytest.mark.parametrize("contact", [
    "earlier",
    pytest.param("current", marks=pytest.mark.xfail(
        strict=True, reason="with each wheel's force limited to μQ (physics.md §2.5) the "
        "Low patch drives the wheelset from 3 mm to 6-7 mm and back; the estimator's common "
        "lateral mode is held only by the pseudo-measurement and the cant-deficiency error "
        "state (estimator.md §7.2), which takes part of that shift and lets it go slowly: 80 m "
        "after the patch ŷ is 1.4 mm inside the truth (ŝ_xL +4.2e-4 against -0.4e-4), the "
        "event turns Very Low and a second one follows the patch (375-395 m). A faster state "
        "(q >= 1e-6) passes this case but ends the earlier contact's event 22-46 m late. An "
        "estimator matter, not a detector setting (detection.md 'Detection under mismatch')")),
])
def test_end_to_end_low_patch_near_balanced_speed(contact):
    """§5.2: at 26 m/s in the R = 800 m, 120 mm curve |a_nc| = 0.06 m/s² < 0.072 (Low's
    creep-only limit, §4.4, derived with the friction-free linear spin), so a Low patch stays
    on the tread with the earlier contact (no friction limit, frictionless flange), on which
    the detector was tuned. Noise-free sensors (the sensor biases are the estimator's
    business, not the detector's)."""
    pytest.importorskip("rail_adhesion.estimation.estimator")
    from rail_adhesion.estimation.estimator import CreepForceEstimator
    from rail_adhesion.scenario.loader import scenario_from_dict
    from rail_adhesion.sim.dynamics import Simulator
    from rail_adhesion.sim.sensors import SensorSuite

    sc = scenario_from_dict({
        "name": "e2e", "seed": 3, "speed_mps": 26.0,
        "track": {"sections": [
            {"kind": "straight", "length_m": 100}, {"kind": "transition", "length_m": 60},
            {"kind": "curve", "length_m": 400, "radius_m": 800, "cant_mm": 120,
             "direction": "right"},
            {"kind": "transition", "length_m": 60}, {"kind": "straight", "length_m": 100}],
            "irregularity": {"kind": "none"}},
        "adhesion": {"default": "dry",
                     "patches": [{"start_m": 300, "end_m": 360, "condition": "low"}]},
        "sensors": {"rate_hz": 200, "noise_scale": 0.0}}, base_dir=default_config_dir())
    if contact == "earlier":
        v = dataclasses.replace(sc.vehicle, limit_to_friction=False, flange_friction=0.0)
        sc = dataclasses.replace(sc, vehicle=v, truth_vehicle=v)
    truth = Simulator.from_scenario(sc).run()
    meas = SensorSuite.from_scenario(sc).measure(truth)
    names = ["wheelset_gyro", "wheelset_accelerometer", "bogie_accelerometer",
             "suspension_lateral_deflection", "suspension_yaw_deflection"]
    est = CreepForceEstimator(sc.vehicle, track=sc.track,
                              sensor_rates_hz={n: sc.sensors.rate_hz for n in names})
    det = Detector(sc.vehicle, sc.track)
    out = []
    for k in range(len(truth)):
        e = est.process_many({n: float(meas[n][k]) for n in names}, float(truth.t_s[k]),
                             float(meas["odometry_chainage"][k]),
                             float(meas["odometry_speed"][k]))
        out += det.update(e.t_s, e.chainage_m, e.lateral_force_n, e.yaw_moment_nm,
                          e.creepage_lateral, e.creepage_longitudinal_left,
                          covariance=e.force_covariance)
    out += det.finish()
    closed = _one_event(out)
    assert closed.condition == LOW
    assert abs(closed.start_chainage_m - 300.0) <= 10.0
    assert abs(closed.end_chainage_m - 360.0) <= 10.0
    dry_body = [s for s in states(out) if s.window_start_m >= 180 and s.chainage_m <= 290]
    # not Low nor Very Low (NORMAL: Dry or Wet where the evidence cannot tell which)
    assert dry_body and all(s.condition in (DRY, WET, NORMAL_CODE) for s in dry_body)


def test_creepage_noise_correction_undoes_errors_in_variables_attenuation(vehicle):
    """§8.4: white noise of variance σ² on the bin-mean ŝ_y attenuates the origin-fit slope by
    S/(S + nσ²), S = Σ s² (classical errors in variables). Dry at s_y ≈ 2.3e-4 has a secant
    ratio of 0.999 (§8.2 table at 2e-4); with σ_bin² = 0.5·mean(s²) the uncorrected ratio is
    ≈ 1/(1 + 0.5) ≈ 0.67 and the moment correction restores ≈ 1."""
    track = curve_track()
    rate, bin_m = 100.0, 1.0
    per_bin = bin_m / (SPEED / rate)
    mean_s2 = (2.3e-4) ** 2 * (1.0 + 0.25**2 / 2.0)  # wobble ±25 % (sin²: mean 1/2)
    s_std = math.sqrt(0.5 * mean_s2 * per_bin)
    data = synthetic(vehicle, track, patch_map(0, 0, "dry"), rate_hz=rate, s_std=s_std,
                     f_std=5.0, seed=4)
    base = dataclasses.replace(load_detector_config(), min_fit_r2=0.0, min_signal_fraction=0.2,
                               bin_length_m=bin_m)
    medians = {}
    for corr in (False, True):
        cfg = dataclasses.replace(base, creepage_noise_correction=corr)
        out = states(detect_batch(vehicle, track, cfg, *data))
        r = [s.slope_ratio_lateral for s in out if in_body(s)
             and math.isfinite(s.slope_ratio_lateral)]
        assert len(r) > 50
        medians[corr] = float(np.median(r))
    assert medians[False] == pytest.approx(1.0 / (1.0 + 0.5 / (1.0 + 0.25**2 / 2.0)) * 0.999,
                                           abs=0.08)
    assert medians[True] == pytest.approx(0.999, abs=0.1)


def _bank_columns(x, low_inside, ll_gap=2.0, nis=5.0):
    """Response-bank outputs per sample: log-likelihoods favouring {Low, Very Low} by ll_gap
    per sample where ``low_inside`` (else {Dry, Wet}), NIS ``nis`` for every hypothesis."""
    ll = np.where(low_inside[:, None], [[0.0, 0.0, ll_gap, ll_gap]],
                  [[ll_gap, ll_gap, 0.0, 0.0]])
    return ll, np.full((x.size, 4), float(nis))


def test_response_bank_decides_normal_against_low(vehicle):
    """The slope fits see Dry everywhere (Dry forces), the bank's raw-reading likelihood says
    Low over 300-400 m: the window classes and the event follow the bank (between the pairs),
    and the bank is ignored when its NIS says no hypothesis fits (flange, faults)."""
    track = curve_track()
    t, x, f_y, m_z, s_y, s_x, cov = synthetic(vehicle, track, lambda x: np.full(x.shape, "dry"))
    inside = (x >= 300) & (x < 400)
    ll, nis = _bank_columns(x, inside)
    out = detect_batch(vehicle, track, None, t, x, f_y, m_z, s_y, s_x, cov,
                       response_log_likelihood=ll, response_nis=nis)
    closed = [e for e in events(out) if e.status == EVENT_CLOSED]
    assert len(closed) == 1
    assert abs(closed[0].start_chainage_m - 300) <= 10 and abs(closed[0].end_chainage_m - 400) <= 10
    assert closed[0].condition in (LOW, VERY_LOW)
    # without the bank: nothing; with a bank whose every hypothesis misfits: nothing either
    assert not events(detect_batch(vehicle, track, None, t, x, f_y, m_z, s_y, s_x, cov))
    cfg = load_detector_config()
    _, bad_nis = _bank_columns(x, inside, nis=cfg.response_max_nis_ratio * 5 * 1.5)
    assert not events(detect_batch(vehicle, track, None, t, x, f_y, m_z, s_y, s_x, cov,
                                   response_log_likelihood=ll, response_nis=bad_nis))
    # streaming and batch agree with the bank inputs too
    det = Detector(vehicle, track)
    stream = []
    for k in range(x.size):
        stream += det.update(t[k], x[k], f_y[k], m_z[k], s_y[k], s_x[k], cov[k],
                             response_log_likelihood=ll[k], response_nis=nis[k])
    stream += det.finish()
    assert stream == out


def test_quantile_matches_numpy_bit_for_bit():
    """The window's force quantile (a sort and numpy's lerp) equals np.quantile exactly."""
    rng = np.random.default_rng(8)
    for n in range(1, 41):
        for q in (0.0, 0.1, 0.5, 0.75, 0.9, 0.95, 1.0):
            for scale in (1.0, 1e4):
                v = np.abs(rng.normal(0.0, scale, n))
                assert quantile_linear(v, q) == float(np.quantile(v, q)), (n, q)
    ties = np.array([3.0, 1.0, 3.0, 3.0, 2.0])
    assert quantile_linear(ties, 0.9) == float(np.quantile(ties, 0.9))


def test_window_means_match_numpy_bit_for_bit():
    """The detector's mean helpers equal np.mean / np.nanmean exactly (sizes of a window and
    beyond the pairwise-summation block)."""
    rng = np.random.default_rng(9)
    for n in (1, 2, 7, 8, 9, 20, 41, 128, 129, 1000):
        v = rng.normal(0.0, 1e3, n) * rng.uniform(0.0, 1.0, n) ** 3
        assert mean(v) == float(np.mean(v)), n
        assert mean(v[::2]) == float(np.mean(v[::2])), n
        w = v.copy()
        w[rng.uniform(size=n) < 0.3] = np.nan
        w[0] = 1.5
        assert nanmean(w) == float(np.nanmean(w)), n

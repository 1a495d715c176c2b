"""The traction/braking evidence (docs/detection.md §8.6) and the longitudinal channel of the
estimator (physics.md §4.6) against hand calculations."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rail_adhesion.config import ConfigError
from rail_adhesion.detection.braking import BrakingEvidence, braking_bin_sums
from rail_adhesion.detection.settings import detector_config_from_dict, load_detector_config
from rail_adhesion.estimation.longitudinal import LongitudinalChannel
from rail_adhesion.physics.contact import PAPER_PRESETS
from rail_adhesion.physics.vehicle import load_vehicle

DRY, WET, LOW, VERY_LOW = range(4)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


@pytest.fixture(scope="module")
def evidence(vehicle):
    return BrakingEvidence(load_detector_config(), vehicle, PAPER_PRESETS)


def _polach_force(s, q_n, speed_mps, patch, preset):
    """The §2.1 Polach force of a pure longitudinal creepage, written out here."""
    mu = preset.mu0 * ((1.0 - preset.a_ratio) * math.exp(-preset.b_spm * speed_mps * s)
                       + preset.a_ratio)
    eps = math.pi * patch.shear_modulus_pa * patch.semi_axis_x_m * patch.semi_axis_y_m \
        * patch.c11 * s / (4.0 * q_n * mu)
    return 2.0 * q_n * mu / math.pi * (preset.k_a * eps / (1.0 + (preset.k_a * eps) ** 2)
                                       + math.atan(preset.k_s * eps))


def _wheel_force_with_spin(s, q_n, speed_mps, vehicle, preset):
    """The longitudinal force of a wheel at creepage s with the conicity spin sin δ0/r0:
    the Polach force, the linear spin term f23 φ beside it, the pair scaled back to μ(w)Q
    (physics.md §2.5 "Friction limit", §4.6 "Sliding force"), written out here."""
    mu = preset.mu0 * ((1.0 - preset.a_ratio) * math.exp(-preset.b_spm * speed_mps * s)
                       + preset.a_ratio)
    fx = _polach_force(s, q_n, speed_mps, vehicle.patch, preset)
    fy = vehicle.patch.f23_nm * math.sin(vehicle.contact_angle_rad) / vehicle.rolling_radius_m
    return fx * min(1.0, mu * q_n / math.hypot(fx, fy))


def test_held_brake_on_dry_excludes_low(vehicle, evidence):
    """1.0 m/s² held on Dry at 20 m/s: m_t a / 2 per wheel at the creepage the Dry curve gives
    for it (bisection here); Low and Very Low cannot give that force at that creepage."""
    q = 0.5 * vehicle.axle_load_n
    m_t = vehicle.wheelset_mass_kg + vehicle.suspended_mass_kg
    f_w = 0.5 * m_t * 1.0
    lo, hi = 0.0, 5e-3
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _polach_force(mid, q, 20.0, vehicle.patch,
                                            PAPER_PRESETS["dry"]) < f_w else (lo, mid)
    ll = evidence.window_loglik(f_w, 0.5 * (lo + hi), 20.0, 0.0)
    assert ll[DRY] == pytest.approx(0.0, abs=1e-6)
    assert ll[WET] > -1.0  # 6.0 against 5.9e-4: tied in service braking (§8.3)
    assert ll[LOW] < -20.0 and ll[VERY_LOW] < -20.0


def test_slide_on_low_tells_low_from_very_low(vehicle, evidence):
    """A slide at 3 % creepage on Low at 20 m/s: the rails give Low's sliding force with the
    conicity spin sharing the friction limit (written out here, μ(w) of eq 6): less than half
    the pure-longitudinal curve's; Very Low gives a third of it, Dry and Wet many times more."""
    q = 0.5 * vehicle.axle_load_n
    f_w = _wheel_force_with_spin(0.03, q, 20.0, vehicle, PAPER_PRESETS["low"])
    assert 0.018 * q < f_w < 0.026 * q
    assert f_w < 0.5 * _polach_force(0.03, q, 20.0, vehicle.patch, PAPER_PRESETS["low"])
    assert _wheel_force_with_spin(0.03, q, 20.0, vehicle, PAPER_PRESETS["very_low"]) < f_w / 3
    ll = evidence.window_loglik(f_w, 0.03, 20.0, 0.0)
    assert int(np.argmax(ll)) == LOW
    assert ll[VERY_LOW] < -3.0
    assert ll[DRY] < -25.0 and ll[WET] < -25.0
    # with WSP acting (a demand of 5.7 kN per wheel that Low cannot carry): still Low
    ll = evidence.window_loglik(f_w, 0.03, 20.0, 0.5, demand_wheel_n=5700.0)
    assert ll[LOW] == pytest.approx(0.0, abs=1e-9)
    assert ll[VERY_LOW] < -3.0
    assert ll[DRY] < -25.0 and ll[WET] < -25.0


def test_wsp_counts_against_presets_that_carry_the_demand(vehicle):
    """The same held-brake point with and without WSP (no penalty bound): the factor applies
    to Dry and Wet (peak far above a 5.7 kN demand per wheel), not to Low and Very Low (peak
    below it)."""
    import dataclasses

    cfg = dataclasses.replace(load_detector_config(), braking_max_penalty=1e9)
    evidence = BrakingEvidence(cfg, vehicle, PAPER_PRESETS)
    args = (5400.0, 6.2e-4, 20.0)
    without = evidence.window_loglik(*args, 0.0)
    with_wsp = evidence.window_loglik(*args, 0.3, demand_wheel_n=5700.0)
    drop = without - with_wsp
    peak = evidence.max_force(20.0)
    assert peak[LOW] < 5700.0 < peak[WET]
    assert with_wsp[LOW] == without[LOW] and with_wsp[VERY_LOW] == without[VERY_LOW]
    assert drop[DRY] == pytest.approx(math.log(1.0 / cfg.braking_wsp_factor))
    assert drop[WET] == pytest.approx(math.log(1.0 / cfg.braking_wsp_factor))


def test_stream_bins_equal_batch_bins(vehicle):
    cfg = load_detector_config()
    rng = np.random.default_rng(3)
    n = 500
    lon = np.column_stack([20 + rng.normal(0, 1, n), rng.normal(0, 0.1, n),
                           -8000 + rng.normal(0, 500, n), 4e-4 + rng.normal(0, 1e-4, n),
                           np.where(rng.random(n) < 0.3, -100.0, -9000.0),
                           (rng.random(n) < 0.2).astype(float)])
    lon[7, 0] = np.nan
    bins = np.sort(rng.integers(0, 12, n))
    stream = BrakingEvidence(cfg, vehicle, PAPER_PRESETS)
    for b, row in zip(bins.tolist(), lon.tolist(), strict=True):
        stream.add(b, row)
    index, sums = braking_bin_sums(cfg, bins.astype(float), lon)
    assert sorted(stream._bins) == index.tolist()
    for k, row in zip(index.tolist(), sums.tolist(), strict=True):
        assert stream._bins[k] == row  # the same additions in the same order
    assert sums[:, 0].sum() == n - 1


def test_bad_braking_setting_names_the_key():
    from rail_adhesion.config import default_config_dir, load_yaml

    d = load_yaml(default_config_dir() / "detector.yaml")
    d["detector"]["ros__parameters"]["braking_wsp_factor"] = 2.0
    with pytest.raises(ConfigError, match="braking_wsp_factor"):
        detector_config_from_dict(d)


def test_channel_learns_the_reference_bias_while_coasting(vehicle):
    """Coasting at 25 m/s with a +0.05 m/s reference bias, then a gap and a stop: ξ̂ near 0
    while coasting (the bias learnt), restart after the gap, NaN only below V_min."""
    r0 = vehicle.rolling_radius_m
    ch = LongitudinalChannel(vehicle, 0.05**2, 0.002)
    rng = np.random.default_rng(1)
    outs = []
    for k in range(3000):
        v = 25.0
        outs.append(ch.update(k * 2_000_000, v + 0.05 + rng.normal(0, 0.05), v / r0, 0.0,
                              False))
    assert ch.bias_mps == pytest.approx(0.05, abs=0.005)
    assert abs(np.mean([o.creepage for o in outs[-500:]])) < 2e-4  # bias/V would be 2e-3
    after = ch.update(3000 * 2_000_000 + 2_000_000_000, 0.0, 0.0, -5000.0, False)
    assert ch.restarts == 1
    assert math.isnan(after.creepage) and math.isnan(after.force_n)
    assert after.demand_force_n == -5000.0


def test_generated_braking_profiles(tmp_path):
    """generate-suite --profile braking: the routes, patches and sensors of the constant-speed
    suite; one brake whose deceleration (v² linear in chainage, physics.md §5.4) is within the
    service range, starting 20–80 m before the first patch it can reach; every file loads."""
    from rail_adhesion.config import load_yaml
    from rail_adhesion.scenario.generate import generate_suite

    braking = generate_suite(tmp_path / "b", 8, seed=9, profile="braking")
    constant = generate_suite(tmp_path / "c", 8, seed=9)
    for pb, pc in zip(braking, constant, strict=True):
        b, c = load_yaml(pb), load_yaml(pc)
        assert b["track"] == c["track"] and b["adhesion"] == c["adhesion"]
        points = b["speed_profile"]
        assert points[0]["speed_mps"] == points[1]["speed_mps"] == c["speed_mps"]
        p1, p2 = points[1], points[2]
        decel = (p1["speed_mps"] ** 2 - p2["speed_mps"] ** 2) / (
            2.0 * (p2["chainage_m"] - p1["chainage_m"]))
        assert 0.6 - 1e-3 <= decel <= 1.2 + 1e-3
        if any(p["start_m"] - 80.0 >= 650.0 for p in b["adhesion"]["patches"]):
            leads = [p["start_m"] - p1["chainage_m"] for p in b["adhesion"]["patches"]]
            assert any(20.0 - 0.1 <= lead <= 80.0 + 0.1 for lead in leads)


def test_longitudinal_filter_on_a_speed_ramp_matches_the_closed_form(vehicle):
    """Noise-free reference speed on a ramp V = 30 − 1.0 t (and a tachometer at ξ = 6e-4):
    after settling the two-state filter's acceleration is the ramp's, −1.0 m/s², its speed
    the ramp's, F̂_x = m_t·(−1.0) + R(V) with the Davis form written out here, and ξ̂ = 6e-4;
    the same at 100 Hz and at 1 kHz (a step ten times finer)."""
    lon = vehicle.longitudinal
    m_t = vehicle.wheelset_mass_kg + vehicle.suspended_mass_kg
    r0 = vehicle.rolling_radius_m
    for rate_hz in (100.0, 1000.0):
        dt = 1.0 / rate_hz
        ch = LongitudinalChannel(vehicle, 1e-6, dt, calibration_min_s=0.5)
        n_coast = int(1.0 * rate_hz)
        for k in range(n_coast):  # cruising at 30 m/s, no demand: the calibration
            ch.update(round(k * dt * 1e9), 30.0, 30.0 / r0, 0.0, False)
        for k in range(int(10.0 * rate_hz)):
            t = k * dt
            v = 30.0 - 1.0 * t
            out = ch.update(round((n_coast + k) * dt * 1e9), v, v * (1.0 - 6e-4) / r0,
                            -11000.0, False)
        resistance = lon.davis_a_n + lon.davis_b_nspm * v + lon.davis_c_ns2pm2 * v * v
        assert out.accel_mps2 == pytest.approx(-1.0, abs=1e-3)
        assert out.speed_mps == pytest.approx(v, abs=1e-3)
        assert out.force_n == pytest.approx(-m_t + resistance, abs=0.002 * m_t)
        assert out.creepage == pytest.approx(6e-4, abs=2e-6)

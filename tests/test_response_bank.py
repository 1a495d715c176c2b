"""Dynamic-response likelihood bank (rail_adhesion.estimation.response_bank): model against §4.3 and
§5.3 closed forms, and discrimination on simulated runs whose true adhesion is known."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from rail_adhesion.estimation.estimator import TrackInputs
from rail_adhesion.estimation.model import augmented_model
from rail_adhesion.estimation.response_bank import (
    BANK_SENSORS,
    QT,
    YT,
    ResponseBank,
    ResponseBankConfig,
    bank_model,
    tangent_slope_ratio,
)
from rail_adhesion.physics.contact import preset_family
from rail_adhesion.physics.track import GERMAN_SPECTRUM
from rail_adhesion.physics.vehicle import load_vehicle
from rail_adhesion.pipeline.engine import simulate
from rail_adhesion.scenario.loader import scenario_from_dict
from rail_adhesion.sim.dynamics import linear_input_matrix, linear_state_matrix


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


def test_creep_terms_are_the_linearised_model_of_section_4_3(vehicle):
    """Without the irregularity and residual states, A and B are §4.3 (dynamics.linear_*),
    apart from the roll-rate factor (1 + r0 dφ/dy) of s_y (§3.2 eq 8')."""
    v, r = 30.0, 0.4
    a, b, *_ = bank_model(vehicle, v, r, ResponseBankConfig())
    ref_a = linear_state_matrix(vehicle, v, r)
    rho = augmented_model(vehicle).roll_per_m
    f22 = r * vehicle.patch.f22_n
    ref_a[1, 1] -= 2.0 * f22 * vehicle.rolling_radius_m * rho / (v * vehicle.wheelset_mass_kg)
    np.testing.assert_allclose(a[:6, :6], ref_a, rtol=1e-12, atol=1e-9)
    # inputs: §4.3 has u = [a_nc, κ, d(Vκ)/dt]; the bank takes Vκ in the middle column
    ref_b = linear_input_matrix(vehicle, r)
    np.testing.assert_allclose(b[:6, 0], ref_b[:, 0], rtol=1e-12)
    np.testing.assert_allclose(b[:6, 1] * v, ref_b[:, 1], rtol=1e-12)
    np.testing.assert_allclose(b[:6, 2], ref_b[:, 2], rtol=1e-12)


def test_irregularity_state_has_the_german_spectrum_variance(vehicle):
    """Stationary var(y_t) of the shaping filter = ∫₀^∞ S_a dΩ = A Ω_c π / (2 Ω_r (Ω_r + Ω_c))
    (§5.3, partial fractions), at any speed."""
    oc, orr = GERMAN_SPECTRUM["omega_c"], GERMAN_SPECTRUM["omega_r"]
    for level in ("low", "high"):
        amp = GERMAN_SPECTRUM["A_alignment"][level]
        expected = amp * oc * math.pi / (2.0 * orr * (orr + oc))
        for v in (15.0, 40.0):
            a, _, gqg, *_ = bank_model(vehicle, v, 1.0, ResponseBankConfig(
                irregularity_level=level))
            idx = [YT, QT]
            p = solve_continuous_lyapunov(a[np.ix_(idx, idx)], -gqg[np.ix_(idx, idx)])
            assert p[0, 0] == pytest.approx(expected, rel=1e-9)


def test_tangent_ratio_limits(vehicle):
    """(k_A + k_S)/2 at zero creepage (§2.3); falls as the preset saturates, faster for
    lower friction (Low below Dry at every creepage)."""
    fam = preset_family("paper")
    for name, preset in fam.items():
        assert tangent_slope_ratio(preset, vehicle, 0.0) == preset.kalker_slope_ratio
        assert tangent_slope_ratio(preset, vehicle, 1e-6) == pytest.approx(
            preset.kalker_slope_ratio, rel=2e-3), name
    for s in (2e-4, 5e-4, 1e-3):
        r = {c: tangent_slope_ratio(fam[c], vehicle, s) for c in fam}
        assert r["very_low"] < r["low"] < r["wet"] <= r["dry"] < 1.0


def _scenario(condition: str, seed: int = 7) -> dict:
    return {
        "name": f"bank_{condition}", "seed": seed, "speed_mps": 30.0,
        "track": {"sections": [{"kind": "straight", "length_m": 240.0}],
                  "irregularity": {"kind": "psd", "level": "low"}},
        "adhesion": {"default": condition},
        "sensors": {"rate_hz": 500, "noise_scale": 1.0},
    }


@pytest.mark.parametrize("condition", ["dry", "wet", "low", "very_low"])
def test_bank_tells_normal_from_low_adhesion_on_straight_track(vehicle, condition):
    """On straight track with irregularity only, the summed log-likelihood favours the pair
    the simulator's true adhesion belongs to ({Dry, Wet} vs {Low, Very Low})."""
    run = simulate(scenario_from_dict(_scenario(condition), "."))
    sc = run.scenario
    bank = ResponseBank(sc.vehicle, ResponseBankConfig(), run.sensor_variances,
                        sc.sensors.rate_hz)
    from rail_adhesion.sim.sensors import SensorSuite

    biases = SensorSuite.from_scenario(sc).biases  # the estimator's auto-zero removes these
    z = np.array([run.readings[s] - biases[s] for s in BANK_SENSORS]).T
    total = np.zeros(4)
    n = 0
    for k, t in enumerate(run.truth.t_s.tolist()):
        out = bank.update(t, z[k].tolist(), TrackInputs.straight(30.0))
        if out is not None:
            total += out[0]
            n += 1
    assert n > 0.9 * len(z)
    normal, low = max(total[0], total[1]), max(total[2], total[3])
    if condition in ("dry", "wet"):
        assert normal > low
    else:
        assert low > normal


def test_bank_restarts_after_a_gap_and_refuses_non_finite(vehicle):
    bank = ResponseBank(vehicle, ResponseBankConfig(settle_s=0.01), dict.fromkeys(
        BANK_SENSORS, 1e-6), 500.0)
    inp = TrackInputs.straight(30.0)
    outs = [bank.update(k / 500.0, [0.0] * 5, inp) for k in range(20)]
    assert outs[0] is None and outs[-1] is not None  # settles, then reports
    assert all(np.isfinite(v).all() for v in outs[-1])
    assert bank.update(1.0, [0.0] * 5, inp) is None  # gap: restart and settle again
    assert bank.update(1.002, [math.nan] + [0.0] * 4, inp) is None


def test_fused_update_equals_the_textbook_recursion(vehicle):
    """The one-product hot path is the filter x⁻ = Φx + Γu, ν = z − Du − Cx⁻, x = x⁻ + Kν,
    q = νᵀS⁻¹ν, ℓ = −½(q + ln det S) per hypothesis, multiplied out; check it against that
    recursion written directly from the stacked matrices (incl. the gyro's cos θ_c term)."""
    rng = np.random.default_rng(3)
    bank = ResponseBank(vehicle, ResponseBankConfig(settle_s=0.0),
                        dict.fromkeys(BANK_SENSORS, 1e-6), 500.0)
    inputs = [TrackInputs.from_track(1 / 800.0, 0.1, 1e-5, 30.0) for _ in range(50)]
    zs = rng.normal(0.0, 1e-3, (50, 5))
    outs = [bank.update(k / 500.0, zs[k].tolist(), inputs[k]) for k in range(50)]
    h = bank._h
    s_inv = h.w.T @ h.w  # W = S^{-1/2} per block
    x = None
    for k in range(50):
        inp = inputs[k]
        u = np.array([inp.cant_deficiency_mps2, inp.track_yaw_rate_radps,
                      inp.track_yaw_accel_radps2])
        du = h.d @ u
        du[0::h.m] = -math.cos(inp.cant_rad) * inp.track_yaw_rate_radps
        z = np.tile(zs[k], h.n_hyp)
        if x is None:
            x = h.k @ (z - du)
            assert outs[k] is None
            continue
        x_pred = h.phi @ x + h.gamma @ u
        nu = z - du - h.c @ x_pred
        x = x_pred + h.k @ nu
        q = np.array([nu[i * h.m:(i + 1) * h.m] @ s_inv[i * h.m:(i + 1) * h.m,
                                                         i * h.m:(i + 1) * h.m]
                      @ nu[i * h.m:(i + 1) * h.m] for i in range(h.n_hyp)])
        ll = -0.5 * (q + h.log_det)
        idx = bank._of_condition
        np.testing.assert_allclose(outs[k][0], ll[idx], rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(outs[k][1], q[idx], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(bank._x, x, rtol=1e-9, atol=1e-12)


def test_batch_run_equals_the_per_sample_update(vehicle):
    """run_batch over a record (curve inputs, settling) gives update()'s outputs, NaN where
    update() gives None; it declines a record with a speed step or a gap."""
    rng = np.random.default_rng(11)
    n = 400
    cfg = ResponseBankConfig(settle_s=0.1)
    var = dict.fromkeys(BANK_SENSORS, 1e-6)
    t = np.arange(n) / 500.0
    z = rng.normal(0.0, 1e-3, (n, 5))
    a_nc = np.linspace(0.0, 0.3, n)
    vk = np.linspace(0.0, 30.0 / 800.0, n)
    dvk = np.full(n, 1e-3)
    cant = np.linspace(0.0, 0.1, n)
    speed = np.full(n, 30.0)
    per_sample = ResponseBank(vehicle, cfg, var, 500.0)
    ll_ref = np.full((n, 4), np.nan)
    q_ref = np.full((n, 4), np.nan)
    for k in range(n):
        inp = TrackInputs(a_nc[k], vk[k], dvk[k], vk[k] / 30.0, cant[k], speed[k])
        out = per_sample.update(t[k], z[k].tolist(), inp)
        if out is not None:
            ll_ref[k], q_ref[k] = out
    batch = ResponseBank(vehicle, cfg, var, 500.0)
    ll, q = batch.run_batch(t, z, a_nc, vk, dvk, cant, speed)
    np.testing.assert_array_equal(np.isnan(ll), np.isnan(ll_ref))
    assert np.isnan(ll_ref[:50]).all() and np.isfinite(ll_ref[60:]).all()  # 0.1 s settling
    np.testing.assert_allclose(ll, ll_ref, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(q, q_ref, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(batch._x, per_sample._x, rtol=1e-9, atol=1e-12)
    stepped = speed.copy()
    stepped[200:] = 33.0
    assert batch.run_batch(t, z, a_nc, vk, dvk, cant, stepped) is None
    gap = t.copy()
    gap[200:] += 0.5
    assert batch.run_batch(gap, z, a_nc, vk, dvk, cant, speed) is None


@pytest.mark.parametrize("rate_hz, speed_mps", [(100.0, 1.5), (100.0, 2.0), (250.0, 1.01)])
def test_bank_gives_no_output_where_its_sampled_model_has_no_riccati_solution(
        vehicle, rate_hz, speed_mps):
    """At a few m/s the creep damping (∝ 1/V) makes Φ over one sample nearly singular and the
    discrete Riccati equation has no stabilising solution (scipy raises): the bank must then
    give nothing, as below 1 m/s, not stop the run; at cruising speed it reports again."""
    bank = ResponseBank(vehicle, ResponseBankConfig(settle_s=0.01),
                        dict.fromkeys(BANK_SENSORS, 1e-6), rate_hz)
    slow, fast = TrackInputs.straight(speed_mps), TrackInputs.straight(30.0)
    assert all(bank.update(k / rate_hz, [0.0] * 5, slow) is None for k in range(10))
    outs = [bank.update(1.0 + k / rate_hz, [0.0] * 5, fast) for k in range(10)]
    assert outs[-1] is not None and all(np.isfinite(v).all() for v in outs[-1])

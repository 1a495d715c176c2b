"""Creep-force estimator against the truth simulator (docs/estimator.md §7, docs/detection.md §9.2).

Short scenarios (≤ 0.8 km, 500 Hz). References: the simulator's creep-only truth (§4.2), the
§7.3 closed forms for the effect of a yaw offset ((k_ψ + K_gψ)·δψ) and of the missing curve
inputs (≈ m_t·a_nc), injected offsets, and χ² bounds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.stats import chi2

from rail_adhesion.estimation.estimator import load_estimator_config
from rail_adhesion.evaluation.force_accuracy import TARGETS, evaluate
from rail_adhesion.physics.vehicle import load_sensor_noise
from rail_adhesion.pipeline.engine import SimulationRun, estimate, simulate
from rail_adhesion.scenario.loader import scenario_from_dict
from rail_adhesion.sim.sensors import SensorSuite

REAL = ("wheelset_gyro", "wheelset_accelerometer", "bogie_accelerometer",
        "suspension_lateral_deflection", "suspension_yaw_deflection")


def short_scenario(condition: str, direction: str, radius_m: float, cant_mm: float,
                   speed_mps: float, *, seed: int, irregularity: str | None = "low",
                   lead_in_m: float = 420.0, curve_m: float = 200.0):
    """Straight lead-in (auto-zero over lead_in − 50 m), 60 m transitions, curve, 80 m out."""
    track = {"sections": [
        {"kind": "straight", "length_m": lead_in_m},
        {"kind": "transition", "length_m": 60},
        {"kind": "curve", "length_m": curve_m, "radius_m": radius_m, "cant_mm": cant_mm,
         "direction": direction},
        {"kind": "transition", "length_m": 60},
        {"kind": "straight", "length_m": 80},
    ]}
    if irregularity:
        track["irregularity"] = {"kind": "psd", "level": irregularity}
    d = {"name": f"{condition}_{direction}", "seed": seed, "speed_mps": speed_mps,
         "track": track, "adhesion": {"default": condition},
         "sensors": {"rate_hz": 500, "noise_scale": 1.0}}
    return scenario_from_dict(d, ".")


def with_readings(run: SimulationRun, *, biases: bool, offsets: dict | None = None,
                  seed: int = 5) -> SimulationRun:
    """Re-read the run's truth with white noise (and the per-run biases, or none) plus
    injected constant offsets."""
    base = load_sensor_noise()
    noise = {n: {"white_std": s.white_std, "bias_std": s.bias_std if biases else 0.0,
                 "reference_rate_hz": s.reference_rate_hz} for n, s in base.items()}
    suite = SensorSuite(noise, run.scenario.sensors.rate_hz, 1.0, seed)
    readings = suite.measure(run.truth)
    for name, value in (offsets or {}).items():
        readings[name] = readings[name] + value
    return SimulationRun(run.scenario, run.truth, readings, run.sensor_variances)


def short_config(**changes):
    """Packaged estimator.yaml with the auto-zero flagged calibrated after 300 m (the short
    lead-ins give 320 m of calibration zone; residual ≈ 10 µrad on ψ at low irregularity)."""
    return load_estimator_config().with_changes(calibration={"min_length_m": 300.0}, **changes)


@pytest.fixture(scope="module")
def dry_right():
    # §5.2 example curve: R = 800 m, 120 mm, 30 m/s (a_nc = 0.34 m/s²)
    return simulate(short_scenario("dry", "right", 800, 120, 30.0, seed=31))


@pytest.fixture(scope="module")
def wet_left():
    return simulate(short_scenario("wet", "left", 600, 100, 25.0, seed=32))


@pytest.fixture(scope="module")
def dry_right_estimate(dry_right):
    return estimate(dry_right, short_config())


def _curve_body(run, record):
    tr = run.truth
    x = tr.chainage_m[: record.t_ns.size]
    bp = run.scenario.track.breakpoints_m
    return (x > bp[2] + 20.0) & (x < bp[3])


@pytest.mark.parametrize("name", ["dry_right", "wet_left"])
def test_curve_body_and_transition_accuracy_on_simulator_runs(name, request, dry_right_estimate):
    """Issue targets (§9.2 metric, errors normalised by the curve-body RMS of the creep-only
    truth, 20 m settling after each segment change, after calibration): F_y ≤ 5 % in the
    curve body and ≤ 10 % in transitions and on straights; M_z ≤ 10 % everywhere.

    M_z in the curve body: 6 % here (the scenario set meets 5 % in 4 of 6 Dry/Wet runs with
    the integrated-random-walk yaw moment, docs/estimator.md). These short runs calibrate over
    320 m only, so their yaw-deflection residual (≈ 10 µrad, i.e. ≈ 145 N m of M_z) is about
    twice that of the set; they measure 5.0 / 5.2 %, the random walk 6-7 %."""
    run = request.getfixturevalue(name)
    record = dry_right_estimate if name == "dry_right" else estimate(run, short_config())
    result = evaluate(run, record, settle_m=20.0)
    assert not result.flange_case
    seg = {s.segment: s for s in result.segments}
    assert seg["curve"].n_scored > 2000 and seg["transition"].n_scored > 1000
    assert seg["curve"].norm_err_fy <= TARGETS["curve"], seg["curve"]
    assert seg["curve"].norm_err_mz <= 0.06, seg["curve"]
    assert result.resets == 0
    for s in ("transition", "straight"):
        assert seg[s].norm_err_fy <= TARGETS[s], seg[s]
        assert seg[s].norm_err_mz <= TARGETS[s], seg[s]
    # the estimate follows the curving force itself: mean error < 3 % of the curve-body RMS
    assert abs(seg["curve"].bias_fy_n) < 0.03 * result.curve_rms_fy_n
    assert abs(seg["curve"].bias_mz_nm) < 0.03 * result.curve_rms_mz_nm


def test_without_curve_inputs_the_simulator_curve_is_biased(dry_right, dry_right_estimate):
    """§7.3 "Why R is required", on a simulator run: with κ = θ_c = 0 the curve-body F̂_y is
    off by the order of m_t·a_nc (the cant-deficiency force on the whole vehicle, here
    ≈ 3.9 kN), with the inputs by < 5 % of it."""
    run = dry_right
    v = run.scenario.vehicle
    m_t = v.wheelset_mass_kg + v.suspended_mass_kg
    body = _curve_body(run, dry_right_estimate)
    a_nc = float(np.mean(run.truth.cant_deficiency_mps2[: body.size][body]))
    assert a_nc == pytest.approx(30.0**2 / 800 - 9.81 * math.asin(0.12 / 1.5), rel=1e-3)
    truth = run.truth.lateral_force_n[: body.size][body]
    plain = estimate(run, short_config(use_curve_inputs=False, gating={"enabled": False},
                                       force_model={"cant_deficiency_error": False}))
    bias = float(np.mean(plain.lateral_force_n[body] - truth))
    good = float(np.mean(dry_right_estimate.lateral_force_n[body] - truth))
    assert 0.5 * m_t * abs(a_nc) < abs(bias) < 2.0 * m_t * abs(a_nc)
    assert abs(good) < 0.05 * m_t * abs(a_nc)
    # the cant-deficiency error state (§7.2) takes most of a_nc when the inputs are zero (not
    # all of it within this short curve body: its random walk is slow)
    learnt = estimate(run, short_config(use_curve_inputs=False, gating={"enabled": False}))
    assert abs(float(np.mean(learnt.lateral_force_n[body] - truth))) < 0.3 * m_t * abs(a_nc)
    m_bias = float(np.mean(plain.yaw_moment_nm[body] - run.truth.yaw_moment_nm[: body.size][body]))
    assert abs(m_bias) > 0.3 * float(np.sqrt(np.mean(run.truth.yaw_moment_nm[: body.size][body]
                                                     ** 2)))


def test_auto_zero_recovers_injected_offsets(dry_right):
    """Offsets injected on the yaw and lateral deflections (biases otherwise zero, track
    without irregularity, so the straight-track means are exactly the offsets): the auto-zero
    recovers them to the noise level, and the curve-body M_z bias without it is the §7.3
    closed form (k_ψ + K_gψ)·δψ."""
    sc = short_scenario("dry", "right", 800, 120, 30.0, seed=33, irregularity=None,
                        lead_in_m=300.0, curve_m=150.0)
    clean = simulate(sc)
    offsets = {"suspension_yaw_deflection": 3.0e-5, "suspension_lateral_deflection": 1.5e-4,
               "wheelset_gyro": 2.0e-4, "bogie_accelerometer": 3.0e-2}
    run = with_readings(clean, biases=False, offsets=offsets)
    cal = estimate(run, load_estimator_config().with_changes(calibration={"min_length_m": 200.0}))
    last = cal.estimates[-1]
    assert last.calibrated
    for name, value in offsets.items():
        # white std per sample / sqrt(samples over 250 m) ≈ 1.7 % of the white std
        tol = 0.1 * load_sensor_noise()[name].white_std
        assert last.sensor_offsets[name] == pytest.approx(value, abs=tol), name
    assert last.sensor_offsets["wheelset_accelerometer"] == pytest.approx(0.0, abs=2.5e-3)
    v = sc.vehicle
    k_total = v.yaw_stiffness_nmprad + v.yaw_gravitational_stiffness_nmprad
    body = _curve_body(run, cal)
    mz = run.truth.yaw_moment_nm[: body.size][body]
    off = estimate(run, load_estimator_config().with_changes(calibration={"enabled": False}))
    bias_off = float(np.mean(off.yaw_moment_nm[body] - mz))
    bias_cal = float(np.mean(cal.yaw_moment_nm[body] - mz))
    assert bias_off == pytest.approx(k_total * offsets["suspension_yaw_deflection"], rel=0.15)
    assert abs(bias_cal) < 0.1 * abs(bias_off)
    assert not off.estimates[-1].calibrated and off.estimates[-1].sensor_offsets == {}


def test_nis_on_a_noise_only_simulator_run():
    """Straight ideal track (no irregularity), white sensor noise only: the truth forces are
    zero, i.e. a random walk of zero intensity. With every force intensity matched to it
    (×1e-6) and the auto-zero off (no offsets to remove) the time-averaged NIS of every
    sensor lies in its two-sided 95 % χ² bounds. With the auto-zero on, subtracting the
    running mean of the noise removes a little low-frequency innovation; with the tracking q
    of estimator.yaml P over-predicts (accelerometer NIS ≈ 0.36). Neither is ever above the
    upper bound."""
    d = {"name": "noise_only", "seed": 3, "speed_mps": 30.0,
         "track": {"sections": [{"kind": "straight", "length_m": 300}]},
         "sensors": {"rate_hz": 500, "noise_scale": 1.0}}
    run = with_readings(simulate(scenario_from_dict(d, ".")), biases=False, seed=9)
    cfg = load_estimator_config()
    q = cfg.process_noise
    forces = ("lateral_force", "yaw_moment", "lateral_force_rate", "yaw_moment_rate")
    matched = cfg.with_changes(process_noise={k: q[k] * 1e-6 for k in forces})
    from rail_adhesion.estimation.estimator import CreepForceEstimator

    cases = ((matched.with_changes(calibration={"enabled": False}), True), (matched, False),
             (cfg, False))
    for config, consistent in cases:
        est = CreepForceEstimator(run.scenario.vehicle, config, run.scenario.track,
                                  sensor_rates_hz=dict.fromkeys(REAL, 500.0))
        nis = {n: [] for n in REAL}
        r = run.readings
        for k, t in enumerate(run.truth.t_s.tolist()):
            x = float(r["odometry_chainage"][k])
            for n in REAL:
                out = est.process(n, float(r[n][k]), t, x, float(r["odometry_speed"][k]))
                if t > 2.5:
                    nis[n].append(out.nis)
        for n in REAL:
            a = np.asarray(nis[n])
            lo, hi = chi2.ppf(0.025, a.size) / a.size, chi2.ppf(0.975, a.size) / a.size
            if consistent:
                assert lo < a.mean() < hi, (n, a.mean(), lo, hi)
            else:
                assert a.mean() < hi, (n, a.mean(), hi)

"""Sensor models (docs/estimator.md §7.3) and seeded noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rail_adhesion.physics.track import AdhesionMap, Section, Track
from rail_adhesion.physics.vehicle import load_sensor_noise, load_vehicle
from rail_adhesion.sim.dynamics import Simulator, TruthRecord, TruthSample
from rail_adhesion.sim.sensors import SENSOR_NAMES, SensorSuite, ideal_readings

V = 30.0
THETA = 0.08
CANT_MM = 1500.0 * math.sin(THETA)  # 2b_r = 1.5 m -> θ_c = 0.08 rad exactly


def _zero_record(n: int) -> TruthRecord:
    data = {}
    for name in TruthSample._fields:
        dtype = np.uint8 if name in ("segment", "condition") else float
        data[name] = np.zeros(n, dtype=dtype)
    return TruthRecord(**data)


@pytest.fixture(scope="module")
def curve_record():
    veh = load_vehicle()
    track = Track([Section("curve", 180.0, radius_m=800.0, cant_mm=CANT_MM, direction="right")])
    return veh, Simulator(veh, track, AdhesionMap("dry"), V, rate_hz=200.0).run()


def test_gyros_and_accelerometers_in_steady_curve(curve_record):
    veh, rec = curve_record
    ideal = ideal_readings(rec, veh.gravity_mps2)
    end = slice(-50, None)  # last 0.25 s, steady
    # mass gyro: −Vκ cos θ_c = −(30/800) cos 0.08 = −0.0373801 rad/s (hand value)
    np.testing.assert_allclose(ideal["bogie_gyro"][end], -0.0373801, rtol=1e-5)
    # wheelset gyro in steady state: ψ̇ = 0 -> the same absolute yaw rate
    np.testing.assert_allclose(ideal["wheelset_gyro"][end], -0.0373801, rtol=1e-4)
    # accelerometers: a_nc = 30²/800 − 9.81·0.08 = 0.3402 m/s² (hand value, §5.2)
    a_nc = 900.0 / 800.0 - 9.81 * 0.08
    np.testing.assert_allclose(ideal["bogie_accelerometer"][end], -a_nc, atol=1e-4)
    phi = veh.conicity * rec.lateral_m[end] / veh.half_contact_spacing_m  # conical roll
    np.testing.assert_allclose(ideal["wheelset_accelerometer"][end], -a_nc + 9.81 * phi,
                               atol=1e-4)
    assert np.all(9.81 * phi > 5e-3)  # the roll term is visible, not negligible here
    np.testing.assert_allclose(ideal["suspension_lateral_deflection"],
                               rec.lateral_m - rec.mass_lateral_m)
    np.testing.assert_allclose(ideal["odometry_chainage"], V * rec.t_s, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(ideal["odometry_speed"], V)


def test_noise_free_when_scale_zero(curve_record):
    _, rec = curve_record
    suite = SensorSuite(load_sensor_noise(), 200.0, noise_scale=0.0, seed=3)
    out = suite.measure(rec)
    ideal = ideal_readings(rec)
    for name in SENSOR_NAMES:
        np.testing.assert_array_equal(out[name], ideal[name])


def test_white_noise_std_matches_config():
    noise = load_sensor_noise()
    n, rate, scale = 40000, 500.0, 2.0
    rec = _zero_record(n)
    suite = SensorSuite(noise, rate, noise_scale=scale, seed=11)
    out = suite.measure(rec)
    for name in SENSOR_NAMES:
        expected = scale * noise[name].white_std * math.sqrt(rate / noise[name].reference_rate_hz)
        resid = out[name] - suite.biases[name]
        assert np.std(resid) == pytest.approx(expected, rel=0.03), name
        assert abs(np.mean(resid)) < 4 * expected / math.sqrt(n)
    # per-sample std scales with sqrt(rate) at constant noise density
    low = SensorSuite(noise, 125.0, seed=11).specs["wheelset_gyro"].white_std
    assert low == pytest.approx(noise["wheelset_gyro"].white_std * 0.5)


def test_bias_std_matches_config_over_runs():
    noise = load_sensor_noise()
    biases = np.array([[SensorSuite(noise, 500.0, seed=s).biases[name] for name in SENSOR_NAMES]
                       for s in range(600)])
    for j, name in enumerate(SENSOR_NAMES):
        assert np.std(biases[:, j]) == pytest.approx(noise[name].bias_std, rel=0.12), name


def test_seeding_reproducible_and_independent_per_sensor():
    rec = _zero_record(100)
    plain = {"wheelset_gyro": {"white_std": 1e-3, "bias_std": 1e-4},
             "bogie_accelerometer": {"white_std": 0.02, "bias_std": 0.01}}
    a = SensorSuite(plain, 500.0, seed=5).measure(rec)
    b = SensorSuite(plain, 500.0, seed=5).measure(rec)
    c = SensorSuite(plain, 500.0, seed=6).measure(rec)
    for name in plain:
        np.testing.assert_array_equal(a[name], b[name])
        assert not np.allclose(a[name], c[name])
    # Adding/removing another sensor's noise does not change this sensor's stream.
    only = SensorSuite({"wheelset_gyro": plain["wheelset_gyro"]}, 500.0, seed=5).measure(rec)
    np.testing.assert_array_equal(only["wheelset_gyro"], a["wheelset_gyro"])
    np.testing.assert_array_equal(only["bogie_accelerometer"], 0.0)  # noise-free sensor
    # Streams of different sensors are not the same draws.
    za = (a["wheelset_gyro"] - a["wheelset_gyro"].mean()) / 1e-3
    zb = (a["bogie_accelerometer"] - a["bogie_accelerometer"].mean()) / 0.02
    assert not np.allclose(za, zb)


def test_batch_equals_per_sample(curve_record):
    _, rec = curve_record
    noise = load_sensor_noise()
    batch = SensorSuite(noise, 200.0, seed=9).measure(rec)
    suite = SensorSuite(noise, 200.0, seed=9)
    rows = [suite.sample(rec.sample(i)) for i in range(len(rec))]
    for name in SENSOR_NAMES:
        np.testing.assert_array_equal(batch[name], np.array([r[name] for r in rows]))


def test_rejects_unknown_sensor():
    with pytest.raises(ValueError, match="unknown sensor"):
        SensorSuite({"magnetometer": {"white_std": 1.0, "bias_std": 0.0}}, 100.0)

"""The cant-deficiency error state δa (docs/estimator.md §7.2 "Cant deficiency error"): its
place in the model, and on a simulated run whose track database has the cant wrong, δa against
the closed-form error of the database's a_nc and the curve-body F_y against the truth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rail_adhesion.estimation.estimator import CreepForceEstimator, load_estimator_config
from rail_adhesion.estimation.model import (
    ANC_ERROR_NAME,
    YD,
    YSD,
    augmented_model,
    observability_report,
)
from rail_adhesion.scenario.loader import scenario_from_dict
from rail_adhesion.sim.dynamics import Simulator
from rail_adhesion.sim.sensors import SensorSuite

NAMES = ("wheelset_gyro", "wheelset_accelerometer", "bogie_accelerometer",
         "suspension_lateral_deflection", "suspension_yaw_deflection")
CANT_OFFSET_MM = 15.0
RAIL_SPACING_M = 1.5  # config/vehicle.yaml track.rail_spacing_m


def _scenario(cant_offset_mm: float):
    return scenario_from_dict({
        "name": "cant_error", "seed": 4, "speed_mps": 30.0,
        "track": {"sections": [
            {"kind": "straight", "length_m": 100}, {"kind": "transition", "length_m": 60},
            {"kind": "curve", "length_m": 500, "radius_m": 800, "cant_mm": 120,
             "direction": "right"},
            {"kind": "transition", "length_m": 60}, {"kind": "straight", "length_m": 50}],
            "irregularity": {"kind": "none"}},
        "adhesion": {"default": "dry"},
        "track_database": {"cant_offset_mm": cant_offset_mm},
        "sensors": {"rate_hz": 200, "noise_scale": 0.5}}, ".")


def _run(scenario, cant_deficiency_error: bool):
    """Curve-body (second half) samples of (true F_y, F̂_y, δa, its 1σ)."""
    truth = Simulator.from_scenario(scenario).run()
    meas = SensorSuite.from_scenario(scenario).measure(truth)
    cfg = load_estimator_config().with_changes(
        force_model={"cant_deficiency_error": cant_deficiency_error})
    est = CreepForceEstimator(scenario.vehicle, cfg, track=scenario.database_track,
                              sensor_rates_hz=dict.fromkeys(NAMES, scenario.sensors.rate_hz))
    rows = []
    for k in range(len(truth)):
        e = est.process_many({n: float(meas[n][k]) for n in NAMES}, float(truth.t_s[k]),
                             float(meas["odometry_chainage"][k]),
                             float(meas["odometry_speed"][k]))
        if 410.0 <= truth.chainage_m[k] <= 650.0:
            da = est.cant_deficiency_error or (math.nan, math.nan)
            rows.append((truth.lateral_force_n[k], e.lateral_force_n, *da))
    return np.array(rows)


def test_state_enters_where_a_nc_does():
    v = _scenario(0.0).vehicle
    m = augmented_model(v, cant_deficiency_error=True)
    plain = augmented_model(v)
    assert m.state_names[-1] == ANC_ERROR_NAME and m.n_state == plain.n_state + 1
    # A's δa column is B's a_nc column: m_w a_nc on the wheelset, M_s a_nc on the mass (§7.2)
    assert m.a[YD, -1] == pytest.approx(1.0) and m.a[YSD, -1] == pytest.approx(1.0)
    assert np.count_nonzero(m.a[:, -1]) == 2 and not m.a[-1].any()
    # the accelerometers read ÿ − a_nc: a common acceleration error cancels from both (§7.3)
    assert m.blocks["wheelset_accelerometer"].c[-1] == 0.0
    assert m.blocks["bogie_accelerometer"].c[-1] == 0.0
    np.testing.assert_array_equal(m.a[:plain.n_state, :plain.n_state], plain.a)
    # with z1-z6 the forces and δa stay observable
    report = observability_report(m, ("wheelset_gyro", "wheelset_accelerometer",
                                      "bogie_accelerometer", "suspension_lateral_deflection",
                                      "suspension_yaw_deflection", "lateral_pseudo"))
    assert report.forces_observable


def test_wrong_database_cant_goes_into_the_state_not_into_the_lateral_force():
    scenario = _scenario(CANT_OFFSET_MM)
    exact = _run(_scenario(0.0), True)
    with_state = _run(scenario, True)
    without = _run(scenario, False)
    # closed form: the database's cant angle is larger by Δh/s, so its a_nc = V²κ − gθ is
    # smaller by g Δh/s, and δa = a_nc − a_nc(database) moves by +g Δh/s (cos θ ≈ 1 within
    # 0.4 %). On the exact database δa holds what the linear model leaves out (≈ 0.02 m/s²).
    expected = scenario.vehicle.gravity_mps2 * CANT_OFFSET_MM * 1e-3 / RAIL_SPACING_M
    shift = with_state[:, 2].mean() - exact[:, 2].mean()
    assert shift == pytest.approx(expected, rel=0.05)
    assert with_state[:, 3].mean() < 0.2 * expected  # its stated 1σ: converged in the curve
    fy_rms = np.sqrt(np.mean(with_state[:, 0] ** 2))

    def err(rows):
        return np.sqrt(np.mean((rows[:, 1] - rows[:, 0]) ** 2)) / fy_rms

    # without the state most of m_t δa (≈ 1.1 kN here) lands in F̂_y; with it the curve-body
    # error is that of the exact database
    m_t = scenario.vehicle.wheelset_mass_kg + scenario.vehicle.suspended_mass_kg
    assert err(without) > 0.5 * m_t * expected / fy_rms
    assert err(with_state) < 0.03 and err(exact) < 0.03


def _reset_of(kept: int, steady: bool = False):
    """x and P after one divergence reset of a hand-built 5-state filter: kinematic states 0–1,
    forces 2–3 (F_y at 2), δa at 4; P0 = 9·I, P before the reset fully correlated."""
    from rail_adhesion.estimation import kalman_kernel as kk  # deferred: numba

    x = np.array([0.01, -0.2, 800.0, -300.0, 0.07])
    p = np.full((5, 5), 0.5) + np.diag([1.0, 2.0, 3.0, 4.0, 0.0025])
    st = kk.State(x, p, kk.new_tally(), np.zeros(5, dtype=np.int64), np.zeros(5, dtype=bool))
    gate = kk.Gate(9.0 * np.eye(5), np.array([1e9, 1e9]), 2, 3, True, 37.33, 10, 100, 10.0,
                   100, steady, kept)
    kk._diverge(st, gate)
    return st


def test_divergence_reset_keeps_the_cant_deficiency_error():
    """A reset zeroes the forces and installs P0, but δa (from ``kept`` on) keeps its value and
    its variance, uncorrelated: it is the database's error, not the contact's."""
    st = _reset_of(kept=4)
    np.testing.assert_array_equal(st.x, [0.01, -0.2, 0.0, 0.0, 0.07])
    expected = 9.0 * np.eye(5)
    expected[4, 4] = 0.5 + 0.0025  # the variance before the reset, by hand
    np.testing.assert_array_equal(st.p, expected)
    assert st.tally[0]["resets"] == 1 and st.tally[0]["reset_pending"]


def test_divergence_reset_without_the_state_resets_everything_from_the_forces():
    """kept = n (no δa): every state from F_y on is zeroed and P = P0 (the reset as before)."""
    st = _reset_of(kept=5)
    np.testing.assert_array_equal(st.x, [0.01, -0.2, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(st.p, 9.0 * np.eye(5))

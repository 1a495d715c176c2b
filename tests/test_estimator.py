"""Creep-force estimator (docs/estimator.md §7): model, discretisation, observability, filter
behaviour.

References are independent of the code under test: filterpy's Van Loan and worked example,
closed forms, SciPy fine-step integration of the §7.2 equations written out here, data generated
from the continuous linear model itself, χ² bounds, and the §7.3 analysis of the unobservable
modes.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.stats import chi2

from rail_adhesion.config import ConfigError
from rail_adhesion.estimation.estimator import (
    CreepForceEstimator,
    TrackInputs,
    UnobservableSensorSetError,
    estimator_config_from_dict,
    load_estimator_config,
)
from rail_adhesion.estimation.model import (
    NOISE_NAMES,
    SENSOR_BLOCKS,
    STATE_NAMES,
    augmented_model,
    discretise,
    observability_report,
    van_loan,
)
from rail_adhesion.physics.vehicle import load_vehicle

GYRO, ACC, BOGIE_ACC, DEFL_Y, DEFL_PSI, PSEUDO = SENSOR_BLOCKS
REAL_SENSORS = (GYRO, ACC, BOGIE_ACC, DEFL_Y, DEFL_PSI)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()


@pytest.fixture(scope="module")
def config():
    return load_estimator_config()


# ---------------------------------------------------------------------------------------------
# §7.2 equations written out independently of the module


@dataclass(frozen=True)
class Params:
    m_w: float
    i_w: float
    m_s: float
    k_y: float
    c_y: float
    k_psi: float
    c_psi: float
    k_gy: float
    k_gpsi: float
    a: float
    r0: float
    lam: float
    g: float

    @classmethod
    def of(cls, v) -> Params:
        w, lam, a = v.axle_load_n, v.conicity, v.half_contact_spacing_m
        b1 = v.spring_semi_spacing_m
        return cls(
            m_w=v.wheelset_mass_kg, i_w=v.wheelset_yaw_inertia_kgm2, m_s=v.suspended_mass_kg,
            k_y=v.lateral_stiffness_npm, c_y=v.lateral_damping_nspm,
            k_psi=2 * v.longitudinal_stiffness_npm * b1**2,            # §4.1
            c_psi=2 * v.longitudinal_damping_nspm * b1**2,
            k_gy=w * lam / a, k_gpsi=-w * lam * a,                      # §4.3
            a=a, r0=v.rolling_radius_m, lam=lam, g=v.gravity_mps2,
        )

    @property
    def m_t(self) -> float:
        return self.m_w + self.m_s


def rhs_8(p: Params, x, u):
    """ẋ of the §7.2 model with constant forces (Ḟ = Ṁ = 0); u = [a_nc, Vκ, d(Vκ)/dt]."""
    y, yd, psi, psid, ys, ysd, f, m = x
    a_nc, _, dvk = u
    ydd = (f - p.k_gy * y + p.k_y * (ys - y) + p.c_y * (ysd - yd)) / p.m_w + a_nc
    psidd = (m - (p.k_psi + p.k_gpsi) * psi - p.c_psi * psid) / p.i_w + dvk
    ysdd = (p.k_y * (y - ys) + p.c_y * (yd - ysd)) / p.m_s + a_nc
    return np.array([yd, ydd, psid, psidd, ysd, ysdd, 0.0, 0.0])


class ConstantCurve:
    """Track stub: constant κ and θ_c everywhere (the Track API subset the estimator uses)."""

    def __init__(self, curvature: float, cant: float) -> None:
        self.k, self.c = curvature, cant

    def curvature(self, x):
        return self.k

    def cant_rad(self, x):
        return self.c

    def curvature_gradient(self, x):
        return 0.0


@dataclass
class LinearRun:
    t: np.ndarray
    x: np.ndarray          # (n, 8) truth incl. constant forces
    z: dict                # sensor -> readings
    speed: float
    track: ConstantCurve
    force: float
    moment: float


def steady_curve_run(vehicle, config, *, duration_s=6.0, rate_hz=500.0, seed=1,
                     curvature=1 / 800, cant=0.08, speed=30.0, y_offset=0.0,
                     accel_roll=True) -> LinearRun:
    """Linear-model truth (§7.2) in a steady curve with constant F_y, M_z chosen so that the
    equilibrium is y* = y0 + y_offset (pure-rolling line y0 = a r0 κ/λ) and ψ* = −2.3e-4 rad;
    started off equilibrium to excite the wheelset modes; white noise as configured."""
    p = Params.of(vehicle)
    a_nc = speed**2 * curvature - p.g * cant
    u = np.array([a_nc, speed * curvature, 0.0])
    y_eq = p.a * p.r0 * curvature / p.lam + y_offset
    psi_eq = -2.3e-4
    force = p.k_gy * y_eq - p.m_t * a_nc                     # §4.4 lateral balance
    moment = (p.k_psi + p.k_gpsi) * psi_eq
    ys_eq = y_eq + p.m_s * a_nc / p.k_y
    x0 = np.array([y_eq, 5e-3, psi_eq + 1e-4, 5e-3, ys_eq, -5e-3 * p.m_w / p.m_s, force, moment])
    t = np.arange(int(duration_s * rate_hz) + 1) / rate_hz
    sol = solve_ivp(lambda _t, x: rhs_8(p, x, u), (0.0, t[-1]), x0, method="DOP853",
                    rtol=1e-10, atol=1e-14, t_eval=t)
    x = sol.y.T
    acc = np.array([rhs_8(p, xi, u) for xi in x])
    rng = np.random.default_rng(seed)
    ideal = {
        GYRO: x[:, 3] - speed * curvature * math.cos(cant),         # §7.3 z1
        ACC: acc[:, 1] - a_nc + accel_roll * p.g * p.lam / p.a * x[:, 0],   # z2, rolled
        BOGIE_ACC: acc[:, 5] - a_nc,                                # z3
        DEFL_Y: x[:, 0] - x[:, 4],                                  # z4
        DEFL_PSI: x[:, 2],                                          # z5
    }
    z = {k: v + config.sensors[k].white_std * rng.standard_normal(v.size)
         for k, v in ideal.items()}
    return LinearRun(t, x, z, speed, ConstantCurve(curvature, cant), force, moment)


def run_filter(est, run: LinearRun, sensors=REAL_SENSORS, periods=None, offsets=None):
    """Feed readings in time order; ``periods``/``offsets`` (in samples of the run) give
    per-sensor decimation and time shifts for multi-rate/asynchronous tests."""
    periods = periods or {}
    offsets = offsets or {}
    events = []
    for name in sensors:
        step = periods.get(name, 1)
        for k in range(0, run.t.size, step):
            events.append((run.t[k] + offsets.get(name, 0.0), name, k))
    events.sort()
    outs = []
    for t, name, k in events:
        out = est.process(name, float(run.z[name][k]), t, run.speed * t, run.speed)
        outs.append(out)
    return outs


def tail(outs, t_from):
    return [o for o in outs if o.t_s >= t_from]


# ---------------------------------------------------------------------------------------------
# Discretisation (§7.5b)


def test_van_loan_worked_example_against_filterpy_and_closed_form():
    from filterpy.common import Q_continuous_white_noise, van_loan_discretization

    f = np.array([[0.0, 1.0], [0.0, 0.0]])
    g = np.array([[0.0], [1.0]])
    dt = 0.1
    phi, qd = van_loan(f, g @ g.T, dt)
    closed = np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]])   # white-noise acceleration
    np.testing.assert_allclose(qd, closed, rtol=1e-12)
    np.testing.assert_allclose(qd, Q_continuous_white_noise(2, dt, 1.0), rtol=1e-12)
    phi_fp, q_fp = van_loan_discretization(f, g, dt)
    np.testing.assert_allclose(phi_fp, phi, rtol=1e-12)
    np.testing.assert_allclose(phi, [[1.0, dt], [0.0, 1.0]], atol=1e-15)
    np.testing.assert_allclose(qd, q_fp, rtol=1e-12)


@pytest.mark.parametrize("dt", [1e-3, 2e-3, 1e-2])
def test_van_loan_matches_filterpy_on_the_8_state_model(vehicle, config, dt):
    from filterpy.common import van_loan_discretization

    model = augmented_model(vehicle)
    q = np.array([config.process_noise[n] for n in
                  ("lateral_force", "yaw_moment", "lateral_accel", "yaw_accel", "mass_accel")])
    q[2:] = [1e-2, 1e-3, 1e-2]   # exercise the optional rows as well
    g_sqrt = model.g[:, :5] * np.sqrt(q)   # the two rate channels drive no state here
    phi, qd = van_loan(model.a, g_sqrt @ g_sqrt.T, dt)
    phi_fp, qd_fp = van_loan_discretization(model.a, g_sqrt, dt)
    np.testing.assert_allclose(phi, phi_fp, rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(qd, qd_fp, rtol=1e-8, atol=1e-12 * np.abs(qd_fp).max())
    # Q_d of a random walk over dt is q·dt on its own diagonal entry (to leading order).
    assert qd[6, 6] == pytest.approx(q[0] * dt, rel=1e-6)
    assert qd[7, 7] == pytest.approx(q[1] * dt, rel=1e-6)


def test_phi_gamma_against_fine_integration_of_the_equations(vehicle):
    """Φx0 + Γu must equal a fine (rtol 1e-10) integration of the §7.2 equations written out
    in this file, over one step with a constant input."""
    p = Params.of(vehicle)
    model = augmented_model(vehicle)
    dt = 5e-3
    x0 = np.array([2e-3, -3e-2, 1e-4, 4e-3, 1.5e-3, 1e-2, -3500.0, 2800.0])
    u = np.array([0.34, 0.0375, 0.5])
    phi, gamma, _ = discretise(model.a, model.b, np.zeros((8, 8)), dt)
    sol = solve_ivp(lambda _t, x: rhs_8(p, x, u), (0.0, dt), x0, method="DOP853",
                    rtol=1e-10, atol=1e-16)
    ref = sol.y[:, -1]
    got = phi @ x0 + gamma @ u
    scale = np.array([1e-3, 1e-2, 1e-4, 1e-3, 1e-3, 1e-2, 1e3, 1e3])
    np.testing.assert_allclose(got / scale, ref / scale, atol=1e-8)
    # and the model matrices against the §7.2 listing
    a = model.a
    assert a[1, 0] == pytest.approx(-(p.k_gy + p.k_y) / p.m_w)
    assert a[3, 2] == pytest.approx(-(p.k_psi + p.k_gpsi) / p.i_w)
    assert a[1, 6] == pytest.approx(1 / p.m_w) and a[3, 7] == pytest.approx(1 / p.i_w)
    assert model.b[1, 0] == 1.0 and model.b[5, 0] == 1.0 and model.b[3, 2] == 1.0
    assert np.all(model.a[6:] == 0.0)


def test_discretisation_cache_respects_the_relative_tolerance(vehicle, config):
    est = CreepForceEstimator(vehicle, config.with_changes(dt_relative_tolerance=1e-3))
    inp = TrackInputs.straight(30.0)
    for dt in (2e-3, 2e-3 * (1 + 5e-4), 2e-3, 1e-3, 2e-3 * (1 - 4e-4)):
        est.predict(dt, inp)
    assert est.discretisations == 2          # 2 ms (within tolerance thrice) and 1 ms
    est.predict(2e-3 * 1.01, inp)            # beyond the tolerance: recomputed
    assert est.discretisations == 3
    exact = CreepForceEstimator(vehicle, config.with_changes(dt_relative_tolerance=0.0))
    exact.predict(2e-3, inp)
    exact.predict(2e-3 * (1 + 1e-9), inp)
    assert exact.discretisations == 2


# ---------------------------------------------------------------------------------------------
# Observability (§7.3)


def _cfg(config, sensors, **kw):
    return config.with_changes(enabled_sensors=sensors, **kw)


def test_z1_to_z4_are_refused_naming_both_modes(vehicle, config):
    with pytest.raises(UnobservableSensorSetError) as err:
        CreepForceEstimator(vehicle, _cfg(config, REAL_SENSORS[:4]))
    msg = str(err.value)
    assert isinstance(err.value, ValueError) and isinstance(err.value, ConfigError)
    assert "cannot observe the creep forces" in msg and "mode (i)" in msg and "mode (ii)" in msg
    p = Params.of(vehicle)
    # (a rate state of an integrated_random_walk force is zero in both: the offsets are static)
    for m in err.value.report.modes:
        assert np.all(np.abs(m.direction[8:]) < 1e-6 * np.abs(m.direction[6:8]).max())
    dirs = {tuple(np.nonzero(np.abs(m.direction[:8]) / np.array(
        [1e-3, 1e-1, 1e-4, 1e-2, 1e-3, 1e-1, 1e3, 1e3]) > 1e-6)[0]): m.direction[:8]
        for m in err.value.report.modes}
    mode_i = dirs[(2, 7)]        # δψ = c, δM_z = (k_ψ + K_gψ) c
    mode_ii = dirs[(0, 4, 6)]    # δy = δy_s = c, δF_y = K_gy c
    assert mode_i[7] / mode_i[2] == pytest.approx(p.k_psi + p.k_gpsi, rel=1e-6)
    assert mode_ii[6] / mode_ii[0] == pytest.approx(p.k_gy, rel=1e-6)
    assert mode_ii[4] / mode_ii[0] == pytest.approx(1.0, rel=1e-9)


@pytest.mark.parametrize(
    ("sensors", "missing"),
    [
        (REAL_SENSORS, "mode (ii)"),                               # z1–z5
        ((*REAL_SENSORS[:4], PSEUDO), "mode (i)"),                  # z1–z4 + z6
        ((GYRO, ACC, BOGIE_ACC, PSEUDO), "mode (i)"),
    ],
)
def test_incomplete_sensor_sets_are_refused(vehicle, config, sensors, missing):
    with pytest.raises(UnobservableSensorSetError, match=re.escape(missing)):
        CreepForceEstimator(vehicle, _cfg(config, sensors))


@pytest.mark.parametrize(
    "sensors",
    [
        SENSOR_BLOCKS,                                               # z1–z6
        (GYRO, ACC, DEFL_Y, DEFL_PSI, PSEUDO),                      # without z3
        (GYRO, ACC, BOGIE_ACC, DEFL_PSI, PSEUDO),                   # without z4
    ],
)
def test_observable_sensor_sets_are_accepted(vehicle, config, sensors):
    est = CreepForceEstimator(vehicle, _cfg(config, sensors))
    assert est.observability.forces_observable
    assert min(est.observability.min_singular.values()) > 1e-5


def test_roll_term_alone_observes_mode_ii_only_through_the_accelerometer_dc(vehicle):
    """With z2 = ÿ − a_nc + gφ the rank test formally accepts z1–z5; it fails again once a
    constant accelerometer bias is allowed, and without the roll term (§7.3 form)."""
    model = augmented_model(vehicle, accel_roll_term=True)
    assert observability_report(model, REAL_SENSORS, bias_robust=False).forces_observable
    assert not observability_report(model, REAL_SENSORS, bias_robust=True).forces_observable
    plain = augmented_model(vehicle, accel_roll_term=False)
    assert not observability_report(plain, REAL_SENSORS, bias_robust=False).forces_observable


def test_unscaled_rank_test_is_wrong_scaled_test_is_right(vehicle):
    """§7.3 warning: with unscaled states the standard rank test at s = 0 under-reports the
    rank even for z1–z6; the scaled test gives full rank."""
    model = augmented_model(vehicle)
    c = np.array([model.blocks[s].c for s in SENSOR_BLOCKS])
    pbh = np.vstack([model.a, c])
    assert np.linalg.matrix_rank(pbh, tol=1e-9 * np.linalg.norm(pbh)) < 8
    assert observability_report(model, SENSOR_BLOCKS).forces_observable


# ---------------------------------------------------------------------------------------------
# Filter on data from the linear model itself


@pytest.fixture(scope="module")
def curve_run(vehicle, config):
    return steady_curve_run(vehicle, config)


@pytest.fixture(scope="module")
def full_outputs(vehicle, config, curve_run):
    est = CreepForceEstimator(vehicle, config, track=curve_run.track)
    return est, run_filter(est, curve_run)


def _mean_force(outs, t_from):
    sel = tail(outs, t_from)
    return (np.mean([o.lateral_force_n for o in sel]), np.mean([o.yaw_moment_nm for o in sel]))


def test_full_sensor_set_converges_to_the_true_forces(full_outputs, curve_run):
    est, outs = full_outputs
    f, m = _mean_force(outs, 3.0)
    # 1 % of the curving force / moment (|F_y| ≈ 3.8 kN, |M_z| ≈ 3.3 kN m)
    assert f == pytest.approx(curve_run.force, abs=0.01 * abs(curve_run.force))
    assert m == pytest.approx(curve_run.moment, abs=0.01 * abs(curve_run.moment))
    last = outs[-1]
    # the reported 1σ is small against the force and consistent with the actual error
    assert last.lateral_force_std_n < 0.02 * abs(curve_run.force)
    err_f = np.array([o.lateral_force_n - curve_run.force for o in tail(outs, 3.0)])
    std_f = np.array([o.lateral_force_std_n for o in tail(outs, 3.0)])
    assert 0.3 < np.sqrt(np.mean(err_f**2)) / np.mean(std_f) < 3.0
    assert est.covariance_repairs == 0
    fc = last.force_covariance
    assert np.allclose(fc, fc.T) and np.all(np.linalg.eigvalsh(fc) > 0)


def test_noise_only_consistency_nis_within_chi2_bounds(vehicle, config, curve_run):
    """Time-averaged NIS of each real sensor after the start-up transient lies inside the
    two-sided 95 % χ² bounds (noise-only consistency test, Bar-Shalom et al. §5.4).

    The truth forces are constant, i.e. a random walk of zero intensity, so the filter is run
    with every force intensity (q_F, q_M and their rate noises) reduced 1e4-fold to match; with
    the default (tracking) q the predicted
    innovation variance is deliberately larger than the constant-force truth produces (gyro
    NIS ≈ 0.9). The χ² gate is off: it truncates the NIS distribution it is judged by.
    """
    q = config.process_noise
    forces = ("lateral_force", "yaw_moment", "lateral_force_rate", "yaw_moment_rate")
    cfg = config.with_changes(process_noise={k: q[k] * 1e-4 for k in forces},
                              gating={"enabled": False})
    est = CreepForceEstimator(vehicle, cfg, track=curve_run.track)
    outs = run_filter(est, curve_run)
    sel = [o for o in tail(outs, 1.0) if o.sensor in REAL_SENSORS]
    assert all(o.nis_dof == 1 for o in sel)
    for name in REAL_SENSORS:
        nis = np.array([o.nis for o in sel if o.sensor == name])
        n = nis.size
        lo, hi = chi2.ppf(0.025, n) / n, chi2.ppf(0.975, n) / n
        assert lo < nis.mean() < hi, (name, nis.mean(), lo, hi)
    # all sensors together (one χ² with the summed dof)
    total = np.array([o.nis for o in sel])
    n = total.size
    assert chi2.ppf(0.025, n) / n < total.mean() < chi2.ppf(0.975, n) / n


def test_creepage_outputs_follow_section_8_2(full_outputs, curve_run, vehicle):
    _, outs = full_outputs
    o = outs[-1]
    x = o.state
    p = Params.of(vehicle)
    kappa, v = curve_run.track.k, curve_run.speed
    assert o.creepage_lateral == pytest.approx(x[1] * (1 + p.r0 * p.lam / p.a) / v - x[2])
    assert o.creepage_longitudinal_left == pytest.approx(
        p.a * kappa - p.lam * x[0] / p.r0 - p.a * x[3] / v)
    assert o.state_variance.shape == (8,) and len(STATE_NAMES) == 8


def test_missing_bogie_accelerometer_still_converges(vehicle, config, curve_run):
    sensors = (GYRO, ACC, DEFL_Y, DEFL_PSI)
    est = CreepForceEstimator(vehicle, _cfg(config, (*sensors, PSEUDO)), track=curve_run.track)
    outs = run_filter(est, curve_run, sensors=sensors)
    f, m = _mean_force(outs, 3.0)
    assert f == pytest.approx(curve_run.force, abs=0.01 * abs(curve_run.force))
    assert m == pytest.approx(curve_run.moment, abs=0.01 * abs(curve_run.moment))


def test_asynchronous_multi_rate_sensors_converge(vehicle, config, curve_run):
    """Gyro and accelerometers at 500 Hz, deflections at 100 Hz, each stream shifted in time;
    the filter is told the real deflection rate (R_d = R_v · rate)."""
    rates = {DEFL_Y: 100.0, DEFL_PSI: 100.0}
    cfg = config.with_changes(sensors={DEFL_Y: {"white_std": config.sensors[DEFL_Y].white_std
                                                * math.sqrt(100.0 / 500.0)}})
    est = CreepForceEstimator(vehicle, cfg, track=curve_run.track, sensor_rates_hz=rates)
    offsets = {GYRO: 0.0, ACC: 0.3e-3, BOGIE_ACC: 0.9e-3, DEFL_Y: 1.3e-3, DEFL_PSI: 0.5e-3}
    outs = run_filter(est, curve_run, periods={DEFL_Y: 5, DEFL_PSI: 5}, offsets=offsets)
    f, m = _mean_force(outs, 3.0)
    assert f == pytest.approx(curve_run.force, abs=0.01 * abs(curve_run.force))
    assert m == pytest.approx(curve_run.moment, abs=0.02 * abs(curve_run.moment))
    assert est.discretisations <= 12   # a handful of recurring intervals, all cached


def test_filterpy_backend_gives_the_same_numbers(vehicle, config, curve_run):
    short = LinearRun(curve_run.t[:600], curve_run.x[:600],
                      {k: v[:600] for k, v in curve_run.z.items()},
                      curve_run.speed, curve_run.track, curve_run.force, curve_run.moment)
    a = CreepForceEstimator(vehicle, config, track=short.track)
    b = CreepForceEstimator(vehicle, config.with_changes(backend="filterpy"), track=short.track)
    oa, ob = run_filter(a, short), run_filter(b, short)
    for x, y in zip(oa[::50], ob[::50], strict=True):
        # same algorithm; only BLAS rounding differs (1/s vs inv(S), transposed operands)
        np.testing.assert_allclose(x.state, y.state, rtol=1e-7, atol=1e-13)
        np.testing.assert_allclose(x.state_variance, y.state_variance, rtol=1e-7)
        assert x.nis == pytest.approx(y.nis, rel=1e-6, abs=1e-12)


def test_steady_state_mode_agrees_with_sampled_data_after_convergence(vehicle, config,
                                                                     curve_run, full_outputs):
    sampled, outs = full_outputs
    steady = CreepForceEstimator(vehicle, config.with_changes(mode="steady_state"),
                                 track=curve_run.track)
    outs_ss = run_filter(steady, curve_run)
    # gains: converged sampled-data gain of each block vs the CARE-based constant gain
    for name in REAL_SENSORS:
        # the CARE gain is the Δt → 0 limit; at 500 Hz with a ≈150 rad/s force bandwidth
        # (ω·Δt ≈ 0.3) the sampled-data gains differ by up to ≈30 %, and by ≈45 % on the
        # yaw deflection with the integrated-random-walk M_z (its bandwidth is higher)
        k_sd, k_ss = sampled.gain(name), steady.gain(name)
        assert np.linalg.norm((k_sd - k_ss)[6:]) < 0.5 * np.linalg.norm(k_ss[6:]), name
    # estimates: difference well inside the force uncertainty
    sel_sd = tail(outs, 3.0)
    sel_ss = tail(outs_ss, 3.0)
    df = np.array([a.lateral_force_n - b.lateral_force_n for a, b in zip(sel_sd, sel_ss,
                                                                          strict=True)])
    dm = np.array([a.yaw_moment_nm - b.yaw_moment_nm for a, b in zip(sel_sd, sel_ss,
                                                                     strict=True)])
    assert np.sqrt(np.mean(df**2)) < 0.25 * sel_sd[-1].lateral_force_std_n
    assert np.sqrt(np.mean(dm**2)) < 0.25 * sel_sd[-1].yaw_moment_std_nm
    # Kalman–Bucy gain K = P Cᵀ R_v⁻¹ exists (CARE solvable) for the full set
    assert steady.continuous_gain.shape == (8, len(SENSOR_BLOCKS))


def test_without_curve_inputs_the_force_estimate_is_biased_by_m_t_a_nc(vehicle, config,
                                                                      curve_run, full_outputs):
    """§7.3 "Why R is required": a straight-track estimator (κ = θ_c = 0) in a steady curve.

    Expected bias, from the model: the readings (z2 = z3 = −a_nc specific force, z1 = −Vκ cos θ_c)
    are constant, so the filter settles at the fixed point of the Kalman–Bucy equation with
    u = 0, x̂∞ = −(A − KC)⁻¹ K z̄ (K from SciPy's CARE). It misses the cant-deficiency force on
    the whole vehicle, so |F̂_y − F_y| is of the order m_t |a_nc| (≈ 3.9 kN here); it comes out
    on the inner side (−sign a_nc: the model reads the inward specific force as a real
    acceleration of both bodies). M̂_z is biased by the unexplained gyro reading −Vκ cos θ_c.
    """
    from scipy.linalg import solve_continuous_are

    p = Params.of(vehicle)
    tr, v = curve_run.track, curve_run.speed
    a_nc = v**2 * tr.k - p.g * tr.c
    # gate off: the wrong model is what is measured here, not the gate's response to it; no
    # cant-deficiency error state (§7.2), which would learn a_nc on board
    cfg = config.with_changes(use_curve_inputs=False, gating={"enabled": False},
                              force_model={"cant_deficiency_error": False})
    est = CreepForceEstimator(vehicle, cfg, track=tr)
    outs = run_filter(est, curve_run)
    f, m = _mean_force(outs, 4.0)
    bias_f, bias_m = f - curve_run.force, m - curve_run.moment

    fm = config.force_model
    model = augmented_model(vehicle, force_models=fm.kinds, rate_decay_per_s=fm.decays)
    c = np.array([model.blocks[s].c for s in SENSOR_BLOCKS])
    rv = np.diag([config.sensors[s].intensity for s in SENSOR_BLOCKS])
    q = np.diag([config.process_noise[n] for n in NOISE_NAMES])
    sc = model.scales                                                  # for conditioning only
    a_s, c_s, g_s = model.a * sc / sc[:, None], c * sc, model.g / sc[:, None]
    p_care = solve_continuous_are(a_s.T, c_s.T, g_s @ q @ g_s.T, rv)
    k = p_care @ c_s.T @ np.linalg.inv(rv)
    y, _, psi, _, ys, *_ = curve_run.x[-1]
    z_bar = np.array([-v * tr.k * math.cos(tr.c), -a_nc + p.g * p.lam / p.a * y, -a_nc,
                      y - ys, psi, 0.0])
    x_inf = -np.linalg.solve(a_s - k @ c_s, k @ z_bar) * sc
    assert np.sign(bias_f) == -np.sign(a_nc)
    assert 0.5 * p.m_t * abs(a_nc) < abs(bias_f) < 2.0 * p.m_t * abs(a_nc)
    assert f == pytest.approx(x_inf[6], rel=0.15)          # sampled-data vs continuous limit
    assert m == pytest.approx(x_inf[7], rel=0.15)
    assert abs(bias_m) > 0.3 * abs(curve_run.moment)
    # ... while with the curve inputs the same data give < 1 % of m_t a_nc
    f_ok, _ = _mean_force(full_outputs[1], 3.0)
    assert abs(f_ok - curve_run.force) < 0.01 * p.m_t * abs(a_nc)


def test_pseudo_measurement_error_enters_only_through_k_gy(vehicle, config):
    """§7.3: an offset δy between the truth y* and the pure-rolling line y0 biases F̂_y by at
    most K_gy·δy (the pseudo pulls ŷ toward y0, mode (ii) carries F_y along)."""
    cfg = config.with_changes(accel_roll_term=False)   # pseudo alone fixes mode (ii)
    run = steady_curve_run(vehicle, cfg, y_offset=1e-3, duration_s=8.0, seed=3,
                           accel_roll=False)
    est = CreepForceEstimator(vehicle, cfg, track=run.track)
    outs = run_filter(est, run)
    f, _ = _mean_force(outs, 5.0)
    expected = -Params.of(vehicle).k_gy * 1e-3      # ŷ ≈ y0 = y* − δy  ⇒  δF̂_y = −K_gy δy
    assert f - run.force == pytest.approx(expected, rel=0.25)


# ---------------------------------------------------------------------------------------------
# Load transfer (§4.2, §7.2)


def test_load_transfer_terms_match_the_simulators_normal_force_linearisation(vehicle):
    """The estimator's B[1,0] and K_gy split must be the linearisation of the truth simulator's
    lateral normal-force resultant (finite differences of WheelsetDynamics.contact)."""
    from rail_adhesion.physics.contact import CONDITIONS  # noqa: F401 - adhesion map needs contact
    from rail_adhesion.physics.track import AdhesionMap, Section, Track
    from rail_adhesion.sim.dynamics import WheelsetDynamics

    veh = vehicle.with_changes(load_transfer=True)
    model = augmented_model(veh)
    track = Track([Section("curve", 2000.0, radius_m=800.0, cant_mm=0.0, direction="right")])
    adhesion = AdhesionMap("dry")

    def n_lat(y, ys, speed):
        dyn = WheelsetDynamics(veh, track, adhesion, speed)
        return dyn.contact(1.0, [y, 0.0, 0.0, 0.0, ys, 0.0]).normal_lateral_force_n

    h = 1e-5
    d_y = (n_lat(h, 0.0, 30.0) - n_lat(-h, 0.0, 30.0)) / (2 * h)
    d_ys = (n_lat(0.0, h, 30.0) - n_lat(0.0, -h, 30.0)) / (2 * h)
    a1, a2 = 20.0**2 / 800, 22.0**2 / 800
    d_anc = (n_lat(0.0, 0.0, 22.0) - n_lat(0.0, 0.0, 20.0)) / (a2 - a1)
    m_w = veh.wheelset_mass_kg
    assert model.a[1, 0] * m_w + veh.lateral_stiffness_npm == pytest.approx(d_y, rel=1e-3)
    assert model.a[1, 4] * m_w - veh.lateral_stiffness_npm == pytest.approx(d_ys, rel=1e-3)
    assert (model.b[1, 0] - 1.0) * m_w == pytest.approx(d_anc, rel=1e-3)
    # z2 carries the same term as D (§7.2), and the total K_gy ≈ 2Wλ/a (§4.3, δ0 = λ)
    assert model.blocks[ACC].d[0] == pytest.approx(model.b[1, 0] - 1.0)
    assert model.lateral_stiffness_total_npm == pytest.approx(
        veh.gravitational_stiffness_npm, rel=0.01)


# ---------------------------------------------------------------------------------------------
# Configuration


def test_packaged_config_loads_and_documents_defaults(config):
    assert config.mode == "sampled_data" and config.enabled_sensors == SENSOR_BLOCKS
    assert config.sensors[GYRO].intensity == pytest.approx(2e-3**2 / 500.0)


def _raw():
    import yaml

    from rail_adhesion.config import default_config_dir

    return yaml.safe_load((default_config_dir() / "estimator.yaml").read_text())


@pytest.mark.parametrize(
    ("mutate", "key"),
    [
        (lambda p: p.update(colour="red"), "estimator.ros__parameters.colour"),
        (lambda p: p.update(mode="fast"), "estimator.ros__parameters.mode"),
        (lambda p: p["process_noise"].update(lateral_force_n2ps=-1.0),
         "process_noise.lateral_force_n2ps"),
        (lambda p: p["sensors"]["wheelset_gyro"].update(rate_hz=0.0),
         "sensors.wheelset_gyro.rate_hz"),
        (lambda p: p["sensors"]["wheelset_gyro"].pop("white_std"),
         "sensors.wheelset_gyro.white_std"),
        (lambda p: p["initial_std"].update(yaw_rad="big"), "initial_std.yaw_rad"),
        (lambda p: p.update(use_curve_inputs=1), "use_curve_inputs"),
    ],
)
def test_config_errors_name_the_key(mutate, key):
    raw = _raw()
    mutate(raw["estimator"]["ros__parameters"])
    with pytest.raises(ConfigError, match=re.escape(key)):
        estimator_config_from_dict(raw)



# ---------------------------------------------------------------------------------------------
# Straight-track auto-zero (rail_adhesion.estimation.calibration)


def test_calibration_zones_keep_the_margin_from_curves_and_the_route_start():
    from rail_adhesion.estimation.calibration import calibration_zones
    from rail_adhesion.physics.track import Section, Track

    track = Track([Section("straight", 300.0), Section("transition", 60.0),
                   Section("curve", 200.0, radius_m=800.0, cant_mm=120.0, direction="right"),
                   Section("transition", 60.0), Section("straight", 400.0)])
    zones = calibration_zones(track, 50.0)
    np.testing.assert_allclose(zones, [[50.0, 250.0], [670.0, 1020.0]])
    assert calibration_zones(ConstantCurve(1 / 800, 0.08), 50.0).shape == (0, 2)


def test_offset_calibrator_is_the_distance_weighted_mean_and_freezes_outside_zones():
    from rail_adhesion.estimation.calibration import CalibrationConfig, OffsetCalibrator
    from rail_adhesion.physics.track import Section, Track

    track = Track([Section("straight", 200.0), Section("transition", 60.0),
                   Section("curve", 100.0, radius_m=800.0, cant_mm=120.0, direction="right")])
    cfg = CalibrationConfig(min_length_m=100.0, max_gap_s=0.5)
    cal = OffsetCalibrator(cfg, track, REAL_SENSORS)
    # 10 m/s: readings 1.0 for 5 s then 3.0 for 5 s at 10 Hz, from x = 50 m (zone 50..150 m)
    out = []
    for k in range(101):
        t = 0.1 * k
        z = 1.0 if t <= 5.0 else 3.0
        out.append(cal.correct(DEFL_PSI, z, t, 50.0 + 10.0 * t, 10.0))
    # weights V·Δt = 1 m each: 50 samples of 1.0 and 50 of 3.0 after the first (weight 0)
    assert cal.offsets[DEFL_PSI] == pytest.approx(2.0, rel=1e-12)
    assert cal.calibrated is False            # the other sensors have seen nothing
    assert out[0] == out[1] == 1.0 and out[2] == 0.0   # offset from the readings before
    assert out[60] == pytest.approx(3.0 - (50 * 1.0 + 9 * 3.0) / 59, rel=1e-12)
    frozen = cal.offsets[DEFL_PSI]
    assert cal.correct(DEFL_PSI, 10.0, 10.1, 300.0, 10.0) == pytest.approx(10.0 - frozen)
    assert cal.offsets[DEFL_PSI] == frozen    # outside the zone: no update


@pytest.mark.parametrize(
    ("mutate", "key"),
    [
        (lambda p: p["calibration"].update(margin_m=-1.0), "calibration.margin_m"),
        (lambda p: p["calibration"].update(sensors=["odometry_speed"]), "calibration.sensors"),
        (lambda p: p["calibration"].pop("min_length_m"), "calibration.min_length_m"),
    ],
)
def test_calibration_config_errors_name_the_key(mutate, key):
    raw = _raw()
    mutate(raw["estimator"]["ros__parameters"])
    with pytest.raises(ConfigError, match=re.escape(key)):
        estimator_config_from_dict(raw)


# ---------------------------------------------------------------------------------------------
# Force models (integrated random walk), gating, divergence reset, finite outputs


def test_integrated_random_walk_block_matches_the_closed_form_q_d(vehicle):
    """The force states are driven by noise only (nothing feeds back into them), so the
    (M_z, dM_z/dt) block of the Van Loan Q_d is the textbook integrated random walk:
    q_Ṁ [[Δt³/3, Δt²/2], [Δt²/2, Δt]] + q_M [[Δt, 0], [0, 0]], and Φ[M_z, rate] = Δt."""
    model = augmented_model(vehicle, force_models=("random_walk", "integrated_random_walk"))
    assert model.n_state == 9 and model.state_names[8] == "yaw_moment_rate_nmps"
    q = np.zeros(model.g.shape[1])
    q[1], q[6] = 2.0e7, 3.0e11
    dt = 2e-3
    phi, _, qd = discretise(model.a, model.b, (model.g * q) @ model.g.T, dt)
    assert phi[7, 8] == pytest.approx(dt, rel=1e-12)
    expect = q[6] * np.array([[dt**3 / 3, dt**2 / 2], [dt**2 / 2, dt]])
    expect[0, 0] += q[1] * dt
    np.testing.assert_allclose(qd[np.ix_([7, 8], [7, 8])], expect, rtol=1e-9)


def test_gauss_markov_rate_block_matches_the_closed_form_q_d(vehicle):
    """F_y with a first-order Gauss–Markov rate (Ḟ = r + w_F, ṙ = −β r + w_r; nothing feeds
    back into the pair): Φ[F, r] = (1 − e^(−βΔt))/β, Φ[r, r] = e^(−βΔt), and Q_d is the
    integral over the interval of the impulse responses g_F(τ) = (1 − e^(−βτ))/β, g_r = e^(−βτ)
    (hand-integrated), plus q_F Δt on F."""
    beta, dt = 30.0, 2e-3
    model = augmented_model(vehicle, force_models=("integrated_random_walk", "random_walk"),
                            rate_decay_per_s=(beta, 0.0))
    f, r = 6, model.state_names.index("lateral_force_rate_nps")
    q = np.zeros(model.g.shape[1])
    q[0], q[5] = 2.3e6, 1.0e11
    phi, _, qd = discretise(model.a, model.b, (model.g * q) @ model.g.T, dt)
    e1, e2 = math.exp(-beta * dt), math.exp(-2.0 * beta * dt)
    assert phi[f, r] == pytest.approx((1.0 - e1) / beta, rel=1e-10)
    assert phi[r, r] == pytest.approx(e1, rel=1e-12)
    q_rr = q[5] * (1.0 - e2) / (2.0 * beta)
    q_fr = q[5] / beta * ((1.0 - e1) / beta - (1.0 - e2) / (2.0 * beta))
    q_ff = q[5] / beta**2 * (dt - 2.0 * (1.0 - e1) / beta + (1.0 - e2) / (2.0 * beta))
    expect = np.array([[q_ff + q[0] * dt, q_fr], [q_fr, q_rr]])
    np.testing.assert_allclose(qd[np.ix_([f, r], [f, r])], expect, rtol=1e-7)


@pytest.mark.parametrize("models", [("integrated_random_walk", "integrated_random_walk"),
                                    ("random_walk", "integrated_random_walk")])
def test_observability_with_rate_states(vehicle, models):
    """§7.3 with the second-order force model: z1–z4 still miss modes (i) and (ii), which now
    show as unobservable at the (double) eigenvalue 0; z1–z6 observe everything."""
    model = augmented_model(vehicle, force_models=models)
    bad = observability_report(model, REAL_SENSORS[:4])
    assert not bad.forces_observable
    text = " ".join(m.description for m in bad.modes)
    assert "mode (i)" in text and "mode (ii)" in text
    assert observability_report(model, (*REAL_SENSORS, PSEUDO)).forces_observable


def _feed(est, run, *, replace=None, skip=()):
    """run_filter with readings replaced ({(sensor, k): value}) or skipped ({(sensor, k)})."""
    outs = []
    for k, t in enumerate(run.t):
        for name in REAL_SENSORS:
            if (name, k) in skip:
                continue
            z = (replace or {}).get((name, k), float(run.z[name][k]))
            outs.append(est.process(name, z, t, run.speed * t, run.speed))
    return outs


def test_gate_refuses_an_outlier_exactly_as_if_it_were_missing(vehicle, config, curve_run):
    """An outlier 200σ off on the gyro (NIS ≈ 4e4 ≫ the gate, χ²₁ 1 − 1e-9 = 37.3) is refused and
    counted; the filter then equals one that never received the reading. Without the gate
    the same reading moves M̂_z by kN m."""
    k0 = 1500
    bad = {(GYRO, k0): float(curve_run.z[GYRO][k0]) + 200 * config.sensors[GYRO].white_std}
    short = LinearRun(curve_run.t[:1600], curve_run.x[:1600], curve_run.z, curve_run.speed,
                      curve_run.track, curve_run.force, curve_run.moment)
    gated = _feed(CreepForceEstimator(vehicle, config, track=short.track), short, replace=bad)
    missing = _feed(CreepForceEstimator(vehicle, config, track=short.track), short,
                    skip={(GYRO, k0)})
    refused = gated[k0 * len(REAL_SENSORS)]
    # (the start-up transient, off equilibrium, may be gated too: count relative to it)
    before = missing[k0 * len(REAL_SENSORS) - 1].rejected_updates
    assert refused.nis_dof == 0 and refused.rejected_updates == before + 1
    np.testing.assert_allclose(gated[-1].state, missing[-1].state, rtol=1e-9, atol=1e-12)
    assert gated[-1].rejected_updates == missing[-1].rejected_updates + 1
    assert gated[-1].resets == 0
    plain = _feed(CreepForceEstimator(vehicle, config.with_changes(gating={"enabled": False}),
                                      track=short.track), short, replace=bad)
    i = k0 * len(REAL_SENSORS)
    assert abs(plain[i].yaw_moment_nm - missing[i - 1].yaw_moment_nm) > 1e3
    assert plain[-1].rejected_updates == 0 and plain[-1].resets == 0


def test_non_finite_readings_are_refused_counted_and_never_calibrated(vehicle, config,
                                                                       curve_run):
    nan_at = {(ACC, 700): math.nan, (DEFL_PSI, 701): math.inf, (GYRO, 702): -math.inf}
    short = LinearRun(curve_run.t[:800], curve_run.x[:800], curve_run.z, curve_run.speed,
                      curve_run.track, curve_run.force, curve_run.moment)
    outs = _feed(CreepForceEstimator(vehicle, config, track=short.track), short,
                 replace=nan_at)
    ref = _feed(CreepForceEstimator(vehicle, config, track=short.track), short,
                skip=set(nan_at))
    assert outs[-1].nonfinite_readings == 3
    assert outs[-1].rejected_updates == ref[-1].rejected_updates and ref[-1].resets == 0
    np.testing.assert_allclose(outs[-1].state, ref[-1].state, rtol=1e-9, atol=1e-12)
    est = CreepForceEstimator(vehicle, config, track=short.track)
    assert est.process(GYRO, 0.0, 0.0, math.nan, 30.0) is None  # non-finite chainage
    assert est.nonfinite_readings == 1


def test_divergence_resets_forces_and_covariance_and_says_so(vehicle, config, curve_run):
    """A gyro gone mad (±0.5 rad/s random, NIS ~1e5) keeps the clipped mean NIS at the gate
    value (≈ 37 > 10): the filter resets (forces 0, P = P0), counts it and flags the output."""
    cfg = config.with_changes(gating={"divergence_window_updates": 500})
    est = CreepForceEstimator(vehicle, cfg, track=curve_run.track)
    rng = np.random.default_rng(4)
    mad = {(GYRO, k): float(rng.choice([-0.5, 0.5])) for k in range(300, 1200)}
    short = LinearRun(curve_run.t[:1200], curve_run.x[:1200], curve_run.z, curve_run.speed,
                      curve_run.track, curve_run.force, curve_run.moment)
    outs = _feed(est, short, replace=mad)
    flagged = [o for o in outs if o.reset]
    assert outs[-1].resets >= 1 and len(flagged) == outs[-1].resets
    std = config.initial_std
    for o in flagged:
        assert o.lateral_force_n == 0.0 and o.yaw_moment_nm == 0.0
        np.testing.assert_allclose(o.force_covariance, np.diag(
            [std["lateral_force_n"] ** 2, std["yaw_moment_nm"] ** 2]), rtol=1e-12)
    assert not any(o.reset for o in outs[: 300 * len(REAL_SENSORS)])


_FINITE = dict(allow_nan=False, allow_infinity=False, min_value=-1e300, max_value=1e300)


def _reading():
    from hypothesis import strategies as st

    return st.one_of(st.floats(-1.0, 1.0), st.floats(**_FINITE),
                     st.sampled_from([math.nan, math.inf, -math.inf, 1e308, -1e308, 0.0]))


def test_outputs_stay_finite_for_any_readings(vehicle, config):
    """Hypothesis: random sensors, finite (up to ±1e300) and non-finite readings, with the
    gate on and off, in sampled-data and steady-state mode: every output is finite and every
    non-finite reading is refused and counted, never applied."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    track = ConstantCurve(1 / 800, 0.08)
    estimators = {
        (gate, mode): CreepForceEstimator(
            vehicle, config.with_changes(mode=mode, gating={"enabled": gate}), track=track)
        for gate in (True, False) for mode in ("sampled_data", "steady_state")}

    @settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
    @given(st.sampled_from(sorted(estimators)),
           st.lists(st.tuples(st.sampled_from(REAL_SENSORS), _reading(),
                              st.floats(1e-4, 0.2)), min_size=1, max_size=60))
    def check(key, readings):
        est = estimators[key]
        est.reset()
        t = 0.0
        nonfinite = 0
        for name, z, dt in readings:
            t += dt
            nonfinite += not math.isfinite(z)
            out = est.process(name, z, t, 30.0 * t, 30.0)
            values = [out.lateral_force_n, out.yaw_moment_nm, out.nis, out.creepage_lateral,
                      out.creepage_longitudinal_left, *out.force_rate]
            assert all(math.isfinite(v) for v in values), out
            for a in (out.state, out.state_variance, out.force_covariance, out.innovation):
                assert np.all(np.isfinite(a)), out
            fc = out.force_covariance
            assert np.allclose(fc, fc.T) and np.all(np.linalg.eigvalsh(fc) >= -1e-9 * abs(fc).max())
        assert out.nonfinite_readings == nonfinite

    check()

"""Truth simulator (docs/physics.md §4): closed forms, limits, symmetry, integrator cross-checks."""

from __future__ import annotations

import math
from dataclasses import fields

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rail_adhesion.physics.contact import ContactPatch
from rail_adhesion.physics.track import (
    SEGMENT_CURVE,
    SEGMENT_STRAIGHT,
    SEGMENT_TRANSITION,
    AdhesionMap,
    AlignmentIrregularity,
    Section,
    Track,
)
from rail_adhesion.physics.vehicle import load_vehicle
from rail_adhesion.sim import rk4_kernel
from rail_adhesion.sim.dynamics import (
    STATE,
    Simulator,
    TruthRecord,
    TruthSample,
    WheelsetDynamics,
    critical_speed_mps,
    linear_input_matrix,
    linear_state_matrix,
    simulate_reference,
    steady_curving,
)

V = 30.0
R = 800.0
THETA = 0.08
CANT_MM = 1500.0 * math.sin(THETA)  # 2b_r = 1.5 m -> θ_c = 0.08 rad exactly
DRY = AdhesionMap("dry")


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle()  # §6.3 defaults (λ = 0.15)


@pytest.fixture(scope="module")
def set14(vehicle):
    """§10 #14 parameter set: k_ψ = 2 k_x b_1² = 5e6, f11 = 8.24e6, f22 = 7.34e6 N."""
    return vehicle.with_changes(
        wheelset_mass_kg=1650.0, suspended_mass_kg=5000.0, axle_load_n=6650.0 * 9.81,
        lateral_stiffness_npm=3.75e6, longitudinal_stiffness_npm=2.5e6,
        spring_semi_spacing_m=1.0, conicity=0.15, contact_angle_rad=None,
        half_contact_spacing_m=0.75, rolling_radius_m=0.45,
        patch=ContactPatch(0.005, 0.005, 8.0e10, 0.25),
    )


def _curve(direction="right", length=330.0):
    return Track([Section("curve", length, radius_m=R, cant_mm=CANT_MM, direction=direction)])


def _tct(direction="right"):
    return Track([
        Section("straight", 15.0), Section("transition", 45.0),
        Section("curve", 60.0, radius_m=R, cant_mm=CANT_MM, direction=direction),
        Section("transition", 45.0), Section("straight", 15.0),
    ])


# -- §4.4 closed form ---------------------------------------------------------------------------
def test_set14_patch_gives_listed_creep_coefficients(set14):
    assert set14.patch.f11_n == pytest.approx(8.24e6, rel=1e-9)
    assert set14.patch.f22_n == pytest.approx(7.34e6, rel=1e-9)
    assert set14.yaw_stiffness_nmprad == pytest.approx(5e6)


def test_steady_curving_set14_values(set14):
    y, psi, y_s = steady_curving(set14, 1.0 / R, THETA, V)
    assert y == pytest.approx(2.996025e-3, rel=1e-6)
    assert psi == pytest.approx(-1.514469e-4, rel=1e-6)
    assert y_s - y == pytest.approx(4.536e-4, rel=1e-3)
    assert A_NC_EXAMPLE == pytest.approx(0.3402, abs=1e-4)


A_NC_EXAMPLE = V**2 / R - 9.81 * THETA


def test_pure_rolling_line_closed_form(vehicle):
    # §10 #15: K = k_ψ + K_gψ = 0 -> y* = a r0 κ / λ whatever the creep coefficients.
    k0 = vehicle.with_changes(longitudinal_stiffness_npm=-vehicle.yaw_gravitational_stiffness_nmprad
                              / (2.0 * vehicle.spring_semi_spacing_m**2))
    assert k0.yaw_stiffness_nmprad + k0.yaw_gravitational_stiffness_nmprad == pytest.approx(0.0)
    y, _, _ = steady_curving(k0, 1.0 / R, THETA, V, slope_ratio=0.3)
    a, r0, lam = k0.half_contact_spacing_m, k0.rolling_radius_m, k0.conicity
    assert y == pytest.approx(a * r0 / (R * lam), rel=1e-12)


@pytest.mark.parametrize("which", ["set14", "vehicle"])
def test_linear_time_integration_matches_closed_form(which, request):
    veh = request.getfixturevalue(which)
    # Exact time integration of ẋ = A x + B u from rest over 30 s (augmented matrix exponential).
    from scipy.linalg import expm

    a_mat = linear_state_matrix(veh, V)
    b_mat = linear_input_matrix(veh)
    u = np.array([A_NC_EXAMPLE, 1.0 / R, 0.0])
    aug = np.zeros((7, 7))
    aug[:6, :6] = a_mat
    aug[:6, 6] = b_mat @ u
    step = expm(aug * 0.5)
    z = np.r_[np.zeros(6), 1.0]
    for _ in range(60):
        z = step @ z
    x_end = z[:6]
    y, psi, y_s = steady_curving(veh, 1.0 / R, THETA, V)
    assert x_end[0] == pytest.approx(y, rel=1e-6)
    assert x_end[2] == pytest.approx(psi, rel=1e-6)
    assert x_end[4] == pytest.approx(y_s, rel=1e-6)


@pytest.mark.parametrize("direction", ["right", "left"])
def test_polach_dry_simulator_matches_closed_form(vehicle, direction):
    # §4.4 tolerances for Polach Dry: |Δy*| ≤ 1 %, |Δψ*| ≤ 5 %; ≥ 10 s in a constant curve.
    sign = 1.0 if direction == "right" else -1.0
    rec = Simulator(vehicle, _curve(direction), DRY, V, rate_hz=200.0).run()
    assert rec.t_s[-1] >= 10.0
    y, psi, y_s = steady_curving(vehicle, sign / R, sign * THETA, V)
    assert rec.lateral_m[-1] == pytest.approx(y, rel=0.01)
    assert rec.yaw_rad[-1] == pytest.approx(psi, rel=0.05)
    assert rec.mass_lateral_m[-1] - rec.lateral_m[-1] == pytest.approx(y_s - y, rel=0.01)
    assert np.all(rec.flange_force_n == 0.0)
    assert abs(rec.lateral_accel_mps2[-1]) < 1e-6  # settled


def test_pure_rolling_line_nonlinear_equilibrium(vehicle):
    # §10 #15 for the nonlinear Polach model: with zero net yaw stiffness and no spin the yaw
    # balance a(F_xR − F_xL) = 0 forces s_x = 0, i.e. y = a r0 κ/λ (2.846 mm) whatever the creep
    # law. (This equilibrium hunts at 30 m/s, §4.3, so find it by root-finding, not integration.)
    from scipy.optimize import root

    k_x = -vehicle.yaw_gravitational_stiffness_nmprad / (2.0 * vehicle.spring_semi_spacing_m**2)
    k0 = vehicle.with_changes(longitudinal_stiffness_npm=k_x, spin_method="none")
    dyn = WheelsetDynamics(k0, _curve(), DRY, V)
    scale = np.array([1e-3, 1e-4, 1e-3])

    def residual(z):
        y, psi, ys = z * scale
        d = dyn.derivatives(1.0, [y, 0.0, psi, 0.0, ys, 0.0])
        return [d[1], d[3] * 1e-2, d[5]]

    sol = root(residual, [2.0, -2.0, 2.5], tol=1e-14)
    assert sol.success
    y0 = k0.half_contact_spacing_m * k0.rolling_radius_m / (R * k0.conicity)
    # 1e-4: the tilted normal forces give a yaw gravitational stiffness −W a tan δ0 instead of
    # −Wλa (δ0 = λ), leaving K ≈ −1e2 N m/rad; a creep-law effect would show at the % level.
    assert sol.x[0] * 1e-3 == pytest.approx(y0, rel=1e-4)


# -- limits and symmetry ------------------------------------------------------------------------
@pytest.mark.parametrize("spin", ["none", "linear"])
def test_straight_ideal_track_zero_forces(vehicle, spin):
    # §10 #16: straight, no irregularity, zero initial state -> zero creep forces and state.
    veh = vehicle.with_changes(spin_method=spin)
    rec = Simulator(veh, Track([Section("straight", 60.0)]), DRY, V, rate_hz=100.0).run()
    for name in ("lateral_force_n", "yaw_moment_nm", "flange_force_n", "force_x_left_n",
                 "force_x_right_n", "normal_lateral_force_n", *STATE):
        assert np.all(getattr(rec, name) == 0.0), name
    if spin == "none":
        assert np.all(rec.force_y_left_n == 0.0) and np.all(rec.moment_z_left_nm == 0.0)
    else:
        # Linear spin (§2.5): the conicity spin ∓sin δ0/r0 gives equal and opposite per-wheel
        # F_y = ±f23 sin δ0/r0 that cancel exactly in the total (§2.5 caution).
        f = veh.patch.f23_nm * math.sin(veh.contact_angle_rad) / veh.rolling_radius_m
        np.testing.assert_allclose(rec.force_y_left_n, f, rtol=1e-12)
        np.testing.assert_allclose(rec.force_y_right_n, -f, rtol=1e-12)


def test_mirror_symmetry(vehicle):
    # §10 #17: (κ, θ_c) -> −(κ, θ_c) negates states and totals; per wheel L <-> R.
    right = Simulator(vehicle, _tct("right"), DRY, V, rate_hz=200.0).run()
    left = Simulator(vehicle, _tct("left"), DRY, V, rate_hz=200.0).run()

    def close(a, b, name):
        scale = max(np.max(np.abs(a)), 1e-30)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * scale, err_msg=name)

    for name in (*STATE, "lateral_force_n", "yaw_moment_nm", "roll_rad", "curvature_per_m",
                 "cant_rad", "cant_deficiency_mps2"):
        close(getattr(left, name), -getattr(right, name), name)
    for q in ("creepage_x", "force_x", "normal", "radius", "angle"):
        close(getattr(left, f"{q}_left" + _suffix(q)), getattr(right, f"{q}_right" + _suffix(q)), q)
        close(getattr(left, f"{q}_right" + _suffix(q)), getattr(right, f"{q}_left" + _suffix(q)), q)
    for q in ("creepage_y", "force_y", "moment_z"):
        sfx = _suffix(q)
        close(getattr(left, f"{q}_left{sfx}"), -getattr(right, f"{q}_right{sfx}"), q)
        close(getattr(left, f"{q}_right{sfx}"), -getattr(right, f"{q}_left{sfx}"), q)
    close(left.spin_left_per_m, -right.spin_right_per_m, "spin")
    close(left.spin_right_per_m, -right.spin_left_per_m, "spin")
    # s_yL and s_yR differ (r φ̇ term), so the swap is really tested.
    assert np.max(np.abs(right.creepage_y_left - right.creepage_y_right)) > 0


def _suffix(q: str) -> str:
    return {"force_x": "_n", "force_y": "_n", "normal": "_n", "moment_z": "_nm",
            "radius": "_m", "angle": "_rad"}.get(q, "")


def test_irregularity_forces_bounded_zero_mean(vehicle):
    irr = AlignmentIrregularity("low", seed=4)
    track = Track([Section("straight", 1200.0)], irregularity=irr)
    rec = Simulator(vehicle, track, DRY, V, rate_hz=100.0).run()
    f = rec.lateral_force_n
    m = rec.yaw_moment_nm
    assert np.all(np.isfinite(f)) and np.max(np.abs(f)) < 0.1 * vehicle.axle_load_n
    assert np.max(np.abs(m)) < 2e4
    assert np.std(f) > 1.0  # there is excitation
    assert abs(np.mean(f)) < 0.15 * np.std(f)
    assert abs(np.mean(m)) < 0.15 * np.std(m)
    assert np.all(rec.flange_force_n == 0.0)


class _SineAlignment:
    """y_t = A sin(2πx/L) (§10 #24 input)."""

    def __init__(self, amp=3e-3, wavelength=100.0):
        self.amp, self.k = amp, 2 * math.pi / wavelength

    def __call__(self, x):
        x = np.asarray(x, dtype=float)
        return self.amp * np.sin(self.k * x), self.amp * self.k * np.cos(self.k * x)


def test_wheelset_follows_long_alignment_wave(vehicle):
    # §3.3 / §10 #24: for a 100 m wave the wheelset yaws with the rail, |ψ| ≈ |y_t′| = 1.885e-4.
    track = Track([Section("straight", 400.0)], irregularity=_SineAlignment())
    rec = Simulator(vehicle, track, DRY, V, rate_hz=100.0).run()
    late = rec.chainage_m > 200.0
    assert np.max(np.abs(rec.yaw_rad[late])) == pytest.approx(3e-3 * 2 * math.pi / 100.0, rel=0.05)
    rel = rec.lateral_m[late] - rec.irregularity_m[late]
    assert np.max(np.abs(rel)) < 0.5 * 3e-3  # follows, with a lag/offset below the amplitude
    assert abs(np.mean(rec.lateral_force_n[late])) < 0.1 * np.max(np.abs(rec.lateral_force_n))


# -- transition term (§4.2, §10 #18) -------------------------------------------------------------
def test_transition_term_only_in_transitions(vehicle):
    rec = Simulator(vehicle, _tct(), DRY, V, rate_hz=100.0).run()
    dvk = rec.speed_curvature_rate_radps2
    trans = rec.segment == SEGMENT_TRANSITION
    entry = trans & (rec.chainage_m < 100.0)
    exit_ = trans & (rec.chainage_m > 100.0)
    np.testing.assert_allclose(dvk[entry], V**2 / (R * 45.0), rtol=1e-12)
    np.testing.assert_allclose(dvk[exit_], -(V**2) / (R * 45.0), rtol=1e-12)
    assert np.all(dvk[~trans] == 0.0)
    body = rec.segment == SEGMENT_CURVE
    assert np.all(np.abs(rec.cant_deficiency_mps2[body]) > 0.3)
    assert np.all(rec.cant_deficiency_mps2[rec.segment == SEGMENT_STRAIGHT] == 0.0)
    assert set(np.unique(rec.segment[(dvk == 0.0) & (rec.cant_deficiency_mps2 != 0.0)])) == {
        SEGMENT_CURVE}


def test_transition_term_sign(vehicle):
    # With a 17× yaw inertia (still stable) the +I_w d(Vκ)/dt term is a visible part of ψ in the
    # transitions. Compare
    # with the §4.3 equations written out here with either sign: the simulator must follow +.
    veh = vehicle.with_changes(wheelset_yaw_inertia_kgm2=2.0e4, spin_method="none")
    track = _tct()
    rec = Simulator(veh, track, DRY, V, rate_hz=200.0).run()
    m_w, i_w, m_s = veh.wheelset_mass_kg, veh.wheelset_yaw_inertia_kgm2, veh.suspended_mass_kg
    f11, f22 = veh.patch.f11_n, veh.patch.f22_n
    a, r0, lam = veh.half_contact_spacing_m, veh.rolling_radius_m, veh.conicity
    k_gy = veh.axle_load_n * lam / a
    k = veh.yaw_stiffness_nmprad - veh.axle_load_n * lam * a
    k_y, c_y, c_psi = veh.lateral_stiffness_npm, veh.lateral_damping_nspm, veh.yaw_damping_nmsprad

    def linear(sign):
        def rhs(t, s):
            x = V * t
            kap = float(track.curvature(x))
            anc = V**2 * kap - 9.81 * float(track.cant_rad(x))
            dvk = V**2 * float(track.curvature_gradient(x))
            y, yd, p, pd, ys, ysd = s
            ydd = (-(2 * f22 / V) * yd + 2 * f22 * p - k_gy * y - k_y * (y - ys)
                   - c_y * (yd - ysd)) / m_w + anc
            pdd = (-(2 * a * a * f11 / V) * pd - (2 * a * f11 * lam / r0) * y - k * p - c_psi * pd
                   + 2 * a * a * f11 * kap) / i_w + sign * dvk
            ysdd = (k_y * (y - ys) + c_y * (yd - ysd)) / m_s + anc
            return [yd, ydd, pd, pdd, ysd, ysdd]
        sol = solve_ivp(rhs, (0, rec.t_s[-1]), np.zeros(6), method="LSODA", t_eval=rec.t_s,
                        rtol=1e-8, atol=1e-12, max_step=0.05)
        return sol.y[2]

    plus, minus = linear(+1.0), linear(-1.0)
    err_plus = np.max(np.abs(rec.yaw_rad - plus))
    err_minus = np.max(np.abs(rec.yaw_rad - minus))
    assert err_plus < 0.25 * err_minus  # (≈ 1.2e-5 vs 8.0e-5 rad: Polach vs linear remains)
    assert np.max(np.abs(plus - minus)) > 0.15 * np.max(np.abs(rec.yaw_rad))


# -- gravitational stiffness and the normal-load rule (§4.3) -------------------------------------
def test_linearisation_gives_kgy_w_lambda_over_a(vehicle):
    veh = vehicle.with_changes(spin_method="none")
    dyn = WheelsetDynamics(veh, Track([Section("straight", 100.0)]), DRY, V)
    h = 1e-7
    plus = dyn.derivatives(0.0, [h, 0, 0, 0, 0, 0])
    minus = dyn.derivatives(0.0, [-h, 0, 0, 0, 0, 0])
    d_ydd_dy = (plus[1] - minus[1]) / (2 * h)
    k_gy = veh.axle_load_n * veh.conicity / veh.half_contact_spacing_m
    assert -d_ydd_dy * veh.wheelset_mass_kg == pytest.approx(k_gy + veh.lateral_stiffness_npm,
                                                             rel=1e-6)
    cs = dyn.contact(0.0, [h, 0, 0, 0, 0, 0])
    assert cs.normal_lateral_force_n / h == pytest.approx(-k_gy, rel=1e-6)
    # vertical balance of §4.2 at the centred position: N cos δ0 summed = W
    c0 = dyn.contact(0.0, np.zeros(6))
    assert (c0.normal_left_n + c0.normal_right_n) * math.cos(veh.contact_angle_rad) == \
        pytest.approx(veh.axle_load_n, rel=1e-12)


def test_flange_force_logged_separately(vehicle):
    dyn = WheelsetDynamics(vehicle, Track([Section("straight", 100.0)]), DRY, V)
    y = vehicle.flange_clearance_m + 1e-3
    cs = dyn.contact(0.0, [y, 0, 0, 0, 0, 0])
    assert cs.flange_force_n == pytest.approx(-vehicle.flange_stiffness_npm * 1e-3)
    assert dyn.contact(0.0, [-y, 0, 0, 0, 0, 0]).flange_force_n == pytest.approx(
        vehicle.flange_stiffness_npm * 1e-3)
    assert dyn.contact(0.0, [0.9 * vehicle.flange_clearance_m, 0, 0, 0, 0, 0]).flange_force_n == 0
    # the creep truth does not contain it
    assert abs(cs.lateral_force_n) < 0.05 * abs(cs.flange_force_n)


def test_load_transfer_quasi_static(vehicle):
    # §4.2 quasi-static ΔN = (m_w r0 + M_s h_s) a_nc / (2a) at y = y_s = 0.
    veh = vehicle.with_changes(load_transfer=True)
    dyn = WheelsetDynamics(veh, _curve(), DRY, V)
    cs = dyn.contact(1.0, np.zeros(6))
    a_nc = V**2 / R - 9.81 * THETA
    dn = (veh.wheelset_mass_kg * veh.rolling_radius_m + veh.suspended_mass_kg * veh.cg_height_m) \
        * a_nc / (2 * veh.half_contact_spacing_m)
    c = math.cos(veh.contact_angle_rad)
    assert cs.normal_left_n * c == pytest.approx(veh.axle_load_n / 2 + dn, rel=1e-9)
    assert cs.normal_right_n * c == pytest.approx(veh.axle_load_n / 2 - dn, rel=1e-9)
    assert dn == pytest.approx(3.50e3, rel=0.01)  # §4.2 [computed] example value


# -- linear stability -------------------------------------------------------------------------
def test_critical_speed_cross_checks(vehicle, set14):
    # §10 #23 [computed] values, loose tolerance (cross-check only).
    assert critical_speed_mps(vehicle) == pytest.approx(224.0, rel=0.02)
    assert critical_speed_mps(set14) == pytest.approx(51.0, rel=0.03)
    assert critical_speed_mps(vehicle.with_changes(conicity=0.05, contact_angle_rad=None)) is None
    assert critical_speed_mps(vehicle, slope_ratio=0.4) is None
    v = critical_speed_mps(set14)
    assert np.max(np.linalg.eigvals(linear_state_matrix(set14, 0.99 * v)).real) < 0
    assert np.max(np.linalg.eigvals(linear_state_matrix(set14, 1.01 * v)).real) > 0


@pytest.mark.parametrize(("speed", "grows"), [(40.0, False), (80.0, True)])
def test_small_disturbance_decays_below_grows_above_critical(set14, speed, grows):
    # Nonlinear Polach Dry, straight track, 1 mm initial offset (small creepage, Kalker-like).
    track = Track([Section("straight", speed * 8.0)])
    rec = Simulator(set14, track, DRY, speed, rate_hz=100.0,
                    initial_state=[1e-3, 0, 0, 0, 0, 0]).run()
    y = np.abs(rec.lateral_m)
    early = np.max(y[(rec.t_s > 1.0) & (rec.t_s < 3.0)])
    late = np.max(y[rec.t_s > 6.0])
    assert (late > 1.3 * early) if grows else (late < 0.01 * early)


# -- integrators and API ------------------------------------------------------------------------
def test_rk4_matches_radau_reference(vehicle):
    track = Track([Section("straight", 6.0), Section("transition", 30.0),
                   Section("curve", 30.0, radius_m=600.0, cant_mm=100.0, direction="left")])
    adh = AdhesionMap("dry", [(40.0, 52.0, "wet")])
    rk4 = Simulator(vehicle, track, adh, V, rate_hz=500.0).run()
    ref = simulate_reference(vehicle, track, adh, V, rate_hz=500.0)
    for name in ("lateral_force_n", "yaw_moment_nm", "force_x_left_n", "force_y_right_n"):
        a, b = getattr(rk4, name), getattr(ref, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-4 * np.max(np.abs(b)), err_msg=name)
    np.testing.assert_array_equal(rk4.condition, ref.condition)
    assert set(np.unique(rk4.condition)) == {0, 1}


def test_fast_contact_equals_contact_module(vehicle):
    # The scalar hot-loop Polach law must equal rail_adhesion.physics.contact.wheel_creep_forces.
    rng = np.random.default_rng(2)
    for veh in (vehicle, vehicle.with_changes(load_transfer=True)):
        for cond in ("dry", "wet", "low", "very_low"):
            track = _curve()
            fast = WheelsetDynamics(veh, track, AdhesionMap(cond), V, backend="fast")
            ref = WheelsetDynamics(veh, track, AdhesionMap(cond), V, backend="reference")
            for _ in range(20):
                x = rng.normal(0, [3e-3, 0.05, 3e-4, 0.05, 3e-3, 0.05])
                a, b = fast.derivatives(3.0, x), ref.derivatives(3.0, x)
                np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-12)
                ca, cb = fast.contact(3.0, x), ref.contact(3.0, x)
                for name in ca._fields:
                    assert getattr(ca, name) == pytest.approx(getattr(cb, name), rel=1e-10,
                                                              abs=1e-9)
                # the compiled RK4 kernel does the same arithmetic (derivatives and contact)
                inp = (1.0 / R, A_NC_EXAMPLE, 0.01, 3e-4, -2e-4, 0)
                core = fast._core
                if core.compiled:
                    out = np.empty(rk4_kernel.N_DETAIL)
                    rk4_kernel.contact_detail(np.asarray(x, float), *inp[:5],
                                              core.kernel_presets[inp[5]],
                                              core.kernel_constants, out)
                    deriv, cs = core.evaluate(tuple(x), *inp, detail=True)
                    np.testing.assert_allclose(out[:6], deriv, rtol=1e-13, atol=1e-15)
                    np.testing.assert_allclose(out[6:], cs, rtol=1e-13, atol=1e-12)
                else:
                    assert veh.load_transfer


def test_simulator_creepages_equal_creepage_module(vehicle):
    # The scalar creepages of the §4.2 core equal the vectorised eqs 7–12 of creepage.py,
    # with the §3.3 irregularity rule (geometry at y − y_t, φ̇ = dφ/dy (ẏ − V y_t′)).
    from rail_adhesion.physics.creepage import wheel_creepages_on_track

    track = Track([Section("curve", 200.0, radius_m=R, cant_mm=CANT_MM, direction="right")],
                  irregularity=_SineAlignment())
    dyn = WheelsetDynamics(vehicle, track, DRY, V)
    rng = np.random.default_rng(5)
    for t in (0.3, 1.1, 2.7):
        x = rng.normal(0, [3e-3, 0.05, 3e-4, 0.05, 3e-3, 0.05])
        y_t, y_tp = track.irregularity(V * t)
        c, geo = wheel_creepages_on_track(vehicle.profile, x[0], x[1], x[2], x[3],
                                          1.0 / R, V, y_t, y_tp)
        cs = dyn.contact(t, x)
        for name in ("creepage_x_left", "creepage_y_left", "spin_left_per_m",
                     "creepage_x_right", "creepage_y_right", "spin_right_per_m"):
            assert getattr(cs, name) == pytest.approx(getattr(c, name), rel=1e-12, abs=1e-18)
        assert cs.roll_rad == pytest.approx(geo.roll_rad, rel=1e-12, abs=1e-18)


def test_batch_equals_step_by_step(vehicle):
    track = _tct()
    adh = AdhesionMap("dry", [(70.0, 90.0, "low")])
    batch = Simulator(vehicle, track, adh, V, rate_hz=250.0).run()
    sim = Simulator(vehicle, track, adh, V, rate_hz=250.0, chunk_samples=97)
    steps = []
    while not sim.done:
        steps.append(sim.step())
    assert isinstance(steps[0], TruthSample)
    stepped = TruthRecord.from_samples(steps)
    for f in fields(TruthRecord):
        np.testing.assert_array_equal(getattr(batch, f.name), getattr(stepped, f.name), f.name)
    with pytest.raises(StopIteration):
        sim.step()
    assert batch.chainage_m[-1] == pytest.approx(track.length_m)
    np.testing.assert_allclose(np.diff(batch.t_s), 1 / 250.0, rtol=1e-9)


def test_take_in_blocks_equals_the_whole_run(vehicle):
    """take(n) in blocks of any length (across chunk boundaries, mixed with step()) returns
    the samples of one run()."""
    track = _tct()
    adh = AdhesionMap("dry", [(70.0, 90.0, "low")])
    whole = Simulator(vehicle, track, adh, V, rate_hz=250.0).run()
    sim = Simulator(vehicle, track, adh, V, rate_hz=250.0, chunk_samples=97)
    parts, sizes = [], iter([1, 13, 200, 96, 97, 0, 5])
    while not sim.done:
        size = next(sizes, 150)
        parts.append(TruthRecord.from_samples([sim.step()]) if size == 5 else sim.take(size))
    assert sim.take(10).t_s.size == 0  # nothing left
    for f in fields(TruthRecord):
        np.testing.assert_array_equal(
            np.concatenate([getattr(p, f.name) for p in parts]), getattr(whole, f.name), f.name)


def test_record_fields_match_sample_fields():
    assert tuple(f.name for f in fields(TruthRecord)) == TruthSample._fields


def test_substeps_cover_low_speed(vehicle):
    # h·|λ_max| ≤ 1: at 5 m/s τ ≈ m_w V/(2 f22) is ~0.5 ms, so 500 Hz needs several substeps.
    fast = Simulator(vehicle, _curve(length=50.0), DRY, 30.0, rate_hz=500.0)
    slow = Simulator(vehicle, _curve(length=10.0), DRY, 5.0, rate_hz=500.0)
    tau_slow = vehicle.wheelset_mass_kg * 5.0 / (2 * vehicle.patch.f22_n)
    assert slow.substeps >= math.ceil(2e-3 / tau_slow)
    assert slow.substeps > fast.substeps >= 1
    rec = slow.run()
    assert np.all(np.isfinite(rec.lateral_force_n))


def test_prepare_changes_nothing(vehicle):
    """prepare() only integrates the first chunk early: the samples are the same."""
    track = _tct()
    adh = AdhesionMap("dry", [(70.0, 90.0, "low")])
    ref = Simulator(vehicle, track, adh, V, rate_hz=250.0).run()
    sim = Simulator(vehicle, track, adh, V, rate_hz=250.0)
    sim.prepare()
    sim.prepare()
    first = sim.step()
    rest = sim.run()
    assert first.t_s == ref.t_s[0] and first.lateral_force_n == ref.lateral_force_n[0]
    np.testing.assert_array_equal(rest.lateral_force_n, ref.lateral_force_n[1:])
    np.testing.assert_array_equal(rest.states, ref.states[1:])

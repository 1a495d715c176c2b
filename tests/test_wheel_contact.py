"""Contact closer to a real wheel (docs/physics.md §2.5 "Friction limit", §4.5): each wheel's
combined tangential force, spin included, stays within μQ; the flange has an angle and friction
(lateral force, flange creep force, its yaw moment); a Dry tight curve at cant deficiency
flanges."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rail_adhesion.physics.contact import (
    CONDITIONS,
    PAPER_PRESETS,
    flange_contact,
    polach_wheel,
    wheel_creep_forces,
)
from rail_adhesion.physics.track import AdhesionMap, Section, Track
from rail_adhesion.physics.vehicle import load_vehicle
from rail_adhesion.sim import rk4_kernel
from rail_adhesion.sim.dynamics import Simulator, WheelsetDynamics

VEHICLE = load_vehicle()


def _mu(preset, w):
    return preset.mu0 * ((1 - preset.a_ratio) * math.exp(-preset.b_spm * w) + preset.a_ratio)


state = st.tuples(
    st.floats(-0.012, 0.012),   # y [m], into the flange too
    st.floats(-0.3, 0.3),       # ẏ [m/s]
    st.floats(-0.01, 0.01),     # ψ [rad]
    st.floats(-0.5, 0.5),       # ψ̇ [rad/s]
    st.floats(-0.012, 0.012),   # y_s
    st.floats(-0.3, 0.3),       # ẏ_s
)


@settings(deadline=None, max_examples=150)
@given(x=state, cond=st.sampled_from(CONDITIONS), speed=st.floats(5.0, 60.0),
       kappa=st.floats(-1 / 300, 1 / 300))
def test_each_wheel_force_within_mu_q_over_random_states(x, cond, speed, kappa):
    preset = PAPER_PRESETS[cond]
    for backend in ("fast", "reference"):
        dyn = WheelsetDynamics(VEHICLE, Track([Section("straight", 100.0)]),
                               AdhesionMap(cond), speed, backend=backend)
        core = dyn._core
        _, cs = core.evaluate(x, kappa, 0.5, 0.0, 0.0, 0.0, CONDITIONS.index(cond),
                              detail=True)
        for side in ("left", "right"):
            fx, fy = getattr(cs, f"force_x_{side}_n"), getattr(cs, f"force_y_{side}_n")
            s = math.hypot(getattr(cs, f"creepage_x_{side}"),
                           getattr(cs, f"creepage_y_{side}"))
            q = getattr(cs, f"normal_{side}_n")
            assert math.hypot(fx, fy) <= _mu(preset, speed * s) * q * (1 + 1e-12)
    core = WheelsetDynamics(VEHICLE, Track([Section("straight", 100.0)]), AdhesionMap(cond),
                            speed, backend="fast")._core
    # the compiled kernel computes the same contact
    out = np.empty(rk4_kernel.N_DETAIL)
    rk4_kernel.contact_detail(np.asarray(x, float), kappa, 0.5, 0.0, 0.0, 0.0,
                              core.kernel_presets[CONDITIONS.index(cond)],
                              core.kernel_constants, out)
    deriv, cs = core.evaluate(x, kappa, 0.5, 0.0, 0.0, 0.0, CONDITIONS.index(cond),
                              detail=True)
    np.testing.assert_allclose(out[:6], deriv, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(out[6:], cs, rtol=1e-12, atol=1e-9)


@settings(deadline=None, max_examples=200)
@given(sx=st.floats(-0.05, 0.05), sy=st.floats(-0.05, 0.05), spin=st.floats(-1.0, 1.0),
       q=st.floats(1e3, 1e5), cond=st.sampled_from(CONDITIONS))
def test_scalar_limit_equals_vectorised_limit(sx, sy, spin, q, cond):
    p, patch, v = PAPER_PRESETS[cond], VEHICLE.patch, 30.0
    g_ab = patch.shear_modulus_pa * patch.semi_axis_x_m * patch.semi_axis_y_m
    a = polach_wheel(sx, sy, spin, q, p.k_a, p.k_s, p.mu0, p.a_ratio, p.b_spm, v, g_ab,
                     patch.c11, patch.c22, patch.f23_nm, patch.f33_nm2, 1.0)
    b = wheel_creep_forces(sx, sy, spin, q, v, p, patch, "linear", True)
    np.testing.assert_allclose(a, [float(t) for t in b], rtol=1e-9, atol=1e-9)


def test_linear_spin_alone_is_capped_at_mu_q():
    # Hand calculation: pure conicity spin φ = −sin δ0/r0 = −0.15/0.4575 = −0.328 1/m on the
    # left wheel; linear spin gives F_y = −f23 φ ≈ 6 kN (physics.md §2.5), Very Low allows
    # μ0 Q = 0.03 × 55.85 kN/cos δ0 = 1.69 kN at zero creepage.
    p, patch = PAPER_PRESETS["very_low"], VEHICLE.patch
    q = 0.5 * VEHICLE.axle_load_n / math.cos(0.15)
    phi = -math.sin(0.15) / 0.4575
    g_ab = patch.shear_modulus_pa * patch.semi_axis_x_m * patch.semi_axis_y_m
    free = polach_wheel(0.0, 0.0, phi, q, p.k_a, p.k_s, p.mu0, p.a_ratio, p.b_spm, 30.0, g_ab,
                        patch.c11, patch.c22, patch.f23_nm, patch.f33_nm2, 0.0)
    capped = polach_wheel(0.0, 0.0, phi, q, p.k_a, p.k_s, p.mu0, p.a_ratio, p.b_spm, 30.0,
                          g_ab, patch.c11, patch.c22, patch.f23_nm, patch.f33_nm2, 1.0)
    assert free[1] == pytest.approx(-patch.f23_nm * phi) and free[1] > 3 * 0.03 * q
    assert capped[1] == pytest.approx(0.03 * 0.5 * 1.117e5 / math.cos(0.15), rel=1e-12)
    assert capped[0] == 0.0 and capped[2] == free[2]   # the spin moment is not scaled


def test_flange_force_against_a_hand_calculation():
    # y_rel = 8 mm (1 mm past y_fl = 7 mm), ψ = 2 mrad, ẏ = ψ̇ = 0, R = 300 m, V = 20 m/s,
    # k_fl = 5e7 N/m, γ = 65°, μ_f = 0.3, Δr_f = 20 mm, a = 0.7465 m, r0 = 0.4575 m:
    #   N_f  = k_fl d / sin γ            = 5e4 / 0.906308          = 55 168.9 N
    #   s_xf = a κ − Δr_f/r0             = 0.0024883 − 0.0437158    = −0.0412275
    #   s_tf = −ψ cos γ                  = −0.002 × 0.422618        = −0.00084524
    #   |F_f| = μ_f N_f |s|/sqrt(|s|² + 1e-6)  = 16 550.7 × 0.999706 = 16 545.8 N
    #   F_xf = −|F_f| s_xf/|s|           = +16 542.3 N (the flange turns faster than the rail)
    #   F_tf = −|F_f| s_tf/|s|           = +339.15 N
    #   F_fl = −N_f sin γ + F_tf cos γ   = −50 000 + 143.33          = −49 856.7 N
    #   M_f  = −a F_xf                   = −12 348.8 N m (steers the wheelset into the curve)
    f_lat, f_x, m_z, normal = flange_contact(
        0.008, 0.0, 0.002, 0.0, 1 / 300, 20.0, 0.7465, 0.4575, 0.007, 5e7, math.radians(65),
        0.3, 0.02)
    assert normal == pytest.approx(55168.9, rel=1e-5)
    assert f_x == pytest.approx(16542.3, rel=1e-5)
    assert f_lat == pytest.approx(-49856.7, rel=1e-5)
    assert m_z == pytest.approx(-12348.8, rel=1e-5)
    # the friction never exceeds μ_f N_f; the right flange mirrors the left
    assert math.hypot(f_x, (f_lat + 5e4) / math.cos(math.radians(65))) <= 0.3 * normal
    r_lat, r_x, r_m, _ = flange_contact(-0.008, 0.0, -0.002, 0.0, -1 / 300, 20.0, 0.7465,
                                        0.4575, 0.007, 5e7, math.radians(65), 0.3, 0.02)
    assert (r_lat, r_x, r_m) == pytest.approx((-f_lat, f_x, -m_z), rel=1e-12)
    # without friction it is the minimum model's spring; on the tread nothing
    assert flange_contact(0.008, 0.1, 0.002, 0.3, 1 / 300, 20.0, 0.7465, 0.4575, 0.007, 5e7,
                          math.radians(65), 0.0, 0.02)[:3] == pytest.approx((-5e4, 0.0, 0.0))
    assert flange_contact(0.0069, 0.0, 0.002, 0.0, 0.0, 20.0, 0.7465, 0.4575, 0.007, 5e7,
                          math.radians(65), 0.3, 0.02) == (0.0, 0.0, 0.0, 0.0)


def test_dry_r300_curve_at_0p8_cant_deficiency_flanges():
    # h = 150 mm: θ = asin(0.1); a_nc = V²/R − g θ = 0.8 m/s² → V = sqrt(300 (0.8 + 9.81 θ))
    theta = math.asin(0.150 / 1.5)
    speed = math.sqrt(300.0 * (0.8 + 9.81 * theta))
    track = Track([Section("straight", 50.0), Section("transition", 60.0),
                   Section("curve", 200.0, radius_m=300.0, cant_mm=150.0, direction="right")])
    assert track.cant_deficiency_mps2(200.0, speed) == pytest.approx(0.8, rel=1e-9)
    # the pure-rolling offset a r0/(λ R) = 7.6 mm already exceeds the 7 mm clearance
    assert 0.7465 * 0.4575 / (0.15 * 300.0) > VEHICLE.flange_clearance_m
    truth = Simulator(VEHICLE, track, AdhesionMap("dry"), speed, rate_hz=200.0).run()
    body = truth.chainage_m > 180.0
    # the outer (left) flange is in contact through the curve body, pushing the wheelset in
    assert np.all(truth.lateral_m[body] > VEHICLE.flange_clearance_m)
    assert np.all(truth.flange_force_n[body] < -1e3)
    # and each tread wheel stays within Coulomb
    for side in ("left", "right"):
        f = np.hypot(getattr(truth, f"force_x_{side}_n"), getattr(truth, f"force_y_{side}_n"))
        assert np.all(f <= 0.55 * getattr(truth, f"normal_{side}_n") * (1 + 1e-12))

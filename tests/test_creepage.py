"""Creepages, eqs 7–12 corrected (docs/physics.md §3.2) and the irregularity rule (§3.3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rail_adhesion.physics.creepage import (
    roll_rate_radps,
    wheel_creepages,
    wheel_creepages_on_track,
)
from rail_adhesion.physics.geometry import ConicalProfile

R0, A, LAM = 0.45, 0.75, 0.15
CONE = ConicalProfile(R0, LAM, LAM, A)


def test_pure_rolling_line_gives_zero_longitudinal_creepage():
    # §3.2 "Pure rolling": constant κ, ψ̇ = 0 -> s_x = 0 at y0 = a r0 κ / λ (both curve senses).
    for kappa in (1 / 800, -1 / 450):
        y0 = A * R0 * kappa / LAM
        c, _ = wheel_creepages_on_track(CONE, y0, 0.0, 0.0, 0.0, kappa, 30.0)
        assert abs(c.creepage_x_left) < 1e-15
        assert abs(c.creepage_x_right) < 1e-15


def test_longitudinal_creepage_hand_value():
    # Contact-point velocity by hand: left contact moves at V(1 + aκ) − aψ̇, wheel surface at
    # V r_L / r0: s_xL = 9.375e-4 − 3.3333e-4 − 2.5e-4 = 3.541667e-4 (y = 1 mm, ψ̇ = 0.01 rad/s).
    c, _ = wheel_creepages_on_track(CONE, 1e-3, 0.0, 0.0, 0.01, 1 / 800, 30.0)
    assert c.creepage_x_left == pytest.approx(3.5416667e-4, rel=1e-6)
    # right: V(1 − aκ) + aψ̇ against V r_R/r0 -> −9.375e-4 + 3.3333e-4 + 2.5e-4
    assert c.creepage_x_right == pytest.approx(-3.5416667e-4, rel=1e-6)


def test_lateral_creepage_includes_roll_rate_not_roll_angle():
    # eq 8 misprint (§0.3): the r φ̇ term. ẏ = 0.02 m/s, ψ = 1e-4, conical φ̇ = (λ/a) ẏ.
    y, ydot, psi, v = 2e-3, 0.02, 1e-4, 30.0
    c, geo = wheel_creepages_on_track(CONE, y, ydot, psi, 0.0, 0.0, v)
    phidot = LAM / A * ydot
    r_l, r_r = R0 + LAM * y, R0 - LAM * y
    assert c.creepage_y_left == pytest.approx((ydot + r_l * phidot) / v - psi, rel=1e-12)
    assert c.creepage_y_right == pytest.approx((ydot + r_r * phidot) / v - psi, rel=1e-12)
    assert geo.roll_rad == pytest.approx(LAM * y / A)


def test_irregularity_kinematic_following_gives_zero_lateral_creepage():
    # §3.3 unit test: y = y_t, ψ = y_t′, ẏ = V y_t′ (wheelset follows the rail), κ = 0.
    v = 30.0
    x = np.linspace(0.0, 100.0, 41)
    y_t = 3e-3 * np.sin(2 * np.pi * x / 100.0)
    y_tp = 3e-3 * 2 * np.pi / 100.0 * np.cos(2 * np.pi * x / 100.0)
    c, geo = wheel_creepages_on_track(CONE, y_t, v * y_tp, y_tp, 0.0, 0.0, v, y_t, y_tp)
    np.testing.assert_allclose(c.creepage_y_left, 0.0, atol=1e-18)
    np.testing.assert_allclose(c.creepage_y_right, 0.0, atol=1e-18)
    np.testing.assert_allclose(c.creepage_x_left, 0.0, atol=1e-15)
    np.testing.assert_allclose(geo.roll_rad, 0.0, atol=1e-18)
    # The mixed-frame rule (ẏ − V y_t′ with ψ kept) would give s_y = −y_t′ here (§3.3 "Why").
    assert np.max(np.abs(y_tp)) > 1e-4


def test_irregularity_shifts_geometry_only():
    # Geometry at y − y_t (r_L uses y − y_t), but ẏ and ψ untouched.
    c, geo = wheel_creepages_on_track(CONE, 2e-3, 0.0, 0.0, 0.0, 0.0, 30.0, 5e-4, 0.0)
    assert geo.radius_left_m == pytest.approx(R0 + LAM * 1.5e-3)
    assert c.creepage_x_left == pytest.approx(-LAM * 1.5e-3 / R0)
    assert roll_rate_radps(LAM / A, 0.01, 30.0, 2e-4) == pytest.approx(LAM / A * (0.01 - 6e-3))


def test_spin_small_angle_limit():
    # eq 9/12': φ_s ≈ ∓δ/r0 + ψ̇/V − κ to first order in δ (§3.2).
    delta, psidot, kappa, v = 1e-3, 0.02, 1 / 600, 25.0
    cone = ConicalProfile(R0, delta, delta, A)
    c, _ = wheel_creepages_on_track(cone, 0.0, 0.0, 0.0, psidot, kappa, v)
    assert c.spin_left_per_m == pytest.approx(-delta / R0 + psidot / v - kappa, rel=1e-5)
    assert c.spin_right_per_m == pytest.approx(delta / R0 + psidot / v - kappa, rel=1e-5)


def test_vectorised_equals_scalar():
    rng = np.random.default_rng(1)
    n = 20
    args = [rng.normal(0, s, n) for s in (3e-3, 0.02, 2e-4, 0.01)]
    kappa = rng.normal(0, 1e-3, n)
    vec, _ = wheel_creepages_on_track(CONE, *args, kappa, 30.0)
    for i in range(n):
        sc, _ = wheel_creepages_on_track(CONE, *(a[i] for a in args), kappa[i], 30.0)
        assert isinstance(sc.creepage_x_left, float)
        assert sc.creepage_y_right == pytest.approx(vec.creepage_y_right[i], rel=1e-14, abs=1e-20)
        assert sc.spin_left_per_m == pytest.approx(vec.spin_left_per_m[i], rel=1e-14)


@settings(deadline=None, max_examples=60)
@given(
    y=st.floats(-8e-3, 8e-3), ydot=st.floats(-0.1, 0.1), psi=st.floats(-1e-3, 1e-3),
    psidot=st.floats(-0.05, 0.05), kappa=st.floats(-1e-2, 1e-2), v=st.floats(1.0, 80.0),
    delta=st.floats(0.0, 0.3),
)
def test_mirror_maps_left_to_right(y, ydot, psi, psidot, kappa, v, delta):
    # §1 mirror rule: negating the motion and κ maps s_xL' = s_xR and s_yL' = −s_yR, φ_sL' = −φ_sR.
    cone = ConicalProfile(R0, LAM, delta, A)
    c, _ = wheel_creepages_on_track(cone, y, ydot, psi, psidot, kappa, v)
    m, _ = wheel_creepages_on_track(cone, -y, -ydot, -psi, -psidot, -kappa, v)
    tol = 1e-12
    assert math.isclose(m.creepage_x_left, c.creepage_x_right, rel_tol=1e-9, abs_tol=tol)
    assert math.isclose(m.creepage_y_left, -c.creepage_y_right, rel_tol=1e-9, abs_tol=tol)
    assert math.isclose(m.spin_left_per_m, -c.spin_right_per_m, rel_tol=1e-9, abs_tol=tol)


def test_wheel_creepages_direct_geometry():
    geo = CONE.evaluate(0.0)
    c = wheel_creepages(0.0, 0.0, 0.0, geo, 0.0, 0.0, 30.0, A, R0)
    assert c.creepage_x_left == 0.0 and c.creepage_y_left == 0.0
    assert c.spin_left_per_m == pytest.approx(-math.sin(LAM) / R0)
    assert c.spin_right_per_m == pytest.approx(math.sin(LAM) / R0)

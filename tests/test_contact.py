"""Contact mechanics (rail_adhesion.physics.contact) against docs/physics.md §2 and the §10
validation
values.

Expected values come from the §2.4 table by hand, closed forms, limits, or a plain scalar
transcription of the domain formulas written here (``_reference_*``), never from the module's own
output.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rail_adhesion.physics.contact import (
    CONDITION_CODES,
    CONDITIONS,
    PAPER_PRESETS,
    POLACH_2005_PRESETS,
    UNKNOWN_CODE,
    AdhesionPreset,
    ContactPatch,
    friction_coefficient,
    kalker_coefficients,
    open_rails_preset,
    polach_force,
    preset_family,
    wheel_creep_forces,
)

G_PA = 8.0e10
Q_N = 50_000.0
# §10 inputs: a_e = b_e = 5 mm, ν = 0.25 → (C11, C22, C23) = (4.12, 3.67, 1.47) from the table.
PATCH_10 = ContactPatch(5e-3, 5e-3, G_PA, 0.25)
C11_10, C22_10, C23_10 = 4.12, 3.67, 1.47
# §6.3 default patch a_e = 6 mm, b_e = 4 mm (a/b = 1.5); hand interpolation between the table nodes
# 1/0.7 and 1/0.6 (weight 0.3): C11 = 4.54 + 0.3·0.24, C22 = 4.21 + 0.3·0.29, C23 = 1.95 + 0.3·0.28.
PATCH_63 = ContactPatch(6e-3, 4e-3, G_PA, 0.25)
C11_63, C22_63, C23_63 = 4.612, 4.297, 2.034
# Constant friction μ = 0.4 with the Polach 1999 curve shape (k_A = k_S = 1): the §10 #10 setting.
MU04 = AdhesionPreset("test_mu04", k_a=1.0, k_s=1.0, mu0=0.4, a_ratio=1.0, b_spm=0.0)

ALL_PRESETS = [*PAPER_PRESETS.values(), *POLACH_2005_PRESETS.values()]
SPIN_METHODS = ("none", "linear", "polach1999")


def _mu(preset: AdhesionPreset, w: float) -> float:
    """Eq 6 transcribed: μ = μ0 [(1 − A) exp(−B w) + A]."""
    return preset.mu0 * ((1.0 - preset.a_ratio) * math.exp(-preset.b_spm * w) + preset.a_ratio)


def _reference_polach(sx, sy, q, v, preset, a_e, b_e, c11, c22):
    """docs/physics.md §2.1 'correct form', scalar: C = (3/8)(G/a_e)c_jj, ε = (2/3)Cπa_e²b_e
    s/(Qμ)."""
    s = math.hypot(sx, sy)
    if s == 0.0:
        return 0.0, 0.0
    mu = _mu(preset, abs(v) * s)
    c_jj = math.sqrt((c11 * sx / s) ** 2 + (c22 * sy / s) ** 2)
    c = 3.0 / 8.0 * G_PA / a_e * c_jj
    eps = 2.0 / 3.0 * c * math.pi * a_e**2 * b_e / (q * mu) * s
    f = 2.0 * q * mu / math.pi * (preset.k_a * eps / (1.0 + (preset.k_a * eps) ** 2)
                                  + math.atan(preset.k_s * eps))
    return -f * sx / s, -f * sy / s


def _reference_polach1999(sx, sy, phi, q, v, preset, a_e, b_e, c11, c22, c23):
    """docs/physics.md §2.5 Polach 1999 method transcribed literally (bracket as written there)."""
    s_y_spin = sy + phi * a_e
    s_yc = s_y_spin if abs(s_y_spin) > abs(sy) else sy
    s_c = math.hypot(sx, s_yc)
    s = math.hypot(sx, sy)
    if s_c == 0.0:
        return 0.0, 0.0
    c_jj = 0.0 if s == 0.0 else math.sqrt((c11 * sx / s) ** 2 + (c22 * sy / s) ** 2)
    mu = _mu(preset, abs(v) * s)
    eps = math.pi * G_PA * a_e * b_e * c_jj * s_c / (4.0 * q * mu)
    mu_f = 2.0 * mu / math.pi * (preset.k_a * eps / (1.0 + (preset.k_a * eps) ** 2)
                                 + math.atan(preset.k_s * eps))
    k_s = 1.0 + 6.3 * (1.0 - math.exp(-a_e / b_e))
    eps_m = 8.0 * b_e * math.sqrt(a_e * b_e) * G_PA * c23 * abs(s_yc) / (3.0 * k_s * q * mu)
    d = (eps_m**2 - 1.0) / (eps_m**2 + 1.0)
    f_ys = 9.0 / 16.0 * a_e * mu * k_s * (eps_m * (-(d**3) / 3.0 + d**2 / 2.0 - 1.0 / 6.0)
                                          + (1.0 - d**2) ** 1.5 / 3.0)
    return -q * mu_f * sx / s_c, -q * (mu_f * sy + f_ys * phi) / s_c


def _creepage_at_unit_eps(preset, v, c_jj, a_e=5e-3, b_e=5e-3, q=Q_N):
    """Solve ε(s) = 1, i.e. s = 4Qμ(Vs)/(πG a_e b_e c_jj) (§10 #6), by fixed-point iteration."""
    s = 4.0 * q * preset.mu0 / (math.pi * G_PA * a_e * b_e * c_jj)
    for _ in range(200):
        s = 4.0 * q * _mu(preset, v * s) / (math.pi * G_PA * a_e * b_e * c_jj)
    return s


# ------------------------------------------------------------------ Kalker table, §10 #1–#3
def test_kalker_table_values_nu025_unit_ratio():  # §10 #1
    assert kalker_coefficients(1.0, 0.25) == pytest.approx((4.12, 3.67, 1.47), abs=1e-12)


@pytest.mark.parametrize(("ratio", "expected"), [(0.5, (3.62, 3.01, 0.929)),
                                                 (2.0, (5.10, 4.90, 2.62))])
def test_kalker_table_values_nu025(ratio, expected):  # §10 #2
    assert kalker_coefficients(ratio, 0.25) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("ratio", [0.1, 0.15, 0.3, 0.77, 1.0, 1.3, 2.2, 4.0, 7.5, 10.0])
def test_kalker_nu0_c11_equals_c22(ratio):  # §10 #3
    c11, c22, _ = kalker_coefficients(ratio, 0.0)
    assert c11 == pytest.approx(c22, rel=1e-14)


def test_kalker_interpolation_by_hand():
    # Linear in a/b between nodes 0.5 and 0.6 at ν = 0.25.
    assert kalker_coefficients(0.55, 0.25) == pytest.approx((3.67, 3.075, 0.9795), abs=1e-12)
    # Between the reciprocal nodes 1/0.7 and 1/0.6 (§6.3 defaults, a/b = 1.5).
    assert kalker_coefficients(1.5, 0.25) == pytest.approx((C11_63, C22_63, C23_63), abs=1e-12)
    # Quadratic Lagrange in ν at ν = 0.125, a/b = 1: weights (0.375, 0.75, −0.125).
    c11, c22, c23 = kalker_coefficients(1.0, 0.125)
    assert c11 == pytest.approx(0.375 * 3.40 + 0.75 * 4.12 - 0.125 * 5.20, abs=1e-12)
    assert c22 == pytest.approx(0.375 * 3.40 + 0.75 * 3.67 - 0.125 * 3.98, abs=1e-12)
    assert c23 == pytest.approx(0.375 * 1.33 + 0.75 * 1.47 - 0.125 * 1.63, abs=1e-12)
    # At the ν nodes the table row is returned exactly.
    assert kalker_coefficients(10.0, 0.5) == pytest.approx((12.9, 16.0, 18.0), abs=1e-12)
    assert kalker_coefficients(0.1, 0.0) == pytest.approx((2.51, 2.51, 0.334), abs=1e-12)


def test_kalker_vectorised():
    c11, _, _ = kalker_coefficients(np.array([0.5, 1.0, 2.0]), 0.25)
    np.testing.assert_allclose(c11, [3.62, 4.12, 5.10], atol=1e-12)


@pytest.mark.parametrize(("ratio", "nu"), [(0.099, 0.25), (10.01, 0.25), (0.0, 0.25),
                                           (1.0, -0.01), (1.0, 0.51), (math.nan, 0.25)])
def test_kalker_outside_table_raises(ratio, nu):
    with pytest.raises(ValueError):
        kalker_coefficients(ratio, nu)
    with pytest.raises(ValueError):
        ContactPatch(ratio * 4e-3, 4e-3, G_PA, nu)


# ------------------------------------------------------------------ patch, §2.4, §2.6
def test_patch_linear_coefficients():
    p = PATCH_10
    assert p.f11_n == pytest.approx(G_PA * 25e-6 * C11_10, rel=1e-12)  # 8.24e6 N (§10 #14)
    assert p.f11_n == pytest.approx(8.24e6, rel=1e-12)
    assert p.f22_n == pytest.approx(7.34e6, rel=1e-12)
    assert p.f23_nm == pytest.approx(1.47e4, rel=1e-12)  # §2.5 caution: f23 = 1.47e4 N m
    # §6.3 defaults (a_e = 6 mm, b_e = 4 mm): 8.86e6 N, 8.25e6 N, 1.91e4 N m.
    q = PATCH_63
    assert q.f11_n == pytest.approx(G_PA * 24e-6 * C11_63, rel=1e-12)
    assert (q.f11_n, q.f22_n, q.f23_nm) == pytest.approx((8.86e6, 8.25e6, 1.91e4), rel=2e-3)


def test_patch_c33_textbook_consistency():
    # C33 is textbook/unverified (§2.4); the §2.4 closed-form fit gives 1.186 at a/b = 1, ν = 0.25.
    assert PATCH_10.c33 == pytest.approx(1.186, abs=0.01)
    assert PATCH_10.f33_nm2 == pytest.approx(G_PA * (25e-6) ** 2 * PATCH_10.c33, rel=1e-12)


def test_patch_hertz_scaling():  # §2.6: f11, f22 ∝ N^(2/3), f23 ∝ N, f33 ∝ N^(4/3)
    p, r = PATCH_63, 1.7
    s = p.scaled(r)
    assert s.semi_axis_x_m / s.semi_axis_y_m == pytest.approx(1.5, rel=1e-14)
    assert s.f11_n / p.f11_n == pytest.approx(r ** (2 / 3), rel=1e-12)
    assert s.f22_n / p.f22_n == pytest.approx(r ** (2 / 3), rel=1e-12)
    assert s.f23_nm / p.f23_nm == pytest.approx(r, rel=1e-12)
    assert s.f33_nm2 / p.f33_nm2 == pytest.approx(r ** (4 / 3), rel=1e-12)
    k = r ** (1 / 3)
    direct = ContactPatch(6e-3 * k, 4e-3 * k, G_PA, 0.25)
    assert s == direct
    assert (s.c11, s.c22, s.c23, s.c33) == (direct.c11, direct.c22, direct.c23, direct.c33)
    with pytest.raises(ValueError):
        p.scaled(0.0)


# ------------------------------------------------------------------ presets, §2.2, §10 #4–#5
def test_paper_presets_table2():
    expected = {"dry": (1.0, 1.0, 0.55, 0.4, 0.6), "wet": (1.0, 1.0, 0.30, 0.4, 0.2),
                "low": (0.6, 0.2, 0.06, 0.4, 0.2), "very_low": (0.3, 0.1, 0.03, 0.4, 0.1)}
    assert tuple(PAPER_PRESETS) == CONDITIONS
    for name, values in expected.items():
        p = PAPER_PRESETS[name]
        assert (p.k_a, p.k_s, p.mu0, p.a_ratio, p.b_spm) == pytest.approx(values, abs=1e-15)


def test_polach_2005_presets():  # §10 #4
    dry, wet = POLACH_2005_PRESETS["dry"], POLACH_2005_PRESETS["wet"]
    assert (dry.k_a, dry.k_s, dry.a_ratio, dry.b_spm, dry.mu0) == pytest.approx(
        (1.00, 0.40, 0.40, 0.60, 0.55), abs=1e-15)
    assert (wet.k_a, wet.k_s, wet.a_ratio, wet.b_spm, wet.mu0) == pytest.approx(
        (0.30, 0.10, 0.40, 0.20, 0.30), abs=1e-15)
    assert set(POLACH_2005_PRESETS) == {"dry", "wet"}


@pytest.mark.parametrize("condition", ["dry", "wet"])
def test_open_rails_reproduces_polach_2005(condition):  # §10 #5
    ref = POLACH_2005_PRESETS[condition]
    p = open_rails_preset(ref.mu0)
    assert (p.k_a, p.k_s, p.a_ratio, p.b_spm, p.mu0) == pytest.approx(
        (ref.k_a, ref.k_s, ref.a_ratio, ref.b_spm, ref.mu0), abs=1e-12)


def test_open_rails_floors_and_validation():
    p = open_rails_preset(0.1)  # all three below their floors
    assert (p.k_a, p.k_s, p.b_spm, p.a_ratio) == pytest.approx((0.3, 0.1, 0.2, 0.4), abs=1e-15)
    p = open_rails_preset(0.45)  # linear branch
    assert (p.k_a, p.k_s, p.b_spm) == pytest.approx((0.72, 0.28, 0.44), abs=1e-12)
    for bad in (0.0, -0.2, math.nan):
        with pytest.raises(ValueError):
            open_rails_preset(bad)


def test_slope_ratios_and_families():  # §2.3
    assert [PAPER_PRESETS[c].kalker_slope_ratio for c in CONDITIONS] == pytest.approx(
        [1.0, 1.0, 0.4, 0.2])
    assert POLACH_2005_PRESETS["dry"].kalker_slope_ratio == pytest.approx(0.7)
    assert POLACH_2005_PRESETS["wet"].kalker_slope_ratio == pytest.approx(0.2)
    assert preset_family("paper") is PAPER_PRESETS
    assert preset_family("polach2005") is POLACH_2005_PRESETS
    with pytest.raises(ValueError):
        preset_family("open_rails")


def test_condition_codes():
    assert CONDITION_CODES == {"dry": 0, "wet": 1, "low": 2, "very_low": 3}
    assert UNKNOWN_CODE == 255


def test_preset_validation():
    with pytest.raises(ValueError):
        AdhesionPreset("bad", k_a=1.0, k_s=1.0, mu0=0.0, a_ratio=0.4, b_spm=0.6)
    with pytest.raises(ValueError):
        AdhesionPreset("bad", k_a=-1.0, k_s=1.0, mu0=0.3, a_ratio=0.4, b_spm=0.6)


def test_friction_coefficient_eq6():
    p = PAPER_PRESETS["dry"]
    w = np.array([0.0, 0.5, 3.0, 1e3])
    expected = [0.55, 0.55 * (0.6 * math.exp(-0.3) + 0.4), 0.55 * (0.6 * math.exp(-1.8) + 0.4),
                0.55 * 0.4]
    np.testing.assert_allclose(friction_coefficient(p, w), expected, rtol=1e-14)


# ------------------------------------------------------------------ Polach 2005, §2.1, §10 #6–#9
@pytest.mark.parametrize(("k_a", "k_s", "printed"), [(1.0, 1.0, 0.818310), (0.6, 0.2, 0.406528),
                                                    (0.3, 0.1, 0.238667), (1.0, 0.4, 0.560548)])
def test_unit_epsilon_constant_mu(k_a, k_s, printed):  # §10 #6, #9 (Q = 50 kN, μ = 0.3, V = 10)
    closed = 2.0 / math.pi * (k_a / (1.0 + k_a**2) + math.atan(k_s))
    assert closed == pytest.approx(printed, abs=5e-7)
    preset = AdhesionPreset("t", k_a=k_a, k_s=k_s, mu0=0.3, a_ratio=1.0, b_spm=0.0)
    # ε = 1 at w = 4QμV/(πG a_e b_e c11), i.e. s = w/V.
    s = 4.0 * Q_N * 0.3 / (math.pi * G_PA * 25e-6 * C11_10)
    fx, fy = polach_force(s, 0.0, Q_N, 10.0, preset, PATCH_10)
    assert -fx / (Q_N * 0.3) == pytest.approx(closed, rel=1e-12)
    assert fy == 0.0
    # Lateral direction: same with c22.
    s = 4.0 * Q_N * 0.3 / (math.pi * G_PA * 25e-6 * C22_10)
    _, fy = polach_force(0.0, s, Q_N, 10.0, preset, PATCH_10)
    assert -fy / (Q_N * 0.3) == pytest.approx(closed, rel=1e-12)


@pytest.mark.parametrize("preset", ALL_PRESETS, ids=lambda p: p.name)
def test_unit_epsilon_with_mu_of_w(preset):  # §10 #6 with μ evaluated at w = V s
    v = 30.0
    s = _creepage_at_unit_eps(preset, v, C11_10)
    fx, _ = polach_force(s, 0.0, Q_N, v, preset, PATCH_10)
    closed = 2.0 / math.pi * (preset.k_a / (1.0 + preset.k_a**2) + math.atan(preset.k_s))
    assert -fx / (Q_N * _mu(preset, v * s)) == pytest.approx(closed, rel=1e-10)


@pytest.mark.parametrize("preset", ALL_PRESETS, ids=lambda p: p.name)
def test_saturation_limit_is_coulomb(preset):  # §10 #7: F/(Qμ(w)) → 1, not 1 + 2/π
    v = 30.0
    for s in (10.0, 1e3, 1e8):
        fx, _ = polach_force(s, 0.0, Q_N, v, preset, PATCH_10)
        ratio = -fx / (Q_N * _mu(preset, v * s))
        assert ratio <= 1.0 + 1e-12
        assert ratio == pytest.approx(1.0, abs=2e-3 if s == 10.0 else 1e-5)


@pytest.mark.parametrize("preset", ALL_PRESETS, ids=lambda p: p.name)
@pytest.mark.parametrize(("patch", "c11", "c22"), [(PATCH_10, C11_10, C22_10),
                                                   (PATCH_63, C11_63, C22_63)])
def test_small_creepage_slope(preset, patch, c11, c22):  # §10 #8, §2.3
    ab = patch.semi_axis_x_m * patch.semi_axis_y_m
    ratio = 0.5 * (preset.k_a + preset.k_s)
    h = 1e-9
    fx_p, _ = polach_force(h, 0.0, Q_N, 30.0, preset, patch)
    fx_m, _ = polach_force(-h, 0.0, Q_N, 30.0, preset, patch)
    assert -(fx_p - fx_m) / (2 * h) == pytest.approx(ratio * G_PA * ab * c11, rel=1e-6)
    _, fy_p = polach_force(0.0, h, Q_N, 30.0, preset, patch)
    _, fy_m = polach_force(0.0, -h, Q_N, 30.0, preset, patch)
    assert -(fy_p - fy_m) / (2 * h) == pytest.approx(ratio * G_PA * ab * c22, rel=1e-6)


@pytest.mark.parametrize("preset", ALL_PRESETS, ids=lambda p: p.name)
def test_matches_reference_transcription(preset):
    rng = np.random.default_rng(7)
    sx = rng.normal(scale=3e-3, size=60)
    sy = rng.normal(scale=3e-3, size=60)
    fx, fy = polach_force(sx, sy, Q_N, 30.0, preset, PATCH_63)
    ref = np.array([_reference_polach(a, b, Q_N, 30.0, preset, 6e-3, 4e-3, C11_63, C22_63)
                    for a, b in zip(sx, sy, strict=True)])
    np.testing.assert_allclose(fx, ref[:, 0], rtol=1e-11, atol=1e-9)
    np.testing.assert_allclose(fy, ref[:, 1], rtol=1e-11, atol=1e-9)


def test_zero_creepage_gives_zero_force_without_warnings():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fx, fy = polach_force(0.0, 0.0, Q_N, 30.0, PAPER_PRESETS["dry"], PATCH_10)
        assert fx == 0.0
        assert fy == 0.0
        for method in SPIN_METHODS:
            fx, fy, mz = wheel_creep_forces(np.zeros(3), np.zeros(3), 0.0, Q_N, 30.0,
                                            PAPER_PRESETS["low"], PATCH_10, method, True)
            np.testing.assert_array_equal(fx, 0.0)
            np.testing.assert_array_equal(fy, 0.0)
            np.testing.assert_array_equal(mz, 0.0)
        # Zero load: no force, no 0/0.
        fx, fy = polach_force(np.array([0.0, 1e-3]), 0.0, 0.0, 30.0, PAPER_PRESETS["dry"],
                              PATCH_10)
        np.testing.assert_array_equal(fx, 0.0)


def test_force_opposes_creepage():
    p = PAPER_PRESETS["wet"]
    fx, fy = polach_force(2e-3, -1e-3, Q_N, 30.0, p, PATCH_63)
    assert fx < 0.0 < fy
    fx, fy = polach_force(-5e-2, 3e-2, Q_N, 30.0, p, PATCH_63)
    assert fx > 0.0 > fy


def test_broadcasting_shapes():
    p = PAPER_PRESETS["dry"]
    fx, fy = polach_force(np.linspace(0, 1e-2, 4), np.zeros((3, 1)), Q_N, 30.0, p, PATCH_10)
    assert fx.shape == fy.shape == (3, 4)
    fx, fy = polach_force(1e-3, 0.0, Q_N, 30.0, p, PATCH_10)
    assert np.ndim(fx) == np.ndim(fy) == 0
    loads = np.array([3e4, 5e4, 7e4])
    for method in SPIN_METHODS:
        out = wheel_creep_forces(1e-3, 0.0, 0.0, loads, 30.0, p, PATCH_10, method)
        assert [np.shape(x) for x in out] == [(3,)] * 3
        out = wheel_creep_forces(1e-3, 2e-4, 0.1, Q_N, 30.0, p, PATCH_10, method)
        assert [np.ndim(x) for x in out] == [0] * 3


# ------------------------------------------------------------------ peaks (§2.3; §10 loosely)
@pytest.mark.parametrize(("condition", "peak_s", "peak_fq"), [
    ("dry", 8.7e-3, 0.4870), ("wet", 7.8e-3, 0.2891), ("low", 1.7e-2, 0.0535),
    ("very_low", 2.4e-2, 0.0276)])
def test_peak_of_paper_presets(condition, peak_s, peak_fq):
    p = PAPER_PRESETS[condition]
    s = np.logspace(-4, 0, 4001)
    fq = -polach_force(s, 0.0, Q_N, 30.0, p, PATCH_10)[0] / Q_N
    i = int(np.argmax(fq))
    assert 0 < i < s.size - 1  # an interior maximum: the curve rises then falls (B > 0)
    # dF/ds = 0 there: the reference transcription's central difference changes sign.
    dfx = [(_reference_polach(x * 1.001, 0, Q_N, 30.0, p, 5e-3, 5e-3, C11_10, C22_10)[0]
            - _reference_polach(x / 1.001, 0, Q_N, 30.0, p, 5e-3, 5e-3, C11_10, C22_10)[0])
           for x in (s[i - 2], s[i + 2])]
    assert dfx[0] < 0.0 < dfx[1]  # −F_x rises before the peak and falls after it
    assert fq[i] <= p.mu0
    # [computed] §10 peaks: loose agreement only.
    assert s[i] == pytest.approx(peak_s, rel=0.1)
    assert fq[i] == pytest.approx(peak_fq, rel=0.01)


# ------------------------------------------------------------------ spin, §2.5, §10 #10
@pytest.mark.parametrize("method", ["linear", "polach1999"])
def test_linear_kalker_limit_with_spin(method):  # §10 #10
    f22 = G_PA * 25e-6 * C22_10
    f23 = G_PA * (25e-6) ** 1.5 * C23_10
    fx, fy, _ = wheel_creep_forces(1e-6, 0.0, 0.0, Q_N, 10.0, MU04, PATCH_10, method)
    assert fx == pytest.approx(-8.24, abs=5e-3)
    assert fy == 0.0
    fx, fy, _ = wheel_creep_forces(0.0, 1e-6, 0.0, Q_N, 10.0, MU04, PATCH_10, method)
    assert fy == pytest.approx(-7.34, abs=5e-3)
    assert fx == 0.0
    for phi, printed, tol in ((1e-5, -7.487, 5e-4), (-1e-5, -7.193, 5e-4), (1e-4, -8.81, 5e-3)):
        linear_kalker = -f22 * 1e-6 - f23 * phi
        assert linear_kalker == pytest.approx(printed, abs=tol)
        _, fy, _ = wheel_creep_forces(0.0, 1e-6, phi, Q_N, 10.0, MU04, PATCH_10, method)
        assert fy == pytest.approx(printed, abs=tol)
        assert fy == pytest.approx(linear_kalker, rel=1e-5)


def test_linear_spin_yaw_moment():
    p = PAPER_PRESETS["dry"]
    s_y, phi = 2e-4, 0.05
    _, fy_none, mz_none = wheel_creep_forces(0.0, s_y, phi, Q_N, 30.0, p, PATCH_63, "none")
    _, fy_lin, mz_lin = wheel_creep_forces(0.0, s_y, phi, Q_N, 30.0, p, PATCH_63, "linear")
    f23 = G_PA * (24e-6) ** 1.5 * C23_63
    assert fy_lin - fy_none == pytest.approx(-f23 * phi, rel=1e-12)
    assert mz_none == 0.0
    assert mz_lin == pytest.approx(f23 * s_y - PATCH_63.f33_nm2 * phi, rel=1e-12)


def test_polach1999_spin_term_matches_printed_bracket():
    # Pure spin: s_yC = φ a_e and μ_F = 0, so F_y = −Q F_yS φ/|φ a_e| exposes F_yS for
    # ε_M ~ 0.01…100.
    p = PAPER_PRESETS["dry"]
    for phi in (1e-3, 1e-2, 0.1, 0.5, 2.0, 10.0, 100.0, -0.7):
        _, fy, _ = wheel_creep_forces(0.0, 0.0, phi, Q_N, 30.0, p, PATCH_63, "polach1999")
        ref = _reference_polach1999(0.0, 0.0, phi, Q_N, 30.0, p, 6e-3, 4e-3, C11_63, C22_63,
                                    C23_63)
        assert fy == pytest.approx(ref[1], rel=1e-9)


@settings(deadline=None, max_examples=200)
@given(sx=st.floats(-0.05, 0.05), sy=st.floats(-0.05, 0.05), phi=st.floats(-2.0, 2.0),
       preset=st.sampled_from(ALL_PRESETS))
def test_polach1999_matches_reference_transcription(sx, sy, phi, preset):
    fx, fy, _ = wheel_creep_forces(sx, sy, phi, Q_N, 30.0, preset, PATCH_63, "polach1999")
    rx, ry = _reference_polach1999(sx, sy, phi, Q_N, 30.0, preset, 6e-3, 4e-3, C11_63, C22_63,
                                   C23_63)
    scale = Q_N * preset.mu0 * 1e-10 + 1e-12
    assert fx == pytest.approx(rx, rel=1e-8, abs=scale)
    assert fy == pytest.approx(ry, rel=1e-8, abs=scale)


def test_polach1999_without_spin_equals_polach_2005():
    p = POLACH_2005_PRESETS["dry"]
    sx, sy = np.array([1e-4, -3e-3, 2e-2]), np.array([-2e-4, 1e-3, 0.0])
    fx, fy, _ = wheel_creep_forces(sx, sy, 0.0, Q_N, 30.0, p, PATCH_63, "polach1999")
    rx, ry = polach_force(sx, sy, Q_N, 30.0, p, PATCH_63)
    np.testing.assert_allclose(fx, rx, rtol=1e-12)
    np.testing.assert_allclose(fy, ry, rtol=1e-12)


def test_limit_to_friction_caps_linear_spin():
    # §2.5 caution: Very Low, Q = 50 kN, φ_s = 0.2 1/m gives f23 φ_s ≈ 2.9 kN > μ0 Q = 1.5 kN.
    p = PAPER_PRESETS["very_low"]
    fx0, fy0, mz0 = wheel_creep_forces(1e-4, 1e-4, 0.2, Q_N, 30.0, p, PATCH_10, "linear")
    assert math.hypot(fx0, fy0) > p.mu0 * Q_N
    fx, fy, mz = wheel_creep_forces(1e-4, 1e-4, 0.2, Q_N, 30.0, p, PATCH_10, "linear", True)
    s = math.hypot(1e-4, 1e-4)
    assert math.hypot(fx, fy) == pytest.approx(_mu(p, 30.0 * s) * Q_N, rel=1e-12)
    assert fx / fy == pytest.approx(fx0 / fy0, rel=1e-12)  # direction kept
    assert mz == mz0


def test_unknown_spin_method():
    with pytest.raises(ValueError):
        wheel_creep_forces(0.0, 0.0, 0.0, Q_N, 30.0, MU04, PATCH_10, "fastsim")


# ------------------------------------------------------------------ Hypothesis invariants
creepage = st.floats(allow_nan=False, allow_infinity=False)
moderate = st.floats(-1e100, 1e100)
# |s| must stay below the largest float for the bound to be exact (sqrt(s_x² + s_y²) overflows).
huge = st.floats(-1e300, 1e300)
load = st.one_of(st.just(0.0), st.floats(1e-3, 1e9))
speed = st.floats(-1e4, 1e4)
presets = st.one_of(st.sampled_from(ALL_PRESETS),
                    st.floats(0.01, 1.0).map(open_rails_preset))


@settings(deadline=None, max_examples=200)
@given(sx=huge, sy=huge, q=load, v=speed, preset=presets)
def test_coulomb_bound_without_spin(sx, sy, q, v, preset):
    fx, fy, _ = wheel_creep_forces(sx, sy, 0.0, q, v, preset, PATCH_63, "none")
    s = math.hypot(sx, sy)
    bound = _mu(preset, abs(v) * s) * q
    assert math.hypot(fx, fy) <= bound * (1.0 + 1e-12)


@settings(deadline=None, max_examples=200)
@given(sx=moderate, sy=moderate, phi=moderate, q=load, v=speed, preset=presets,
       method=st.sampled_from(["linear", "polach1999"]))
def test_coulomb_bound_with_limit(sx, sy, phi, q, v, preset, method):
    fx, fy, _ = wheel_creep_forces(sx, sy, phi, q, v, preset, PATCH_63, method, True)
    bound = _mu(preset, abs(v) * math.hypot(sx, sy)) * q
    assert math.hypot(fx, fy) <= bound * (1.0 + 1e-12)


@settings(deadline=None, max_examples=200)
@given(sx=moderate, sy=moderate, phi=moderate, q=load, v=speed, preset=presets,
       method=st.sampled_from(SPIN_METHODS), limit=st.booleans())
def test_forces_odd_in_creepage(sx, sy, phi, q, v, preset, method, limit):
    plus = wheel_creep_forces(sx, sy, phi, q, v, preset, PATCH_63, method, limit)
    minus = wheel_creep_forces(-sx, -sy, -phi, q, v, preset, PATCH_63, method, limit)
    for a, b in zip(plus, minus, strict=True):
        assert a == -b


@settings(deadline=None, max_examples=200)
@given(sx=creepage, sy=creepage, q=load, v=speed, preset=presets)
def test_finite_for_any_finite_creepage(sx, sy, q, v, preset):
    # Beyond ~1e308 the intermediate s or w = V s may overflow to ∞ (handled); never 0/0 or ∞/∞.
    with np.errstate(over="ignore", invalid="raise", divide="raise"):
        fx, fy = polach_force(np.array([sx, 0.0, sx]), np.array([sy, 0.0, 0.0]), q, v, preset,
                              PATCH_10)
        out = wheel_creep_forces(sx, sy, 0.0, q, v, preset, PATCH_10, "none")
    assert np.all(np.isfinite(fx))
    assert np.all(np.isfinite(fy))
    assert all(np.isfinite(x) for x in out)


@settings(deadline=None, max_examples=200)
@given(sx=moderate, sy=moderate, phi=moderate, q=load, v=speed, preset=presets,
       method=st.sampled_from(["linear", "polach1999"]), limit=st.booleans())
def test_finite_with_spin(sx, sy, phi, q, v, preset, method, limit):
    with np.errstate(all="raise", under="ignore"):
        out = wheel_creep_forces(sx, sy, phi, q, v, preset, PATCH_10, method, limit)
    assert all(np.isfinite(x) for x in out)


@settings(deadline=None, max_examples=200)
@given(sx=st.floats(-1e100, 1e100), sy=st.floats(-1e100, 1e100), q=st.floats(1.0, 1e7),
       v=speed, preset=presets)
def test_force_antiparallel_to_creepage(sx, sy, q, v, preset):
    s = math.hypot(sx, sy)
    if s < 1e-150:
        return
    fx, fy = polach_force(sx, sy, q, v, preset, PATCH_63)
    f = math.hypot(fx, fy)
    if f == 0.0:
        return
    ux, uy = sx / s, sy / s
    # Unit force direction equals minus the unit creepage direction.
    assert fx / f == pytest.approx(-ux, abs=1e-12)
    assert fy / f == pytest.approx(-uy, abs=1e-12)


def test_stacked_presets_give_each_presets_forces_exactly():
    """polach_force over StackedPresets (rows) = polach_force per preset, bit for bit —
    including a constant-μ preset (B = 0) at an overflowing slip velocity."""
    from rail_adhesion.physics.contact import (
        PAPER_PRESETS,
        AdhesionPreset,
        ContactPatch,
        polach_force,
        stacked_presets,
    )

    presets = dict(PAPER_PRESETS)
    presets["constant"] = AdhesionPreset("constant", 1.0, 0.4, 0.3, 0.5, 0.0)
    patch = ContactPatch(6e-3, 5e-3, 8.2e10, 0.28)
    rng = np.random.default_rng(5)
    sx = np.concatenate([rng.normal(0.0, 3e-3, 50), [0.0, 1e-300, 1e250]])
    sy = np.concatenate([rng.normal(0.0, 3e-3, 50), [0.0, 0.0, 1e250]])
    fx, fy = polach_force(sx[None, :], sy[None, :], 60e3, 30.0, stacked_presets(presets), patch)
    assert fx.shape == (len(presets), sx.size)
    for i, preset in enumerate(presets.values()):
        ex, ey = polach_force(sx, sy, 60e3, 30.0, preset, patch)
        assert np.array_equal(fx[i], ex) and np.array_equal(fy[i], ey), preset.name

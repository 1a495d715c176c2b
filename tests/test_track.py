"""Track geometry (docs/physics.md §5): curvature and cant ramps, curving formulae, position,
irregularity spectrum, adhesion patches."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from rail_adhesion.physics.track import (
    SEGMENT_CURVE,
    SEGMENT_STRAIGHT,
    SEGMENT_TRANSITION,
    AdhesionMap,
    AlignmentIrregularity,
    GeoOrigin,
    Section,
    Track,
    german_alignment_psd,
)

G = 9.81
WGS84_A, WGS84_F = 6378137.0, 1 / 298.257223563


def curve_track(direction="right", radius=800.0, cant=120.0, lt=80.0, geo=None):
    return Track([
        Section("straight", 300.0),
        Section("transition", lt),
        Section("curve", 400.0, radius, cant, direction),
        Section("transition", lt),
        Section("straight", 300.0),
    ], rail_spacing_m=1.5, geo_origin=geo)


def haversine_m(lat1, lon1, lat2, lon2, radius):
    p1, p2 = math.radians(lat1), math.radians(lat2)
    dp, dl = p2 - p1, math.radians(lon2 - lon1)
    h = math.sin(dp / 2) ** 2 + math.cos(p1) * math.cos(p2) * math.sin(dl / 2) ** 2
    return 2 * radius * math.asin(math.sqrt(h))


def radii(lat_deg):
    e2 = WGS84_F * (2 - WGS84_F)
    w = 1 - e2 * math.sin(math.radians(lat_deg)) ** 2
    return WGS84_A * (1 - e2) / w**1.5, WGS84_A / math.sqrt(w)  # meridian M, prime vertical N


# -- §5.2 curving example, §10 #19 -----------------------------------------------------------

def test_curving_example_section_10_19():
    t = curve_track()
    x = 580.0  # curve body
    theta = t.cant_rad(x)
    a_nc = t.cant_deficiency_mps2(x, 30.0)
    assert theta == pytest.approx(0.080, abs=5e-4)
    assert a_nc == pytest.approx(0.340, abs=1e-3)
    assert 1.5 / G * a_nc * 1000 == pytest.approx(52.0, abs=0.5)  # h_d [mm]
    assert math.sqrt(G * theta / t.curvature(x)) == pytest.approx(25.1, abs=0.05)  # V_bal
    assert theta == pytest.approx(math.asin(0.120 / 1.5), rel=1e-12)
    assert t.cant_height_m(x) == pytest.approx(0.120)


def test_ramps_are_linear_between_neighbour_values():
    t = curve_track()
    kc, tc = 1 / 800, math.asin(0.08)
    for frac in (0.0, 0.25, 0.5, 0.9):
        assert t.curvature(300 + 80 * frac) == pytest.approx(kc * frac, abs=1e-15)
        assert t.cant_rad(300 + 80 * frac) == pytest.approx(tc * frac, abs=1e-15)
        assert t.curvature(780 + 80 * frac) == pytest.approx(kc * (1 - frac), abs=1e-15)
    x = np.linspace(300, 380, 17)
    assert np.allclose(np.diff(t.curvature(x), 2), 0.0, atol=1e-16)


def test_continuous_at_every_breakpoint():
    t = curve_track()
    eps = 1e-7
    for b in t.breakpoints_m:
        for f in (t.curvature, t.cant_rad):
            assert abs(f(b + eps) - f(b - eps)) < 1e-9, b
    np.testing.assert_allclose(t.breakpoints_m, [0, 300, 380, 780, 860, 1160])
    assert t.length_m == 1160


def test_gradient_only_in_transitions_section_10_18():
    t = curve_track(lt=60.0)
    x = np.linspace(0, t.length_m, 5801)
    seg = t.segment(x)
    grad = t.curvature_gradient(x)
    cant_grad = t.cant_gradient(x)
    in_tr = seg == SEGMENT_TRANSITION
    assert np.all(grad[~in_tr] == 0) and np.all(cant_grad[~in_tr] == 0)
    assert np.all(np.abs(grad[in_tr]) == pytest.approx(1 / 800 / 60))
    assert t.curvature_gradient(320.0) > 0 > t.curvature_gradient(800.0)
    a_nc = t.cant_deficiency_mps2(x, 30.0)
    steady = (grad == 0) & (np.abs(a_nc) > 1e-12)
    assert np.all(seg[steady] == SEGMENT_CURVE)
    assert set(np.unique(seg)) == {SEGMENT_STRAIGHT, SEGMENT_TRANSITION, SEGMENT_CURVE}
    assert t.curvature_gradient(-5.0) == 0.0 and t.curvature_gradient(2000.0) == 0.0


def test_transition_between_two_curves_and_at_track_ends():
    t = Track([
        Section("transition", 50.0),
        Section("curve", 100.0, 1000.0, 100.0, "right"),
        Section("transition", 100.0),
        Section("curve", 100.0, 500.0, 60.0, "left"),
        Section("transition", 40.0),
    ])
    assert t.curvature(0.0) == 0.0 and t.curvature(25.0) == pytest.approx(0.5e-3)
    assert t.curvature(200.0) == pytest.approx(0.5 * (1e-3 - 2e-3))
    assert t.cant_rad(200.0) == pytest.approx(0.5 * (math.asin(0.1 / 1.5) - math.asin(0.06 / 1.5)))
    assert t.curvature(370.0) == pytest.approx(-2e-3 * 0.5)
    assert t.curvature(t.length_m) == pytest.approx(0.0, abs=1e-18)


@pytest.mark.parametrize("sections", [
    [Section("straight", 10.0), Section("transition", 10.0), Section("straight", 10.0)],
    [Section("transition", 10.0)],
    [Section("curve", 10.0, 500.0, 0.0, "right"), Section("transition", 10.0),
     Section("transition", 10.0), Section("straight", 10.0)],
])
def test_transition_without_a_curve_is_rejected(sections):
    with pytest.raises(ValueError):
        Track(sections)


def test_left_curve_mirrors_right_curve():
    geo = GeoOrigin(52.0, -1.0, 0.0)
    r, left = curve_track("right", geo=geo), curve_track("left", geo=geo)
    x = np.linspace(-10, 1200, 1211)
    for f in ("curvature", "curvature_gradient", "cant_rad", "cant_gradient"):
        np.testing.assert_array_equal(getattr(left, f)(x), -getattr(r, f)(x))
    np.testing.assert_allclose(left.cant_deficiency_mps2(x, 30), -r.cant_deficiency_mps2(x, 30))
    er, nr = r.local_en_m(x)
    el, nl = left.local_en_m(x)
    np.testing.assert_allclose(el, -er, atol=1e-9)  # mirror about the initial (north) line
    np.testing.assert_allclose(nl, nr, atol=1e-9)


@settings(deadline=None)
@given(x=st.lists(st.floats(-50, 1250), min_size=1, max_size=20))
def test_vectorised_matches_scalar(x):
    t = curve_track()
    arr = np.array(x)
    for f in (t.curvature, t.cant_rad, t.curvature_gradient, t.segment):
        assert np.array_equal(f(arr), np.array([f(v) for v in x]))
    assert np.all(np.abs(t.curvature(arr)) <= 1 / 800 + 1e-18)


# -- plan position ---------------------------------------------------------------------------

@pytest.mark.parametrize("heading,length", [(90.0, 1000.0), (0.0, 2500.0)])
def test_straight_moves_along_heading(heading, length):
    lat0, lon0 = 52.765, -1.23
    t = Track([Section("straight", length)], geo_origin=GeoOrigin(lat0, lon0, heading))
    lat, lon = t.latlon(length)
    m, n = radii(lat0)
    radius = n if heading == 90.0 else m  # local radius of curvature along that direction
    d = haversine_m(lat0, lon0, lat, lon, radius)
    assert d == pytest.approx(length, rel=1e-6)
    if heading == 90.0:
        assert lat == pytest.approx(lat0, abs=1e-12) and lon > lon0
    else:
        assert lon == pytest.approx(lon0, abs=1e-12) and lat > lat0


def test_full_circle_returns_to_start():
    radius = 500.0
    quarter = Section("curve", math.pi * radius / 2, radius, 0.0, "right")
    t = Track([quarter] * 4, geo_origin=GeoOrigin(52.0, 0.5, 30.0))
    e, n = t.local_en_m(t.length_m)
    assert math.hypot(e, n) < 1e-6 * t.length_m
    lat, lon = t.latlon(t.length_m)
    assert (lat, lon) == pytest.approx((52.0, 0.5), abs=1e-9)
    e, n = t.local_en_m(np.linspace(0, t.length_m, 401))
    assert np.max(np.hypot(e, n)) == pytest.approx(2 * radius, rel=1e-6)  # diameter
    assert t.heading_deg(t.length_m) == pytest.approx(30.0 + 360.0)


def test_right_curve_turns_clockwise():
    radius = 400.0
    t = Track([Section("curve", math.pi * radius / 2, radius, 0.0, "right")])
    e, n = t.local_en_m(t.length_m)
    # Heading north, a right-hand quarter circle ends at (R, R), heading east.
    assert (e, n) == pytest.approx((radius, radius), abs=1e-4)
    assert t.heading_deg(t.length_m) == pytest.approx(90.0)
    assert np.all(np.diff(t.heading_deg(np.linspace(0, t.length_m, 50))) > 0)
    assert np.isnan(t.latlon(10.0)[0]) and np.isnan(t.latlon(np.zeros(3))[1]).all()


# -- irregularity (§5.3) ---------------------------------------------------------------------

@pytest.mark.parametrize("level", ["low", "high"])
def test_irregularity_variance_matches_psd_integral(level):
    ir = AlignmentIrregularity(level, seed=1)
    lo, hi = 2 * math.pi / 200, 2 * math.pi / 1.0
    integral = quad(lambda w: float(german_alignment_psd(w, level)), lo, hi, limit=200,
                    points=[0.05, 0.2, 1.0])[0]
    assert ir.band_variance_m2() == pytest.approx(integral, rel=1e-6)
    assert ir.variance_m2 == pytest.approx(integral, rel=0.03)  # one seed: quadrature only


def test_irregularity_rms_statistics():
    # Ensemble over seeds, three well-separated points each: E[y_t²] = ∫ S dΩ (one-sided).
    xs = np.array([0.0, 7000.0, 15000.0])
    sq = [AlignmentIrregularity("low", seed=s)(xs)[0] ** 2 for s in range(800)]
    lo, hi = 2 * math.pi / 200, 2 * math.pi / 1.0
    integral = quad(lambda w: float(german_alignment_psd(w, "low")), lo, hi, limit=200)[0]
    assert np.mean(sq) == pytest.approx(integral, rel=0.12)  # ~5σ of the sampling error
    # Spatial check along one long sample.
    y, _ = AlignmentIrregularity("high", seed=2)(np.arange(0.0, 60_000.0, 1.37))
    hi_int = quad(lambda w: float(german_alignment_psd(w, "high")), lo, hi, limit=200)[0]
    assert np.mean(y**2) == pytest.approx(hi_int, rel=0.15)
    assert 1e-3 < math.sqrt(integral) < 5e-3  # a few mm RMS for the low level


def test_irregularity_derivative_matches_finite_difference():
    ir = AlignmentIrregularity("high", seed=4)
    x = np.linspace(0, 500, 301)
    h = 1e-4
    _, dy = ir(x)
    fd = (ir(x + h)[0] - ir(x - h)[0]) / (2 * h)
    np.testing.assert_allclose(dy, fd, rtol=0, atol=1e-6 * np.max(np.abs(dy)))


def test_irregularity_is_reproducible():
    x = np.linspace(0, 1000, 101)
    a, b, c = (AlignmentIrregularity("low", s)(x)[0] for s in (9, 9, 10))
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)
    t = Track([Section("straight", 100.0)], irregularity=AlignmentIrregularity("low", 9))
    assert t.irregularity(50.0) == AlignmentIrregularity("low", 9)(50.0)
    assert Track([Section("straight", 100.0)]).irregularity(np.ones(4))[1].tolist() == [0.0] * 4


def test_irregularity_rejects_bad_level():
    with pytest.raises(ValueError):
        AlignmentIrregularity("medium", 0)


# -- adhesion map ----------------------------------------------------------------------------

def test_adhesion_map_codes_and_half_open_patches():
    m = AdhesionMap("wet", [(520.0, 600.0, "low"), (100.0, 150.0, "very_low"),
                            (600.0, 650.0, "dry")])
    x = np.array([0.0, 99.999, 100.0, 149.999, 150.0, 519.9, 520.0, 599.999, 600.0, 650.0])
    codes = m.condition_code(x)
    assert codes.dtype == np.uint8
    assert codes.tolist() == [1, 1, 3, 3, 1, 1, 2, 2, 0, 1]
    assert m.condition(560.0) == "low" and m.condition_code(5.0) == 1
    assert m.condition(x)[2] == "very_low"
    np.testing.assert_array_equal(m.breakpoints_m, [100, 150, 520, 600, 650])
    assert AdhesionMap().condition_code(np.arange(3)).tolist() == [0, 0, 0]


@pytest.mark.parametrize("default,patches", [
    ("muddy", []),
    ("dry", [(0.0, 10.0, "icy")]),
    ("dry", [(10.0, 10.0, "low")]),
    ("dry", [(0.0, 20.0, "low"), (19.0, 30.0, "wet")]),
])
def test_adhesion_map_rejects(default, patches):
    with pytest.raises(ValueError):
        AdhesionMap(default, patches)

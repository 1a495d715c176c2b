"""Contact geometry (docs/physics.md §2.7): conical default, tabulated profiles, shipped table."""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rail_adhesion.physics.geometry import TABLE_COLUMNS, ConicalProfile, TabulatedProfile

R0, LAM, A = 0.4575, 0.15, 0.7465
SHIPPED = Path(__file__).resolve().parents[1] / "config" / "profiles" / "synthetic_cone_arc.csv"


def cone_table(lam=LAM, delta0=0.04, r0=R0, a=A, y_max=0.01, n=41):
    """Columns of a cone table written from the closed form r = r0 ± λy, φ = λy/a."""
    y = np.linspace(-y_max, y_max, n)
    return y, r0 + lam * y, r0 - lam * y, np.full(n, delta0), np.full(n, delta0), lam * y / a


def write_csv(path, cols, header=None, meta=True):
    lines = []
    if meta:
        lines += [f"# half_spacing_m: {A}", f"# nominal_radius_m: {R0}"]
    lines.append(header or ",".join(TABLE_COLUMNS))
    lines += [",".join(repr(float(v)) for v in row) for row in zip(*cols, strict=True)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_conical_closed_form():
    p = ConicalProfile(R0, LAM, None, A)
    g = p.evaluate(0.004)
    assert g.radius_left_m == pytest.approx(R0 + 0.15 * 0.004)
    assert g.radius_right_m == pytest.approx(R0 - 0.15 * 0.004)
    assert g.angle_left_rad == g.angle_right_rad == pytest.approx(0.15)  # δ0 = λ when unset
    assert g.roll_rad == pytest.approx(0.15 * 0.004 / 0.7465)
    assert g.roll_per_m == pytest.approx(0.15 / 0.7465)
    assert isinstance(g.radius_left_m, float)


def test_conical_separate_contact_angle_and_arrays():
    p = ConicalProfile(R0, LAM, 0.03, A)
    y = np.array([[-0.002, 0.0], [0.001, 0.005]])
    g = p.evaluate(y)
    assert g.angle_left_rad.shape == y.shape
    np.testing.assert_allclose(g.angle_right_rad, 0.03)
    np.testing.assert_allclose(g.radius_left_m - g.radius_right_m, 2 * LAM * y)


def test_knife_edge_roll_is_the_documented_approximation():
    # §2.7: exact knife-edge roll λy/(a − λ r0) is ~10 % larger at λ = 0.15.
    p = ConicalProfile(R0, LAM, None, A)
    exact = LAM * 0.003 / (A - LAM * R0)
    assert exact / p.evaluate(0.003).roll_rad == pytest.approx(1.1012, abs=2e-3)


@settings(deadline=None)
@given(y=st.floats(-0.01, 0.01), lam=st.floats(0.01, 0.5))
def test_cone_table_reduces_to_conical(y, lam):
    tab = TabulatedProfile(*cone_table(lam=lam), half_spacing_m=A)
    cone = ConicalProfile(R0, lam, 0.04, A)
    gt, gc = tab.evaluate(y), cone.evaluate(y)
    for name in ("radius_left_m", "radius_right_m", "angle_left_rad", "angle_right_rad",
                 "roll_rad", "roll_per_m"):
        assert getattr(gt, name) == pytest.approx(getattr(gc, name), rel=1e-9, abs=1e-12), name
    assert tab.nominal_radius_m == pytest.approx(R0)
    assert tab.equivalent_conicity() == pytest.approx(lam, rel=1e-9)


def test_table_clamps_outside():
    tab = TabulatedProfile(*cone_table(), half_spacing_m=A)
    g = tab.evaluate(np.array([-0.05, 0.02]))
    np.testing.assert_allclose(g.radius_left_m, [R0 - LAM * 0.01, R0 + LAM * 0.01])
    np.testing.assert_allclose(g.roll_rad, [-LAM * 0.01 / A, LAM * 0.01 / A])
    np.testing.assert_array_equal(g.roll_per_m, [0.0, 0.0])


def test_table_linear_between_rows():
    y = np.array([-0.01, 0.0, 0.01])
    tab = TabulatedProfile(y, [0.45, 0.46, 0.48], [0.48, 0.46, 0.45], [0.1, 0.1, 0.3],
                           [0.3, 0.1, 0.1], [-0.02, 0.0, 0.03], half_spacing_m=A)
    g = tab.evaluate(0.0025)
    assert g.radius_left_m == pytest.approx(0.465)
    assert g.angle_left_rad == pytest.approx(0.15)
    assert g.roll_per_m == pytest.approx(3.0)  # slope of the right segment, 0.03 / 0.01
    assert tab.evaluate(-0.005).roll_per_m == pytest.approx(2.0)


def test_from_file_reads_metadata(tmp_path):
    path = write_csv(tmp_path / "cone.csv", cone_table())
    tab = TabulatedProfile.from_file(path)
    assert tab.half_spacing_m == A and tab.nominal_radius_m == R0
    assert tab.evaluate(0.003).roll_rad == pytest.approx(LAM * 0.003 / A)


@pytest.mark.parametrize("case", ["header", "no_meta", "decreasing", "no_zero"])
def test_from_file_rejects_bad_tables(tmp_path, case):
    cols = list(cone_table())
    kwargs = {}
    if case == "header":
        kwargs["header"] = "y,rl,rr,dl,dr,phi"
    elif case == "no_meta":
        kwargs["meta"] = False
    elif case == "decreasing":
        cols = [c[::-1] for c in cols]
    elif case == "no_zero":
        cols = [c[25:] for c in cols]
    path = write_csv(tmp_path / "bad.csv", cols, **kwargs)
    with pytest.raises(ValueError):
        TabulatedProfile.from_file(path)


def test_shipped_table_is_a_mirror_symmetric_pair():
    tab = TabulatedProfile.from_file(SHIPPED)
    y = np.linspace(-0.0095, 0.0095, 77)
    g, m = tab.evaluate(y), tab.evaluate(-y)
    np.testing.assert_allclose(g.radius_left_m, m.radius_right_m, rtol=0, atol=1e-12)
    np.testing.assert_allclose(g.angle_left_rad, m.angle_right_rad, rtol=0, atol=1e-12)
    np.testing.assert_allclose(g.roll_rad, -m.roll_rad, rtol=0, atol=1e-12)
    assert tab.nominal_radius_m == pytest.approx(0.4575)
    assert tab.half_spacing_m == pytest.approx(0.7465)


def test_shipped_table_matches_its_documented_model():
    tab = TabulatedProfile.from_file(SHIPPED)
    # Tread cone region (|y| ≤ u0 = 0.5 mm): r_L − r_R = 2 γ0 y with γ0 = 0.12 (README).
    g = tab.evaluate(0.00025)
    assert g.radius_left_m - g.radius_right_m == pytest.approx(2 * 0.12 * 0.00025, rel=1e-6)
    assert g.angle_right_rad == pytest.approx(np.arctan(0.12), rel=1e-6)
    # Roll rule φ = (r_L − r_R)/(2a) throughout.
    y = np.linspace(-0.01, 0.01, 41)
    g = tab.evaluate(y)
    np.testing.assert_allclose(g.roll_rad, (g.radius_left_m - g.radius_right_m) / (2 * A),
                               atol=1e-12)


def test_shipped_table_conicity_rises_toward_flange():
    tab = TabulatedProfile.from_file(SHIPPED)
    lam = [tab.equivalent_conicity(a) for a in (0.001, 0.003, 0.005, 0.007)]
    assert np.all(np.diff(lam) > 0)
    assert abs(lam[1] - 0.15) < 0.01  # README: λ_e(3 mm) ≈ 0.147, close to the default 0.15
    g = tab.evaluate(np.array([0.0, 0.007]))
    assert g.angle_left_rad[1] > 3 * g.angle_left_rad[0]  # contact angle rises at the flange root

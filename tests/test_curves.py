"""Creep-curve table and files (rail_adhesion.physics.curves), docs/physics.md §2.1–§2.3."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from rail_adhesion.physics.contact import CONDITIONS, ContactPatch
from rail_adhesion.physics.curves import (
    creep_curve_table,
    default_creepages,
    write_creep_curves,
)

Q_N = 50_000.0
PATCH = ContactPatch(5e-3, 5e-3, 8.0e10, 0.25)  # docs/physics.md §10 inputs (c11 = 4.12)
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_default_creepages_log_grid():
    s = default_creepages()
    assert s[0] == pytest.approx(1e-5, rel=1e-12)
    assert s[-1] == pytest.approx(1e-1, rel=1e-12)
    ratios = s[1:] / s[:-1]
    np.testing.assert_allclose(ratios, ratios[0], rtol=1e-12)  # equal steps in log s
    assert ratios[0] > 1.0


def test_table_rows_one_per_condition_and_creepage():
    s = [1e-4, 1e-3, 1e-2]
    rows = creep_curve_table(CONDITIONS, s, Q_N, PATCH, 30.0)
    assert [(r.condition, r.creepage) for r in rows] == [(c, x) for c in CONDITIONS for x in s]
    for r in rows:
        assert r.force_over_load == pytest.approx(r.force_n / Q_N, rel=1e-15)
        assert r.force_n >= 0.0  # force magnitude


def test_small_creepage_matches_linear_kalker_slope():
    # §2.3: F ≈ ((k_A + k_S)/2) f11 s with f11 = G a_e b_e c11 = 8.24e6 N; ratios 1, 1, 0.4, 0.2.
    rows = creep_curve_table(CONDITIONS, [1e-7], Q_N, PATCH, 30.0)
    expected = [1.0, 1.0, 0.4, 0.2]
    for r, ratio in zip(rows, expected, strict=True):
        assert r.force_n == pytest.approx(ratio * 8.24e6 * 1e-7, rel=1e-5)


def test_dry_above_low_everywhere():
    s = default_creepages()
    rows = creep_curve_table(["dry", "low"], s, Q_N, PATCH, 30.0)
    dry = [r.force_n for r in rows if r.condition == "dry"]
    low = [r.force_n for r in rows if r.condition == "low"]
    assert len(dry) == len(low) == len(s)
    assert all(d > lo for d, lo in zip(dry, low, strict=True))


def test_saturation_below_mu0():
    rows = creep_curve_table(CONDITIONS, default_creepages(), Q_N, PATCH, 30.0)
    mu0 = {"dry": 0.55, "wet": 0.30, "low": 0.06, "very_low": 0.03}  # docs/physics.md §2.2 Table 2
    assert all(r.force_over_load <= mu0[r.condition] for r in rows)


def test_polach2005_family_and_unknown_condition():
    rows = creep_curve_table(["dry", "wet"], [1e-7], Q_N, PATCH, 30.0, family="polach2005")
    # Slope ratios 0.7 and 0.2 (§2.3).
    assert rows[0].force_n == pytest.approx(0.7 * 8.24e6 * 1e-7, rel=1e-5)
    assert rows[1].force_n == pytest.approx(0.2 * 8.24e6 * 1e-7, rel=1e-5)
    with pytest.raises(ValueError):
        creep_curve_table(["low"], [1e-3], Q_N, PATCH, 30.0, family="polach2005")
    with pytest.raises(ValueError):
        creep_curve_table(["slippery"], [1e-3], Q_N, PATCH, 30.0)
    with pytest.raises(ValueError):
        creep_curve_table(["dry"], [1e-3], Q_N, PATCH, 30.0, family="nope")
    with pytest.raises(ValueError):
        creep_curve_table(["dry"], [1e-3], 0.0, PATCH, 30.0)


def test_write_csv_and_png(tmp_path):
    s = default_creepages()
    rows = creep_curve_table(CONDITIONS, s, Q_N, PATCH, 30.0)
    out = tmp_path / "curves"
    csv_path, png_path = write_creep_curves(out, rows, load_n=Q_N, patch=PATCH, speed_mps=30.0,
                                            family="paper")
    assert csv_path == out / "creep_curves.csv"
    assert png_path == out / "creep_curves.png"

    with csv_path.open(newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader)
        body = list(reader)
    assert header == ["condition", "creepage", "force_n", "force_over_load"]
    assert len(body) == len(CONDITIONS) * len(s)
    for (cond, creep, force, ratio), row in zip(body, rows, strict=True):
        assert cond == row.condition
        assert float(creep) == pytest.approx(row.creepage, rel=1e-9)
        assert float(force) == pytest.approx(row.force_n, rel=1e-9)
        assert float(ratio) == pytest.approx(float(force) / Q_N, rel=1e-8)

    data = png_path.read_bytes()
    assert data[:8] == PNG_MAGIC
    assert len(data) > 10_000  # a real plot, not an empty canvas


def test_write_without_title_details(tmp_path):
    rows = creep_curve_table(["wet"], [1e-4, 1e-3], Q_N, PATCH, 30.0)
    csv_path, png_path = write_creep_curves(tmp_path, rows)
    assert png_path.read_bytes()[:8] == PNG_MAGIC
    lines = csv_path.read_text().splitlines()
    assert lines[0] == "condition,creepage,force_n,force_over_load"
    assert len(lines) == 3
    assert math.isclose(float(lines[1].split(",")[1]), 1e-4)

"""Tabulated alignment irregularity (track.TabulatedIrregularity) against the exact sum (§5.3):
within its documented bound everywhere, exact outside its grid."""

from __future__ import annotations

import numpy as np
import pytest

from rail_adhesion.physics.track import AlignmentIrregularity


@pytest.mark.parametrize("level", ["low", "high"])
def test_interpolation_error_within_the_stated_bound(level):
    exact = AlignmentIrregularity(level, seed=5)
    table = exact.tabulated(0.0, 3000.0)
    bound_y, bound_dy = table.error_bound()
    assert bound_y < 1e-9 * np.sqrt(exact.variance_m2)  # the documented size of the bound
    x = np.random.default_rng(1).uniform(0.0, 3000.0, 20000)
    x = np.concatenate([x, np.arange(0.0, 3000.0, table.step_m)])  # nodes too
    y, dy = exact(x)
    yt, dyt = table(x)
    assert np.max(np.abs(yt - y)) <= bound_y + 1e-15
    assert np.max(np.abs(dyt - dy)) <= bound_dy + 1e-15


def test_outside_the_grid_the_exact_sum_is_used():
    exact = AlignmentIrregularity("low", seed=2)
    table = exact.tabulated(10.0, 20.0)
    x = np.array([-3.0, 9.99, 20.06, 500.0])
    assert np.array_equal(np.array(table(x)), np.array(exact(x)))
    assert table(15.0)[0] == pytest.approx(exact(15.0)[0], abs=table.error_bound()[0] + 1e-15)


def test_bound_is_not_trivially_loose():
    """A grid 10x coarser breaks the fine grid's bound (the bound scales as h^6)."""
    exact = AlignmentIrregularity("high", seed=3)
    fine = exact.tabulated(0.0, 400.0)
    coarse = exact.tabulated(0.0, 400.0, step_m=0.5)
    x = np.random.default_rng(0).uniform(0.0, 400.0, 5000)
    err = np.max(np.abs(coarse(x)[0] - exact(x)[0]))
    assert err > fine.error_bound()[0] * 100
    assert err <= coarse.error_bound()[0]


def test_values_do_not_depend_on_the_order_points_are_asked_for():
    """The nodes are computed a group at a time when first needed: a table asked from the far
    end back, one asked along the track and one asked everywhere at once give the same bits."""
    exact = AlignmentIrregularity("high", seed=7)
    x = np.random.default_rng(3).uniform(-2.0, 6002.0, 30000)
    pieces = [np.sort(x[(x >= lo) & (x < lo + 500.0)]) for lo in np.arange(-2.0, 6002.0, 500.0)]
    at_once = exact.tabulated(0.0, 6000.0)(x)
    forward, backward = exact.tabulated(0.0, 6000.0), exact.tabulated(0.0, 6000.0)
    along = [forward(p) for p in pieces]
    back = [backward(p) for p in pieces[::-1]][::-1]
    for p, a, b in zip(pieces, along, back, strict=True):
        k = np.searchsorted(np.sort(x), p)
        order = np.argsort(x, kind="stable")
        want_y, want_dy = at_once[0][order][k], at_once[1][order][k]
        assert np.array_equal(a[0], want_y) and np.array_equal(a[1], want_dy)
        assert np.array_equal(b[0], want_y) and np.array_equal(b[1], want_dy)

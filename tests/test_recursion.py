"""rail_adhesion.estimation.recursion: the compiled recursion against the loop written out in
numpy."""

from __future__ import annotations

import numpy as np
import pytest

from rail_adhesion.estimation.recursion import linear_recursion


def test_recursion_equals_the_written_out_loop():
    rng = np.random.default_rng(4)
    m, n = 7, 300
    a = 0.3 * rng.normal(size=(2, m, m))
    b = rng.normal(size=(n, m))
    x0 = rng.normal(size=m)
    select = rng.integers(0, 2, size=n)
    x = x0.copy()
    expected = np.empty((n, m))
    for k in range(n):
        x = a[select[k]] @ x + b[k]
        expected[k] = x
    np.testing.assert_allclose(linear_recursion(a, b, x0, select), expected, rtol=1e-12,
                               atol=1e-12)
    single = linear_recursion(a[0], b, x0)
    x = x0.copy()
    for k in range(n):
        x = a[0] @ x + b[k]
    np.testing.assert_allclose(single[-1], x, rtol=1e-12, atol=1e-12)
    assert linear_recursion(a[0], b[:0], x0).shape == (0, m)


def test_recursion_refuses_mismatched_shapes():
    with pytest.raises(ValueError, match="shapes do not match"):
        linear_recursion(np.eye(3), np.zeros((5, 2)), np.zeros(3))
    with pytest.raises(ValueError, match="shapes do not match"):
        linear_recursion(np.stack([np.eye(2)] * 2), np.zeros((4, 2)), np.zeros(2),
                         np.array([0, 1, 2, 0]))


def _written_out(a, b, x0):
    """Every term of A x, zeros included (0·∞ = NaN), then b."""
    x, out = x0.copy(), []
    for bk in b:
        x = (a * x[None, :]).sum(axis=1) + bk
        out.append(x)
    return np.array(out)


def test_block_diagonal_recursion_skips_zeros_and_keeps_the_dense_nan():
    """A block-diagonal A (two uncoupled 3-state blocks, like the bank's hypotheses): the same
    numbers as every term written out; with a non-finite x_0 every term enters, so it spreads
    into the uncoupled block as in the dense product (0·∞ = NaN)."""
    rng = np.random.default_rng(6)
    a = np.zeros((6, 6))
    a[:3, :3], a[3:, 3:] = 0.3 * rng.normal(size=(3, 3)), 0.3 * rng.normal(size=(3, 3))
    b, x0 = rng.normal(size=(40, 6)), rng.normal(size=6)
    np.testing.assert_allclose(linear_recursion(a, b, x0), _written_out(a, b, x0), rtol=1e-12,
                               atol=1e-12)
    x0[4] = np.inf
    with np.errstate(invalid="ignore"):
        want = _written_out(a, b, x0)
    got = linear_recursion(a, b, x0)
    assert not np.isfinite(want[0, 0])
    np.testing.assert_array_equal(np.isfinite(got), np.isfinite(want))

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

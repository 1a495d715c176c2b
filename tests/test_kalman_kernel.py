"""The compiled filter's shortcuts against the plain definitions they stand for.

The kernel skips Φ̃'s and c̃'s zero entries (their pattern found when the matrices are built)
and certifies P̃ positive with a Cholesky factor before it asks for eigenvalues
(rail_adhesion/estimation/kalman_kernel.py). Here each is held to what it replaces, written
out in numpy: the dense product with every term (0·∞ = NaN included), and the guard's
eigenvalue rule (clip below 1e-15·max(λ_max, 1)).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from rail_adhesion.estimation.discrete import nonzero_pattern

kk = pytest.importorskip("rail_adhesion.estimation.kalman_kernel")

N = 6


def _sparse_phi(rng):
    """A 6-state Φ̃ with two uncoupled groups and random-walk rows, like the model's."""
    phi = np.eye(N)
    phi[0, 1], phi[1, 0], phi[0, 4], phi[1, 4] = 0.2, -0.1, 0.01, 0.03
    phi[2, 3], phi[3, 2], phi[3, 5] = 0.19, -0.2, 0.02
    return phi + np.diag(rng.uniform(-0.05, 0.0, N))


def _filter(p_reset, check_interval=1):
    gate = kk.Gate(p_reset, np.array([1e30, 1e30]), 4, 5, True, 37.33, 10, 10**6, 10.0,
                   check_interval, False, N)
    c = np.zeros((1, N))
    c[0, 0] = 1.0
    blocks = kk.Blocks(c, np.array([1.0]), np.zeros((1, N)), np.zeros(1), nonzero_pattern(c))
    return kk.FastFilter(N, gate, blocks)


def _no_readings():
    return kk.Readings(np.zeros(0, dtype=np.int64), np.zeros(0), -1, 0.0, np.zeros(0),
                       np.zeros(0), np.zeros(0, dtype=np.bool_))


def _predicted(phi, qd, x, p):
    f = _filter(np.eye(N))
    f.install(x, p)
    step = kk.Predict(phi, np.zeros((N, 1)), qd, np.zeros(1), 1, nonzero_pattern(phi))
    f.stamp(step, _no_readings())
    return f.x, f.p


def _dense(phi, qd, x, p):
    """Every term of Φ̃P̃Φ̃ᵀ, zeros included, then Q̃_d and the symmetrisation."""
    t = (phi[:, :, None] * p[None, :, :]).sum(axis=1)
    u = (t[:, None, :] * phi[None, :, :]).sum(axis=2) + qd
    return (phi * x[None, :]).sum(axis=1), 0.5 * (u + u.T)


def test_nonzero_pattern_lists_each_rows_columns():
    a = np.array([[0.0, 2.0, 0.0], [1.0, 0.0, -3.0], [0.0, 0.0, 0.0]])
    np.testing.assert_array_equal(nonzero_pattern(a), [[1, 1, 0, 0], [2, 0, 2, 0],
                                                       [0, 0, 0, 0]])


def test_predict_equals_the_dense_product():
    rng = np.random.default_rng(3)
    phi = _sparse_phi(rng)
    a = rng.standard_normal((N, N))
    p, qd, x = a @ a.T + np.eye(N), 1e-3 * np.eye(N), rng.standard_normal(N)
    got_x, got_p = _predicted(phi, qd, x, p)
    want_x, want_p = _dense(phi, qd, x, p)
    scale = np.abs(want_p).max()
    assert np.abs(got_p - want_p).max() <= 1e-14 * scale
    assert np.abs(got_x - want_x).max() <= 1e-14 * np.abs(want_x).max()
    assert np.array_equal(got_p, got_p.T)


@pytest.mark.parametrize("bad", [math.inf, math.nan])
def test_a_non_finite_covariance_spreads_as_in_the_dense_product(bad):
    """With a non-finite entry every term enters: 0·∞ makes NaN where the dense product does,
    also across the two uncoupled groups."""
    rng = np.random.default_rng(4)
    phi = _sparse_phi(rng)
    p = np.eye(N)
    p[2, 2] = bad
    x = np.zeros(N)
    x[3] = bad
    got_x, got_p = _predicted(phi, np.zeros((N, N)), x, p)
    with np.errstate(invalid="ignore"):
        want_x, want_p = _dense(phi, np.zeros((N, N)), x, p)
    assert not np.isfinite(want_p[0, 0])  # the zero coupling still carries the NaN
    np.testing.assert_array_equal(np.isfinite(got_p), np.isfinite(want_p))
    np.testing.assert_array_equal(np.isfinite(got_x), np.isfinite(want_x))


def _eigen_rule(p):
    """The guard's rule on a symmetric P: eigenvalues below 1e-15·max(λ_max, 1) raised to
    1e-12·max(λ_max, 1); (repaired?, P after)."""
    w, v = np.linalg.eigh(p)
    floor = 1e-12 * max(w[-1], 1.0)
    if w[0] < floor * 1e-3:
        return True, (v * np.maximum(w, floor)) @ v.T
    return False, p


@pytest.mark.parametrize("least", [1.0, 1e-6, 1e-9, 1e-17, 0.0, -1e-3])
def test_guard_repairs_exactly_when_the_eigenvalue_rule_does(least):
    rng = np.random.default_rng(5)
    v, _ = np.linalg.qr(rng.standard_normal((N, N)))
    w = np.array([least, 0.5, 1.0, 2.0, 10.0, 100.0])
    p = (v * w) @ v.T
    p = 0.5 * (p + p.T)
    f = _filter(np.eye(N))
    f.install(np.zeros(N), p)
    kk._guard_covariance(f.state(), f.gate)
    repaired, want = _eigen_rule(p)
    assert f.count("repairs") == int(repaired)
    assert f.count("resets") == 0
    assert np.abs(f.p - want).max() <= 1e-12 * 100.0
    if not repaired:
        np.testing.assert_array_equal(f.p, p)

"""Stamp rounding: the array form gives the per-value rule's integers exactly."""

from __future__ import annotations

import numpy as np

from rail_adhesion.io.stamps import seconds_to_ns, seconds_to_ns_array


def test_array_stamps_equal_the_scalar_rule():
    rng = np.random.default_rng(3)
    t = np.concatenate([
        np.arange(200_000) / 500.0,                      # a 500 Hz run's sample times
        np.arange(50_000) / 1000.0 + 12345.678,          # 1 kHz, far from zero
        rng.uniform(0.0, 1e6, 20_000),                   # anything
        np.array([0.0, 0.5e-9, 1.5e-9, 2.5e-9, -0.5e-9, -1.5e-9, 1e-9 * (2**52 + 0.5)]),
    ])
    expected = [seconds_to_ns(v) for v in t.tolist()]
    got = seconds_to_ns_array(t)
    assert got.dtype == np.int64
    assert got.tolist() == expected

"""Compiled per-sample pieces of the auto-zero and of the response bank.

:func:`in_zone` and :func:`auto_zero` are the straight-track auto-zero of one reading
(:class:`rail_adhesion.estimation.calibration.OffsetCalibrator`), :func:`bank_step` one sample of
the response bank (:class:`rail_adhesion.estimation.response_bank.ResponseBank`); called once per
reading and per stamp, where numpy's per-call overhead would dominate.
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["auto_zero", "bank_step", "in_zone"]


@numba.njit(cache=True, nogil=True)
def in_zone(lo, hi, hint, x):
    """Whether chainage x lies in a calibration zone [lo_j, hi_j]; ``hint`` (int64[1]) is the
    zone found last, tried first."""
    if lo.size == 0 or not math.isfinite(x):
        return False
    i = hint[0]
    if lo[i] <= x <= hi[i]:
        return True
    j = np.searchsorted(lo, x, side="right") - 1
    if j >= 0 and x <= hi[j]:
        hint[0] = j
        return True
    return False


@numba.njit(cache=True, nogil=True)
def auto_zero(i, z, t, v, zone, max_gap, decay_per_m, sums, weights, lengths, last_t,
              offsets):
    """The reading z of zeroed sensor ``i`` at time t, speed v, minus its offset so far; then,
    in a zone and within ``max_gap`` of the sensor's last reading (``last_t``, NaN = none),
    the running distance-weighted mean takes it in (weight |v|Δt, forgetting
    exp(−w/memory) when ``decay_per_m`` > 0)."""
    corrected = z - offsets[i]
    last = last_t[i]
    last_t[i] = t
    if not zone or math.isnan(last):
        return corrected
    dt = t - last
    if not 0.0 < dt <= max_gap:
        return corrected
    w = abs(v) * dt
    if decay_per_m != 0.0:
        f = math.exp(-w * decay_per_m)
        sums[i] *= f
        weights[i] *= f
    sums[i] += w * z
    weights[i] += w
    lengths[i] += w
    offsets[i] = sums[i] / weights[i]
    return corrected


@numba.njit(cache=True, nogil=True)
def bank_step(fused, x, u, z, n_hyp, m, log_det, ll_out, q_out):
    """One sample of the response bank
    (:class:`rail_adhesion.estimation.response_bank.ResponseBank`):
    [x; W ν] = fused · [x; u; z] (u = a_nc, Vκ, d(Vκ)/dt, cos θ_c Vκ), x updated in place;
    per hypothesis the NIS q = |W ν|² → ``q_out`` and the log-likelihood −½(q + log det S) →
    ``ll_out``."""
    n_x = x.size
    n_u = u.size
    cols = fused.shape[1]
    v = np.empty(cols)
    for i in range(n_x):
        v[i] = x[i]
    for i in range(n_u):
        v[n_x + i] = u[i]
    for i in range(cols - n_x - n_u):
        v[n_x + n_u + i] = z[i]
    for i in range(n_x):
        acc = 0.0
        for j in range(cols):
            acc += fused[i, j] * v[j]
        x[i] = acc
    for h in range(n_hyp):
        q = 0.0
        for k in range(m):
            row = n_x + h * m + k
            acc = 0.0
            for j in range(cols):
                acc += fused[row, j] * v[j]
            q += acc * acc
        q_out[h] = q
        ll_out[h] = -0.5 * (q + log_det[h])

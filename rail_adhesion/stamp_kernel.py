"""Compiled pieces of one estimator time stamp, and the clean stamp as one call (§7.5b).

A clean stamp — the wheelset-IMU, suspended-mass-IMU and deflection messages of one time stamp
with every enabled reading block, all passed by the fault guard — goes through
:func:`clean_stamp`: the track inputs now and at the predict's mid-chainage, the straight-track
auto-zero of the readings (:mod:`rail_adhesion.calibration`), z − D u, the pseudo-reading, and
the filter's stamp (:func:`rail_adhesion.kalman_kernel.stamp_step`). The Python classes call
the same functions one at a time (:func:`track_at` from the estimator's track table,
:func:`in_zone` and :func:`auto_zero` from the calibrator), so both routes are one arithmetic.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from rail_adhesion.kalman_kernel import stamp_step

__all__ = ["auto_zero", "clean_stamp", "in_zone", "track_at"]


@numba.njit(cache=True, nogil=True)
def track_at(bp, k0, dk, t0, dt, x):
    """(κ [1/m], θ_c [rad], dκ/dx [1/m²]) of a piecewise-linear track at chainage x: clipped to
    the route, section by breakpoint ``bp``, value = start + slope × distance (dκ/dx = 0 off
    the route); the arithmetic of :class:`rail_adhesion.track.Track`."""
    length = bp[-1]
    xc = 0.0 if x < 0.0 else (length if x > length else x)
    i = np.searchsorted(bp[1:-1], xc, side="right")
    d = xc - bp[i]
    grad = dk[i] if 0.0 <= x <= length else 0.0
    return k0[i] + dk[i] * d, t0[i] + dt[i] * d, grad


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
def _inputs(track, bp, k0, dk, t0, dt, g, x, v, out):
    """out = (a_nc, Vκ, d(Vκ)/dt, κ, θ_c) at chainage x, speed v (no acceleration): a_nc =
    V²κ − g θ_c, d(Vκ)/dt = V² dκ/dx (TrackInputs.from_track); zeros without a track."""
    if not track:
        out[:] = 0.0
        return
    kappa, cant, grad = track_at(bp, k0, dk, t0, dt, x)
    out[0] = v * v * kappa - g * cant
    out[1] = v * kappa
    out[2] = v * v * grad + 0.0 * kappa
    out[3] = kappa
    out[4] = cant


@numba.njit(cache=True, nogil=True)
def clean_stamp(x, p, phi, gamma, qd, n_predict, track, bp, k0, dk, t0, dt, g, t_s, chainage,
                speed, chainage_mid, speed_mid, z, zeroed, lo, hi, hint, max_gap, decay_per_m,
                sums, weights, lengths, last_t, offsets, d_kind, d_rows, rows, pseudo_row,
                pseudo_ar, conicity, c, r, p_init, fy, mz, gate_on, threshold,
                max_consecutive, window, ratio, var_limit, check_interval, consecutive,
                released, counters, window_nis, now, mid, corrected, z_eff, nu_out, nis_out,
                applied_out, xp, tmp, ph, x_new):
    """One clean stamp, in the order of ``CreepForceEstimator.process_stamp``.

    Track inputs ``now`` at (chainage, speed) and ``mid`` at the predict's mid-point; each
    reading ``z[j]`` auto-zeroed when ``zeroed[j]`` ≥ 0 (its calibrator index) → ``corrected``,
    then z − D u → ``z_eff`` (``d_kind[j]``: 0 none, 1 the gyro's −cos θ_c Vκ, 2 the constant
    row ``d_rows[j]``); the pseudo-reading a r0 κ/λ (``pseudo_ar`` = a r0) when ``pseudo_row``
    ≥ 0 (its D is zero); then the filter's stamp (``n_predict`` steps on the mid inputs, the
    pseudo-measurement, the readings of blocks ``rows``)."""
    _inputs(track, bp, k0, dk, t0, dt, g, chainage, speed, now)
    if n_predict > 0:
        _inputs(track, bp, k0, dk, t0, dt, g, chainage_mid, speed_mid, mid)
    zone = in_zone(lo, hi, hint, chainage)
    for j in range(z.size):
        zj = z[j]
        if zeroed[j] >= 0:
            zj = auto_zero(zeroed[j], zj, t_s, speed, zone, max_gap, decay_per_m, sums,
                           weights, lengths, last_t, offsets)
        corrected[j] = zj
        if d_kind[j] == 1:
            zj = zj - (-math.cos(now[4])) * now[1]
        elif d_kind[j] == 2:
            zj = zj - (d_rows[j, 0] * now[0] + d_rows[j, 1] * now[1] + d_rows[j, 2] * now[2])
        z_eff[j] = zj
    z_pseudo = pseudo_ar * now[3] / conicity if pseudo_row >= 0 else 0.0
    stamp_step(x, p, phi, gamma, mid[:3], qd, n_predict, pseudo_row, z_pseudo, rows, z_eff,
               nu_out, nis_out, applied_out, c, r, p_init, fy, mz, gate_on, threshold,
               max_consecutive, window, ratio, var_limit, check_interval, consecutive,
               released, counters, window_nis, xp, tmp, ph, x_new)


@numba.njit(cache=True, nogil=True)
def bank_step(fused, x, u, z, n_hyp, m, log_det, ll_out, q_out):
    """One sample of the response bank (:class:`rail_adhesion.response_bank.ResponseBank`):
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

"""Compiled pieces of one estimator time stamp, and the clean stamp as one call (§7.5b).

A clean stamp — the wheelset-IMU, suspended-mass-IMU and deflection messages of one time stamp
with every enabled reading block, all passed by the fault guard — goes through
:func:`clean_stamp`: the track inputs now and at the predict's mid-chainage, the straight-track
auto-zero of the readings (:mod:`rail_adhesion.estimation.calibration`), z − D u, the
pseudo-reading, the
filter's stamp (:func:`rail_adhesion.estimation.kalman_kernel.stamp_step`), the response bank's
step and
the output's numbers. The Python classes call the same functions one at a time
(:func:`track_at` from the estimator's track table, :func:`in_zone` and :func:`auto_zero` from
the calibrator, :func:`bank_step` from the response bank), so both routes are one arithmetic;
what the output's numbers and z − D u restate of ``CreepForceEstimator._output`` and
``_minus_d_u`` is held to them bit for bit by tests/test_engine_batch.py.
"""

from __future__ import annotations

import math

import numba
import numpy as np

from rail_adhesion.estimation.kalman_kernel import stamp_step

__all__ = ["auto_zero", "bank_step", "clean_stamp", "in_zone", "track_at"]


@numba.njit(cache=True, nogil=True)
def track_at(bp, k0, dk, t0, dt, x):
    """(κ [1/m], θ_c [rad], dκ/dx [1/m²]) of a piecewise-linear track at chainage x: clipped to
    the route, section by breakpoint ``bp``, value = start + slope × distance (dκ/dx = 0 off
    the route); the arithmetic of :class:`rail_adhesion.physics.track.Track`."""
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


#: layout of :func:`clean_stamp`'s output vector: the public state (8), its variances (8),
#: the force covariance (2 × 2, row-major), creepages s_y and s_x,left, the force rates (2),
#: the last message's innovations (2), their NIS sum and applied count, the bank's
#: log-likelihoods and NIS per condition (4 each), the track inputs now (a_nc, Vκ, d(Vκ)/dt,
#: κ, θ_c), whether every published number is finite, the auto-zeroed readings (5)
OUT_STATE, OUT_VAR, OUT_FC, OUT_SY, OUT_SXL, OUT_RATE, OUT_NU, OUT_NIS, OUT_DOF = (
    0, 8, 16, 20, 21, 22, 24, 26, 27)
OUT_LL, OUT_Q, OUT_NOW, OUT_FINITE, OUT_CORRECTED, OUT_SIZE = 28, 32, 36, 41, 42, 47

#: layout of the constants: floats; ints (index names as in the estimator), the last four
#: from I_CONDITIONS on the bank's hypothesis of each condition
(C_GRAVITY, C_MAX_GAP, C_DECAY, C_PSEUDO_AR, C_CONICITY, C_THRESHOLD, C_RATIO, C_ROLL_FACTOR,
 C_HALF_SPACING, C_ROLLING_RADIUS, C_MIN_SPEED, N_FLOATS) = range(12)
(I_FY, I_MZ, I_GATE_ON, I_MAX_CONSECUTIVE, I_WINDOW, I_CHECK_INTERVAL, I_TRACK, I_RATE_F,
 I_RATE_M, I_Y, I_YD, I_PSI, I_PSID, I_N_PUBLIC, I_LAST, I_CONDITIONS) = range(16)


@numba.njit(cache=True, nogil=True)
def clean_stamp(x, p, consecutive, released, counters, window_nis, phi, gamma, qd, table,
                blocks, d_rows, c, r, p_init, var_limit, scales, fscale, floats, ints, lo, hi,
                hint, cal, fused, log_det, bank_x, z, t_s, chainage, speed, chainage_mid,
                speed_mid, n_predict, pseudo_row, bank_step_due, out, work, tmp, applied):
    """One clean stamp, in the order of ``CreepForceEstimator.process_stamp``, and its output.

    Track inputs now at (chainage, speed) and at the predict's mid-point (``table``: rows
    breakpoints, κ₀, dκ/dx, θ₀, dθ/dx); each reading ``z[j]`` auto-zeroed when
    ``blocks[0, j]`` ≥ 0 (its calibrator index; ``cal`` rows: sum, weight, length, last time,
    offset), then z − D u (``blocks[1, j]``: 0 none, 1 the gyro's −cos θ_c Vκ, 2 the constant
    row ``d_rows[j]``); the pseudo-reading a r0 κ/λ when ``pseudo_row`` ≥ 0 (its D is zero);
    the filter's stamp (``n_predict`` steps on the mid inputs, the pseudo-measurement, the
    readings of blocks ``blocks[2]``); when ``bank_step_due``, one response-bank step on the
    auto-zeroed readings (``bank_step``). The published numbers go to ``out`` (OUT_*)."""
    n = x.size
    m = z.size
    now = work[0:5]
    mid = work[5:10]
    z_eff = work[10:10 + m]
    nu_out = work[10 + m:10 + 2 * m]
    nis_out = work[10 + 2 * m:10 + 3 * m]
    xp = work[10 + 3 * m:10 + 3 * m + n]
    ph = work[10 + 3 * m + n:10 + 3 * m + 2 * n]
    x_new = work[10 + 3 * m + 2 * n:10 + 3 * m + 3 * n]
    corrected = out[OUT_CORRECTED:OUT_CORRECTED + m]
    track = ints[I_TRACK] != 0
    bp, k0, dk, t0, dt = table[0], table[1, :-1], table[2, :-1], table[3, :-1], table[4, :-1]
    g = floats[C_GRAVITY]
    _inputs(track, bp, k0, dk, t0, dt, g, chainage, speed, now)
    if n_predict > 0:
        _inputs(track, bp, k0, dk, t0, dt, g, chainage_mid, speed_mid, mid)
    zone = in_zone(lo, hi, hint, chainage)
    for j in range(m):
        zj = z[j]
        if blocks[0, j] >= 0:
            zj = auto_zero(blocks[0, j], zj, t_s, speed, zone, floats[C_MAX_GAP],
                           floats[C_DECAY], cal[0], cal[1], cal[2], cal[3], cal[4])
        corrected[j] = zj
        if blocks[1, j] == 1:
            zj = zj - (-math.cos(now[4])) * now[1]
        elif blocks[1, j] == 2:
            zj = zj - (d_rows[j, 0] * now[0] + d_rows[j, 1] * now[1] + d_rows[j, 2] * now[2])
        z_eff[j] = zj
    z_pseudo = floats[C_PSEUDO_AR] * now[3] / floats[C_CONICITY] if pseudo_row >= 0 else 0.0
    fy, mz = ints[I_FY], ints[I_MZ]
    stamp_step(x, p, phi, gamma, mid[:3], qd, n_predict, pseudo_row, z_pseudo, blocks[2],
               z_eff, nu_out, nis_out, applied, c, r, p_init, fy, mz, ints[I_GATE_ON] != 0,
               floats[C_THRESHOLD], ints[I_MAX_CONSECUTIVE], ints[I_WINDOW], floats[C_RATIO],
               var_limit, ints[I_CHECK_INTERVAL], consecutive, released, counters, window_nis,
               xp, tmp, ph, x_new)
    # the output (CreepForceEstimator._output): the state in physical units, …
    n_public = ints[I_N_PUBLIC]
    finite = math.isfinite(chainage)
    for i in range(n_public):
        out[OUT_STATE + i] = x[i] * scales[i]
        out[OUT_VAR + i] = p[i, i] * (scales[i] * scales[i])
        finite = finite and math.isfinite(out[OUT_STATE + i]) and math.isfinite(out[OUT_VAR + i])
    for i in range(2):
        for j in range(2):
            v = p[fy + i, fy + j] * fscale[i, j]
            out[OUT_FC + 2 * i + j] = v
            finite = finite and math.isfinite(v)
    for k, ri in enumerate((ints[I_RATE_F], ints[I_RATE_M])):
        out[OUT_RATE + k] = x[ri] * scales[ri] if ri >= 0 else 0.0
    # … the creepages (undefined below the minimum speed), …
    if speed >= floats[C_MIN_SPEED]:
        yd = x[ints[I_YD]] * scales[ints[I_YD]]
        psi = x[ints[I_PSI]] * scales[ints[I_PSI]]
        y = x[ints[I_Y]] * scales[ints[I_Y]]
        psid = x[ints[I_PSID]] * scales[ints[I_PSID]]
        a = floats[C_HALF_SPACING]
        out[OUT_SY] = (yd * floats[C_ROLL_FACTOR]) / speed - psi
        out[OUT_SXL] = (a * now[3] - floats[C_CONICITY] * y / floats[C_ROLLING_RADIUS]
                        - a * psid / speed)
    else:
        out[OUT_SY] = math.nan
        out[OUT_SXL] = math.nan
    # … the last message's innovations and NIS, …
    last = ints[I_LAST]
    nis = 0.0
    dof = 0
    for k in range(last):
        j = m - last + k
        out[OUT_NU + k] = nu_out[j]
        nis += nis_out[j]
        dof += 1 if applied[j] else 0
    out[OUT_NIS] = nis
    out[OUT_DOF] = dof
    for k in range(5):
        out[OUT_NOW + k] = now[k]
    out[OUT_FINITE] = 1.0 if finite else 0.0
    # … and the response bank's step
    out[OUT_LL:OUT_Q + 4] = math.nan
    if bank_step_due:
        n_hyp = log_det.size
        ll = np.empty(n_hyp)
        q = np.empty(n_hyp)
        u = np.array([now[0], now[1], now[2], math.cos(now[4]) * now[1]])
        bank_step(fused, bank_x, u, corrected, n_hyp, m, log_det, ll, q)
        for k in range(4):
            h = ints[I_CONDITIONS + k]
            out[OUT_LL + k] = ll[h]
            out[OUT_Q + k] = q[h]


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

"""Compiled sampled-data Kalman filter: one time stamp, and a whole recorded run (§7.5b).

The estimator's lean path (``mode: sampled_data``, numpy backend) runs every time stamp as one
call of :func:`stamp_step` — the predict to the stamp, the 50 Hz pseudo-measurement when due,
the stamp's scalar updates behind the gate — and the offline engine's batch path
(:func:`sampled_data_run`) runs the same function once per sample on inputs formed for the whole
run with numpy beforehand. The book-keeping of the gate and of divergence lives here too, in
arrays the estimator owns: consecutive refusals and release per block, the counters
(:data:`N_UPDATES` …), the divergence window's clipped-NIS sum. So the message path and the
batch path are one code, with the same numbers bit for bit and the same counters
(tests/test_engine_batch.py). The estimator's other paths (filterpy backend, steady_state)
restate the same rules in Python (``CreepForceEstimator._accepted`` and its neighbours).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = ["N_COUNTERS", "gated_update", "predict", "sampled_data_run", "scalar_update",
           "stamp_step"]

#: indexes into the int64 counters vector: applied updates, refused updates, divergence
#: resets, PSD repairs, updates in the current divergence window, a reset not yet reported
N_UPDATES, REJECTED, RESETS, REPAIRS, WINDOW_N, RESET_PENDING = range(6)
N_COUNTERS = 6


@numba.njit(cache=True, nogil=True)
def _diverge(x, p, p_init, fy, consecutive, released, counters, window_nis):
    """``_diverged``: force (and rate) states to 0, non-finite states to 0, P to P0."""
    for i in range(x.size):
        if not math.isfinite(x[i]) or i >= fy:
            x[i] = 0.0
    p[:, :] = p_init
    consecutive[:] = 0
    released[:] = False
    window_nis[0] = 0.0
    counters[WINDOW_N] = 0
    counters[RESETS] += 1
    counters[RESET_PENDING] = 1


@numba.njit(cache=True, nogil=True)
def _check_divergence(x, p, p_init, fy, mz, gate_on, window, ratio, var_limit, consecutive,
                      released, counters, window_nis):
    """``_check_divergence``: mean clipped NIS over the window, force variance blow-up."""
    if not gate_on or counters[WINDOW_N] < window:
        return
    mean = window_nis[0] / counters[WINDOW_N]
    window_nis[0] = 0.0
    counters[WINDOW_N] = 0
    if mean > ratio or p[fy, fy] > var_limit[0] or p[mz, mz] > var_limit[1]:
        _diverge(x, p, p_init, fy, consecutive, released, counters, window_nis)


@numba.njit(cache=True, nogil=True)
def _guard_covariance(x, p, p_init, fy, consecutive, released, counters, window_nis):
    """``_guard_covariance`` at a check: symmetrise, non-finite → reset, clip eigenvalues."""
    n = p.shape[0]
    q = 0.5 * (p + p.T)
    finite = True
    for i in range(n):
        for j in range(n):
            if not math.isfinite(q[i, j]):
                finite = False
    if not finite:
        _diverge(x, p, p_init, fy, consecutive, released, counters, window_nis)
        return
    w, v = np.linalg.eigh(q)
    floor = 1e-12 * max(w[-1], 1.0)
    if w[0] < floor * 1e-3:
        counters[REPAIRS] += 1
        q = (v * np.maximum(w, floor)) @ v.T
    p[:, :] = q


@numba.njit(cache=True, nogil=True)
def scalar_update(x, p, h, r, z, gated, threshold, ph, x_new):
    """The numbers of one scalar block (``_apply_lean``): with ph = P̃c̃ᵀ, s = c̃ph + R_d,
    ν = z − c̃x̃, NIS = ν²/s, the update x̃ += (ph/s)ν, P̃ −= g gᵀ with g = ph/√s (the Joseph form
    for the optimal gain, exactly symmetric), unless s ≤ 0, the NIS is not finite, the gate
    (``gated``) refuses it (NIS > ``threshold``) or the new state would not be finite. Returns
    (applied, ν, NIS); ``ph`` and ``x_new`` are work arrays. The estimator's message path and
    :func:`sampled_data_run` both use it, so their numbers are the same."""
    n = x.size
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc += p[i, j] * h[j]
        ph[i] = acc
    hx = 0.0
    hph = 0.0
    for i in range(n):
        hph += h[i] * ph[i]
        hx += h[i] * x[i]
    s = hph + r
    nu = z - hx
    if not s > 0.0:
        return False, nu, 0.0
    nis = nu * nu / s
    if not math.isfinite(nis) or (gated and nis > threshold):
        return False, nu, nis
    for i in range(n):
        x_new[i] = x[i] + (ph[i] / s) * nu
        if not math.isfinite(x_new[i]):
            return False, nu, nis
    inv = 1.0 / math.sqrt(s)
    for i in range(n):
        x[i] = x_new[i]
        ph[i] = ph[i] * inv
    for i in range(n):
        for j in range(n):
            p[i, j] = p[i, j] - ph[i] * ph[j]
    return True, nu, nis


@numba.njit(cache=True, nogil=True)
def predict(x, p, phi, gamma, u, qd, xp, tmp):
    """x̃ ← Φ̃x̃ + Γ̃u, P̃ ← Φ̃P̃Φ̃ᵀ + Q̃_d, then P̃ symmetrised (``predict``); ``xp``, ``tmp`` are
    work arrays. Shared by the message path and :func:`sampled_data_run`."""
    dim = x.size
    for i in range(dim):
        gu = 0.0
        for j in range(gamma.shape[1]):
            gu += gamma[i, j] * u[j]
        acc = 0.0
        for j in range(dim):
            acc += phi[i, j] * x[j]
        xp[i] = acc + gu
    for i in range(dim):
        x[i] = xp[i]
        for j in range(dim):
            acc = 0.0
            for q in range(dim):
                acc += phi[i, q] * p[q, j]
            tmp[i, j] = acc
    for i in range(dim):
        for j in range(dim):
            acc = 0.0
            for q in range(dim):
                acc += tmp[i, q] * phi[j, q]
            p[i, j] = acc + qd[i, j]
    for i in range(dim):
        for j in range(i + 1, dim):
            avg = 0.5 * (p[i, j] + p[j, i])
            p[i, j] = avg
            p[j, i] = avg


@numba.njit(cache=True, nogil=True)
def gated_update(x, p, h, r, z, b, p_init, fy, mz, gate_on, threshold, max_consecutive,
                 window, ratio, var_limit, check_interval, consecutive, released, counters,
                 window_nis, ph, x_new):
    """One scalar block ``b`` (C̃ row ``h``, R_d ``r``, reading z − D u) with the book-keeping
    of an applied update (reset of the block's refusals, PSD check every ``check_interval``
    updates, divergence window) or of a refused one (counted; after ``max_consecutive``
    refusals in a row the block's next update is not gated; the gate value enters the
    window). Returns (ν, NIS, applied); a refused update returns NIS 0 (and ν 0 if not
    finite)."""
    applied, nu, nis = scalar_update(x, p, h, r, z, gate_on and not released[b], threshold,
                                     ph, x_new)
    if applied:
        consecutive[b] = 0
        released[b] = False
        counters[N_UPDATES] += 1
        if counters[N_UPDATES] % check_interval == 0:
            _guard_covariance(x, p, p_init, fy, consecutive, released, counters, window_nis)
        window_nis[0] += min(nis, threshold)
        counters[WINDOW_N] += 1
        if gate_on and counters[WINDOW_N] >= window:
            _check_divergence(x, p, p_init, fy, mz, gate_on, window, ratio, var_limit,
                              consecutive, released, counters, window_nis)
        return nu, nis, True
    counters[REJECTED] += 1
    consecutive[b] += 1
    if gate_on and consecutive[b] >= max_consecutive:
        released[b] = True
    if gate_on:
        window_nis[0] += threshold
        counters[WINDOW_N] += 1
        _check_divergence(x, p, p_init, fy, mz, gate_on, window, ratio, var_limit, consecutive,
                          released, counters, window_nis)
    return (nu if math.isfinite(nu) else 0.0), 0.0, False


@numba.njit(cache=True, nogil=True)
def stamp_step(x, p, phi, gamma, u, qd, n_predict, pseudo_row, z_pseudo, rows, z, nu_out,
               nis_out, applied_out, c, r, p_init, fy, mz, gate_on, threshold,
               max_consecutive, window, ratio, var_limit, check_interval, consecutive,
               released, counters, window_nis, xp, tmp, ph, x_new):
    """One time stamp: ``n_predict`` predicts over equal steps (Φ̃, Γ̃, Q̃_d of one step, inputs
    ``u`` held), the pseudo-measurement (block ``pseudo_row``, reading ``z_pseudo``) when
    ``pseudo_row`` ≥ 0, then the readings ``z[j]`` of blocks ``rows[j]`` in order, each through
    :func:`gated_update`; ν, NIS and applied of each reading go to the ``*_out`` arrays. The
    C̃ rows and R_d of every block are ``c`` and ``r``; ``xp``, ``tmp``, ``ph``, ``x_new`` are
    work arrays."""
    for _ in range(n_predict):
        predict(x, p, phi, gamma, u, qd, xp, tmp)
    if pseudo_row >= 0:
        gated_update(x, p, c[pseudo_row], r[pseudo_row], z_pseudo, pseudo_row, p_init, fy, mz,
                     gate_on, threshold, max_consecutive, window, ratio, var_limit,
                     check_interval, consecutive, released, counters, window_nis, ph, x_new)
    for j in range(rows.size):
        b = rows[j]
        nu, q, ok = gated_update(x, p, c[b], r[b], z[j], b, p_init, fy, mz, gate_on, threshold,
                                 max_consecutive, window, ratio, var_limit, check_interval,
                                 consecutive, released, counters, window_nis, ph, x_new)
        nu_out[j] = nu
        nis_out[j] = q
        applied_out[j] = ok


@numba.njit(cache=True, nogil=True)
def sampled_data_run(x0, p0, p_init, phi, gamma, qd, u_mid, c, r, z_eff, pseudo_row, due,
                     z_pseudo, gate_on, threshold, max_consecutive, window, ratio,
                     var_limit, check_interval, fy, mz, consecutive, released, counters,
                     window_nis):
    """The filter over n samples from (x0, P0), scaled units: :func:`stamp_step` per sample.

    ``u_mid`` (n−1, 3): inputs of the predict to each sample; ``c``, ``r``: the blocks' C̃
    rows and R_d (the readings' blocks in message order, then the pseudo block at
    ``pseudo_row`` or −1 without one); ``z_eff`` (n, m): readings minus D u; ``due``/
    ``z_pseudo`` (n,): the pseudo-measurement's schedule and value, applied before the
    stamp's first reading. The book-keeping arrays (``consecutive``, ``released``,
    ``counters``, ``window_nis``) are the estimator's and are left as the run ends.

    Returns per sample, after its last message: x (n, dim), diag P (n, dim), P's force block
    (n, 2, 2), and per reading block ν, NIS, applied (n, m); the cumulative refused updates,
    PSD repairs and resets (n,) and whether the stamp's output reports a reset; then
    the final x, P.
    """
    n, m = z_eff.shape
    dim = x0.size
    x = x0.copy()
    p = p0.copy()
    xs = np.empty((n, dim))
    pdiag = np.empty((n, dim))
    pforce = np.empty((n, 2, 2))
    innov = np.zeros((n, m))
    nis = np.zeros((n, m))
    applied = np.zeros((n, m), dtype=np.bool_)
    rejected = np.empty(n, dtype=np.int64)
    repairs = np.empty(n, dtype=np.int64)
    resets = np.empty(n, dtype=np.int64)
    reset_flag = np.zeros(n, dtype=np.bool_)
    rows = np.arange(m)
    ph = np.empty(dim)
    x_new = np.empty(dim)
    xp = np.empty(dim)
    tmp = np.empty((dim, dim))
    for k in range(n):
        n_predict = min(k, 1)  # none to the first sample
        row = pseudo_row if due[k] else -1
        stamp_step(x, p, phi, gamma, u_mid[max(k - 1, 0)], qd, n_predict, row, z_pseudo[k],
                   rows, z_eff[k], innov[k], nis[k], applied[k], c, r, p_init, fy, mz, gate_on,
                   threshold, max_consecutive, window, ratio, var_limit, check_interval,
                   consecutive, released, counters, window_nis, xp, tmp, ph, x_new)
        reset_flag[k] = counters[RESET_PENDING] != 0  # reported on the stamp's output
        counters[RESET_PENDING] = 0
        for i in range(dim):
            xs[k, i] = x[i]
            pdiag[k, i] = p[i, i]
        pforce[k, 0, 0] = p[fy, fy]
        pforce[k, 0, 1] = p[fy, mz]
        pforce[k, 1, 0] = p[mz, fy]
        pforce[k, 1, 1] = p[mz, mz]
        rejected[k] = counters[REJECTED]
        repairs[k] = counters[REPAIRS]
        resets[k] = counters[RESETS]
    return (xs, pdiag, pforce, innov, nis, applied, rejected, repairs, resets, reset_flag, x,
            p)

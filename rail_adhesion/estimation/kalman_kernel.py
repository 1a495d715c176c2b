"""The fast filter: one compiled time stamp of the sampled-data Kalman filter (§7.5b).

:func:`filter_stamp` is the estimator's arithmetic for one time stamp — the predict to the stamp,
the pseudo-measurement when due, the stamp's scalar updates behind the gate, and the
book-keeping of the gate, of divergence and of the covariance guard. The estimator calls it once
per stamp (the ROS node's path, through ``pipeline.stages.EstimatorStage``) and the offline batch
runs the same step, inlined, once per sample in :func:`run_stamps`, so both give the same
numbers bit for bit. The
reference filter (:mod:`rail_adhesion.estimation.filter`) runs the textbook equations on
filterpy and books its updates through :func:`book_applied` / :func:`book_refused`, the one
statement of the health rules. ``mode: steady_state`` is the same step with the CARE gain per
block and the covariance held.

Arguments travel as a few named records: the filter's :class:`Gate` settings and measurement
:class:`Blocks`, the filter's :class:`State` (x̃, P̃, the :data:`TALLY` counters, the gate's
per-block book-keeping), one :class:`Predict`, the stamp's :class:`Readings` (a run's
:class:`RunInputs` and :class:`RunOutputs`) and :class:`Work` arrays. The helpers of a scalar
update and of the predict are inlined into their callers (``inline="always"``): a call between
compiled functions takes and releases a reference to each array of each record it passes, which
cost more than a 9-state scalar update's arithmetic.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np

__all__ = ["TALLY", "Blocks", "FastFilter", "FilterState", "Gate", "Predict", "Readings",
           "RunInputs", "RunOutputs", "State", "Work", "book_applied", "book_refused",
           "filter_stamp", "new_tally", "run_stamps"]

#: the health counters (one record): applied updates, refused updates, divergence resets, PSD
#: repairs, updates and clipped-NIS sum of the current divergence window, a reset not yet
#: reported on an output
TALLY = np.dtype([("n_updates", np.int64), ("rejected", np.int64), ("resets", np.int64),
                  ("repairs", np.int64), ("window_n", np.int64), ("window_nis", np.float64),
                  ("reset_pending", np.bool_)])


def new_tally() -> np.ndarray:
    """A zeroed :data:`TALLY` record (a one-element array, changed in place by the kernel)."""
    return np.zeros(1, dtype=TALLY)


class State(NamedTuple):
    """What the step changes in place: scaled x̃ (n,), P̃ (n, n), the :data:`TALLY` counters,
    and per block the refusals in a row and whether its next update is released from the
    gate."""

    x: np.ndarray
    p: np.ndarray
    tally: np.ndarray
    consecutive: np.ndarray
    released: np.ndarray


class Gate(NamedTuple):
    """The χ² gate, the divergence test and the covariance guard (``gating`` in
    estimator.yaml); ``p_reset`` is the covariance a divergence reset installs (P0, or the CARE
    P in steady_state, ``steady``)."""

    p_reset: np.ndarray  # (n, n) scaled
    var_limit: np.ndarray  # (2,) scaled force variances that count as a blow-up
    fy: int  # index of F_y; M_z follows, rate states after it
    mz: int
    gate_on: bool
    threshold: float  # NIS gate
    max_consecutive: int  # refusals in a row that release a block's next update
    window: int  # updates per divergence test
    ratio: float  # mean clipped NIS that counts as divergence
    check_interval: int  # applied updates between PSD checks
    steady: bool  # constant gain, covariance held (mode steady_state)
    kept: int  # first state a reset keeps (value and variance): δa, or n without it


class Blocks(NamedTuple):
    """Every enabled measurement block by row: C̃ rows (nb, n), R_d (nb,), for steady_state
    the constant gains (nb, n) and innovation variances (nb,), and the C̃ rows' non-zero
    pattern (:func:`rail_adhesion.estimation.discrete.nonzero_pattern`)."""

    c: np.ndarray
    r: np.ndarray
    gain: np.ndarray
    s: np.ndarray
    nz: np.ndarray


class Predict(NamedTuple):
    """``steps`` equal predicts with Φ̃, Γ̃, Q̃_d of one step and the inputs ``u`` held; ``nz``
    Φ̃'s non-zero pattern (:func:`rail_adhesion.estimation.discrete.nonzero_pattern`)."""

    phi: np.ndarray
    gamma: np.ndarray
    qd: np.ndarray
    u: np.ndarray
    steps: int
    nz: np.ndarray


class Readings(NamedTuple):
    """One stamp's readings z − D u (``z``) of block rows ``rows``, applied after the
    pseudo-measurement (row ``pseudo_row`` ≥ 0, reading ``z_pseudo``); ν, NIS and whether each
    was applied come back in ``nu``, ``nis``, ``applied``."""

    rows: np.ndarray
    z: np.ndarray
    pseudo_row: int
    z_pseudo: float
    nu: np.ndarray
    nis: np.ndarray
    applied: np.ndarray


class Work(NamedTuple):
    """Scratch arrays of one filter (sizes n, (n, n), n, n)."""

    xp: np.ndarray
    tmp: np.ndarray
    ph: np.ndarray
    x_new: np.ndarray


def new_work(n: int) -> Work:
    return Work(np.empty(n), np.empty((n, n)), np.empty(n), np.empty(n))


# ---------------------------------------------------------------------------------------------
# Health: written once, for the fast step and the reference filter


@numba.njit(cache=True, nogil=True, inline="always")
def _diverge(st, gate):
    """Divergence reset: force (and rate) states and non-finite states to 0, P to the reset
    covariance, gate and window cleared; counted, and reported on the next output. The states
    from ``gate.kept`` on (δa, a property of the track database, not of the contact that
    diverged) keep their value and variance, uncorrelated with the rest: with P0's wide δa the
    filter put the kinematic states' error at the reset into δa (estimator.md §7.4)."""
    x, p, n = st.x, st.p, st.x.size
    kept_var = np.empty(n - gate.kept)
    for j in range(gate.kept, n):
        v = p[j, j]
        kept_var[j - gate.kept] = v if math.isfinite(v) and v > 0.0 and math.isfinite(x[j]) \
            else -1.0
    for i in range(n):
        if not math.isfinite(x[i]) or gate.fy <= i < gate.kept:
            x[i] = 0.0
    p[:, :] = gate.p_reset
    for j in range(gate.kept, n):
        if kept_var[j - gate.kept] > 0.0 and not gate.steady:
            p[j, :] = 0.0
            p[:, j] = 0.0
            p[j, j] = kept_var[j - gate.kept]
    st.consecutive[:] = 0
    st.released[:] = False
    t = st.tally[0]
    t.window_nis = 0.0
    t.window_n = 0
    t.resets += 1
    t.reset_pending = True


@numba.njit(cache=True, nogil=True, inline="always")
def _check_divergence(st, gate):
    """Over a full window: the mean of the NIS clipped at the gate (a refused update counts as
    the gate value; clipping keeps a single outlier such as a flange impact from resetting)
    above ``ratio``, or a force variance above its limit (covariance blow-up), resets."""
    t = st.tally[0]
    if not gate.gate_on or t.window_n < gate.window:
        return
    mean = t.window_nis / t.window_n
    t.window_nis = 0.0
    t.window_n = 0
    fy, mz, p = gate.fy, gate.mz, st.p
    if mean > gate.ratio or p[fy, fy] > gate.var_limit[0] or p[mz, mz] > gate.var_limit[1]:
        _diverge(st, gate)


@numba.njit(cache=True, nogil=True, inline="always")
def _clearly_positive(q):
    """Whether q − δI has a Cholesky factor, δ = 1e-9·max(tr q, 1). Then q's least eigenvalue
    is about δ or more, far above the guard's floor 1e-15·max(λ_max, 1) (λ_max ≤ tr q), and
    the eigenvalues' own rounding (≈ 1e-15·tr q) cannot bring it below: the eigen-
    decomposition would repair nothing."""
    n = q.shape[0]
    tr = 0.0
    for i in range(n):
        tr += q[i, i]
    delta = 1e-9 * max(tr, 1.0)
    low = np.zeros((n, n))
    for j in range(n):
        d = q[j, j] - delta
        for k in range(j):
            d -= low[j, k] * low[j, k]
        if not d > 0.0:
            return False
        diag = math.sqrt(d)
        for i in range(j + 1, n):
            acc = q[i, j]
            for k in range(j):
                acc -= low[i, k] * low[j, k]
            low[i, j] = acc / diag
        low[j, j] = diag
    return True


@numba.njit(cache=True, nogil=True)
def _guard_covariance(st, gate):
    """PSD check: P symmetrised; non-finite → divergence reset; eigenvalues below a floor
    clipped (counted in ``repairs``). The eigendecomposition only when a Cholesky factor does
    not show P clearly positive (:func:`_clearly_positive`, ≈ 1/30 of its cost)."""
    p = st.p
    n = p.shape[0]
    q = 0.5 * (p + p.T)
    for i in range(n):
        for j in range(n):
            if not math.isfinite(q[i, j]):
                _diverge(st, gate)
                return
    if not _clearly_positive(q):
        w, v = np.linalg.eigh(q)
        floor = 1e-12 * max(w[-1], 1.0)
        if w[0] < floor * 1e-3:
            st.tally[0].repairs += 1
            q = (v * np.maximum(w, floor)) @ v.T
    p[:, :] = q


@numba.njit(cache=True, nogil=True, inline="always")
def book_applied(st, gate, b, nis):
    """An applied update of block ``b``: its refusals cleared, the PSD check every
    ``check_interval`` updates (not in steady_state), the divergence window."""
    st.consecutive[b] = 0
    st.released[b] = False
    t = st.tally[0]
    t.n_updates += 1
    if not gate.steady and t.n_updates % gate.check_interval == 0:
        _guard_covariance(st, gate)
    t.window_nis += min(nis, gate.threshold)
    t.window_n += 1
    if gate.gate_on and t.window_n >= gate.window:
        _check_divergence(st, gate)


@numba.njit(cache=True, nogil=True, inline="always")
def book_refused(st, gate, b):
    """A refused update of block ``b``: counted; after ``max_consecutive`` refusals in a row the
    block's next update is applied ungated (the gate must not lock the filter out after a
    genuine jump of the forces, §7.2); the gate value enters the divergence window."""
    t = st.tally[0]
    t.rejected += 1
    st.consecutive[b] += 1
    if gate.gate_on and st.consecutive[b] >= gate.max_consecutive:
        st.released[b] = True
    if gate.gate_on:
        t.window_nis += gate.threshold
        t.window_n += 1
        _check_divergence(st, gate)


# ---------------------------------------------------------------------------------------------
# The step


@numba.njit(cache=True, nogil=True, inline="always")
def _all_finite(a):
    """Whether every entry of ``a`` (any shape, C-contiguous) is finite."""
    flat = a.reshape(a.size)
    ok = True
    for i in range(flat.size):
        ok &= math.isfinite(flat[i])
    return ok


@numba.njit(cache=True, nogil=True)
def _dense_pattern(rows, n):
    """The pattern of a (rows, n) matrix with no zero (:func:`nonzero_pattern`'s layout)."""
    nz = np.empty((rows, n + 1), dtype=np.int64)
    for i in range(rows):
        nz[i, 0] = n
        for j in range(n):
            nz[i, j + 1] = j
    return nz


@numba.njit(cache=True, nogil=True, inline="always")
def _predict(x, p, step, steady, work, finite):
    """x̃ ← Φ̃x̃ + Γ̃u; P̃ ← Φ̃P̃Φ̃ᵀ + Q̃_d, symmetrised (not in steady_state).

    Only Φ̃'s non-zero entries (``step.nz``) enter: a zero's term is an exact zero that leaves
    each sum as it was while x̃ and P̃ are finite, so the sums are the dense ones bit for bit,
    in the same order; with a non-finite entry every term enters (0·∞ is NaN, as in the dense
    product). T = Φ̃P̃ and U = Φ̃Tᵀ (= (Φ̃P̃Φ̃ᵀ)ᵀ) are formed a row at a time as sums of rows
    (a contiguous inner index, vectorised), Tᵀ by transposing T in place. ``finite``: x̃ and
    P̃ are finite."""
    phi, gamma, u, xp, tmp = step.phi, step.gamma, step.u, work.xp, work.tmp
    dim = x.size
    nz = step.nz if finite else _dense_pattern(dim, dim)
    for i in range(dim):
        gu = 0.0
        for j in range(gamma.shape[1]):
            gu += gamma[i, j] * u[j]
        acc = 0.0
        for k in range(1, nz[i, 0] + 1):
            j = nz[i, k]
            acc += phi[i, j] * x[j]
        xp[i] = acc + gu
    for i in range(dim):
        x[i] = xp[i]
    if steady:
        return
    _rows_product(phi, nz, p, tmp)  # T = Φ̃P̃
    for i in range(dim):
        for j in range(i + 1, dim):
            t = tmp[i, j]
            tmp[i, j] = tmp[j, i]
            tmp[j, i] = t
    _rows_product(phi, nz, tmp, p)  # U = Φ̃Tᵀ; P̃⁻ᵢⱼ = Uⱼᵢ + Q̃_d,ᵢⱼ
    qd = step.qd
    for i in range(dim):
        p[i, i] = p[i, i] + qd[i, i]
        for j in range(i + 1, dim):
            avg = 0.5 * ((p[j, i] + qd[i, j]) + (p[i, j] + qd[j, i]))
            p[i, j] = avg
            p[j, i] = avg


@numba.njit(cache=True, nogil=True, inline="always")
def _rows_product(a, nz, b, out):
    """out = A B, row i the sum over A's non-zero columns q of row i (``nz``, in order) of
    A_iq B_q,: (the dot products' terms in their order)."""
    n = b.shape[1]
    for i in range(a.shape[0]):
        for j in range(n):
            out[i, j] = 0.0
        for k in range(1, nz[i, 0] + 1):
            q = nz[i, k]
            f = a[i, q]
            for j in range(n):
                out[i, j] += f * b[q, j]


@numba.njit(cache=True, nogil=True, inline="always")
def _scalar_update(x, p, blocks, b, z, gated, gate, work, nz):
    """Block ``b``: with ph = P̃c̃ᵀ, s = c̃ph + R_d, ν = z − c̃x̃, NIS = ν²/s, the update
    x̃ += (ph/s)ν, P̃ −= g gᵀ with g = ph/√s (the Joseph form for the optimal gain, exactly
    symmetric); steady_state: the constant gain and s. Not applied if s ≤ 0, the NIS is not
    finite, the gate refuses it or the new state would not be finite. Returns (applied, ν,
    NIS). Only c̃'s non-zero entries (row ``b`` of the pattern ``nz``) enter, as in
    :func:`_predict`."""
    n = x.size
    h, ph, x_new = blocks.c[b], work.ph, work.x_new
    m = nz[b, 0]
    hx = 0.0
    for k in range(1, m + 1):
        j = nz[b, k]
        hx += h[j] * x[j]
    if gate.steady:
        s = blocks.s[b]
    else:
        for i in range(n):
            acc = 0.0
            for k in range(1, m + 1):
                j = nz[b, k]
                acc += p[i, j] * h[j]
            ph[i] = acc
        hph = 0.0
        for k in range(1, m + 1):
            j = nz[b, k]
            hph += h[j] * ph[j]
        s = hph + blocks.r[b]
    nu = z - hx
    if not s > 0.0:
        return False, nu, 0.0
    nis = nu * nu / s
    if not math.isfinite(nis) or (gated and nis > gate.threshold):
        return False, nu, nis
    for i in range(n):
        k = blocks.gain[b, i] if gate.steady else ph[i] / s
        x_new[i] = x[i] + k * nu
        if not math.isfinite(x_new[i]):
            return False, nu, nis
    for i in range(n):
        x[i] = x_new[i]
    if gate.steady:
        return True, nu, nis
    inv = 1.0 / math.sqrt(s)
    for i in range(n):
        ph[i] = ph[i] * inv
    for i in range(n):
        g = ph[i]
        if g != 0.0:  # a row of another block of P̃ (ph's zeros are exact)
            for j in range(n):
                p[i, j] = p[i, j] - g * ph[j]
    return True, nu, nis


@numba.njit(cache=True, nogil=True, inline="always")
def _gated_update(st, gate, blocks, b, z, work, nz):
    """One block behind the gate (never gated in steady_state, whose covariance cannot grow
    while updates are refused), booked. Returns (ν, NIS, applied); a refused update has NIS
    0 (and ν 0 if not finite)."""
    gated = gate.gate_on and not gate.steady and not st.released[b]
    applied, nu, nis = _scalar_update(st.x, st.p, blocks, b, z, gated, gate, work, nz)
    if applied:
        book_applied(st, gate, b, nis)
        return nu, nis, True
    book_refused(st, gate, b)
    return (nu if math.isfinite(nu) else 0.0), 0.0, False


@numba.njit(cache=True, nogil=True)
def filter_stamp(st, gate, blocks, step, readings, work):
    """One time stamp: ``step.steps`` predicts, the pseudo-measurement when
    ``readings.pseudo_row`` ≥ 0, then each reading in order, behind the gate; ν, NIS and applied
    of each reading go to ``readings``."""
    _stamp(st, gate, blocks, step, readings, work)


@numba.njit(cache=True, nogil=True, inline="always")
def _stamp(st, gate, blocks, step, readings, work):
    """:func:`filter_stamp`, inlined into :func:`run_stamps`. Zero entries of Φ̃ and c̃ are
    skipped while x̃ and P̃ are finite (:func:`_predict`); an update keeps x̃ finite, and
    P̃ − ggᵀ cannot overflow."""
    finite = _all_finite(st.x) and (gate.steady or _all_finite(st.p))
    for _ in range(step.steps):
        _predict(st.x, st.p, step, gate.steady, work, finite)
        finite = finite and _all_finite(st.x)  # the inputs u may not be finite
    nz = blocks.nz if finite else _dense_pattern(blocks.c.shape[0], st.x.size)
    if readings.pseudo_row >= 0:
        _gated_update(st, gate, blocks, readings.pseudo_row, readings.z_pseudo, work, nz)
    for j in range(readings.rows.size):
        nu, q, ok = _gated_update(st, gate, blocks, readings.rows[j], readings.z[j], work, nz)
        readings.nu[j] = nu
        readings.nis[j] = q
        readings.applied[j] = ok


class RunOutputs(NamedTuple):
    """Per sample of :func:`run_stamps`, after its last reading: x (n, dim), diag P (n, dim),
    P's force block (n, 2, 2); per reading block ν, NIS, applied (n, m); cumulative refusals,
    repairs and resets (n,) and whether the sample's output reports a reset."""

    x: np.ndarray
    p_diag: np.ndarray
    p_force: np.ndarray
    nu: np.ndarray
    nis: np.ndarray
    applied: np.ndarray
    rejected: np.ndarray
    repairs: np.ndarray
    resets: np.ndarray
    reset: np.ndarray


def new_run_outputs(n: int, dim: int, m: int) -> RunOutputs:
    return RunOutputs(np.empty((n, dim)), np.empty((n, dim)), np.empty((n, 2, 2)),
                      np.zeros((n, m)), np.zeros((n, m)), np.zeros((n, m), dtype=np.bool_),
                      np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64),
                      np.empty(n, dtype=np.int64), np.zeros(n, dtype=np.bool_))


class RunInputs(NamedTuple):
    """The readings of a uniform run of n samples: the inputs of each predict (n − 1 + lead,
    nu), the block row of each reading column (m,), the readings z − D u (n, m), the
    pseudo-measurement's schedule and reading (n,), its block row (−1: none), and ``lead``:
    0 when the run starts the filter (no predict to its first sample), 1 when it continues a
    run (a predict from the previous part's last sample)."""

    u_mid: np.ndarray
    rows: np.ndarray
    z: np.ndarray
    due: np.ndarray
    z_pseudo: np.ndarray
    pseudo_row: int
    lead: int


@numba.njit(cache=True, nogil=True)
def run_stamps(st, gate, blocks, step, run, work, out):
    """:func:`filter_stamp` over the n samples of ``run`` (:class:`RunInputs`), the predict of
    ``step`` with each sample's inputs. Fills ``out`` (:class:`RunOutputs`); the state and the
    book-keeping end as the run."""
    n = run.z.shape[0]
    x, p, dim = st.x, st.p, st.x.size
    fy, mz = gate.fy, gate.mz
    for k in range(n):
        stamp = Predict(step.phi, step.gamma, step.qd, run.u_mid[max(k - 1 + run.lead, 0)],
                        min(k + run.lead, 1), step.nz)
        row = run.pseudo_row if run.due[k] else -1
        readings = Readings(run.rows, run.z[k], row, run.z_pseudo[k], out.nu[k], out.nis[k],
                            out.applied[k])
        _stamp(st, gate, blocks, stamp, readings, work)
        t = st.tally[0]
        out.reset[k] = t.reset_pending  # reported on the sample's output
        t.reset_pending = False
        for i in range(dim):
            out.x[k, i] = x[i]
            out.p_diag[k, i] = p[i, i]
        out.p_force[k, 0, 0] = p[fy, fy]
        out.p_force[k, 0, 1] = p[fy, mz]
        out.p_force[k, 1, 0] = p[mz, fy]
        out.p_force[k, 1, 1] = p[mz, mz]
        out.rejected[k] = t.rejected
        out.repairs[k] = t.repairs
        out.resets[k] = t.resets


# ---------------------------------------------------------------------------------------------
# The filter objects the estimator holds


class FilterState:
    """What a filter carries between stamps: scaled x̃, P̃, and the health book-keeping (the
    :data:`TALLY` counters, refusals in a row and release per block)."""

    def __init__(self, n: int, gate: Gate, blocks: Blocks) -> None:
        self.gate, self.blocks = gate, blocks
        self.x = np.zeros(n)
        self.p = np.zeros((n, n))
        self.work = new_work(n)
        self._state: State | None = None
        self.clear()

    def clear(self) -> None:
        """Health back to zero (counters, refusals, release)."""
        nb = self.blocks.r.size
        self.tally = new_tally()
        self.consecutive = np.zeros(nb, dtype=np.int64)
        self.released = np.zeros(nb, dtype=np.bool_)

    def install(self, x: np.ndarray, p: np.ndarray) -> None:
        """Set x̃ and P̃ (P̃ symmetrised; the CARE P̃ in steady_state)."""
        self.x = np.ascontiguousarray(x, dtype=np.float64).copy()
        p = self.gate.p_reset if self.gate.steady else 0.5 * (p + p.T)
        self.p = np.ascontiguousarray(p, dtype=np.float64).copy()

    def state(self) -> State:
        """The arrays the step changes, as one record (the same record while :meth:`install`
        and :meth:`clear` do not replace them)."""
        s = self._state
        if (s is None or s.x is not self.x or s.p is not self.p or s.tally is not self.tally
                or s.consecutive is not self.consecutive or s.released is not self.released):
            s = self._state = State(self.x, self.p, self.tally, self.consecutive, self.released)
        return s

    def count(self, name: str):
        """One :data:`TALLY` counter."""
        return self.tally[name][0].item()

    def set_count(self, name: str, value) -> None:
        self.tally[name][0] = value


class FastFilter(FilterState):
    """The compiled filter: each stamp is one :func:`filter_stamp` call."""

    def stamp(self, step: Predict, readings: Readings) -> None:
        filter_stamp(self.state(), self.gate, self.blocks, step, readings, self.work)

    def run(self, step: Predict, u_mid, rows, z_eff, due, z_pseudo, pseudo_row: int,
            lead: int = 0) -> RunOutputs:
        """:func:`run_stamps` from the current state (the offline batch; ``lead`` 1: the run
        continues the previous one, :class:`RunInputs`)."""
        n, m = z_eff.shape
        out = new_run_outputs(n, self.x.size, m)
        run = RunInputs(*(np.ascontiguousarray(a, dtype=t) for a, t in (
            (u_mid, np.float64), (rows, np.int64), (z_eff, np.float64), (due, np.bool_),
            (z_pseudo, np.float64))), int(pseudo_row), int(lead))
        run_stamps(self.state(), self.gate, self.blocks, step, run, self.work, out)
        return out

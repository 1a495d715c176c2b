"""Compiled per-sample pieces of the auto-zero and of the response bank, and a whole stamp.

:func:`in_zone` and :func:`auto_zero` are the straight-track auto-zero of one reading
(:class:`rail_adhesion.estimation.calibration.OffsetCalibrator`), :func:`bank_step` one sample of
the response bank (:class:`rail_adhesion.estimation.response_bank.ResponseBank`).

:func:`stamp` is one time stamp of the estimator's fast backend as one call: the auto-zero of
each reading, z − D u, the filter's step (:func:`rail_adhesion.estimation.kalman_kernel.
filter_stamp`, the one compiled filter arithmetic, which the offline batch loops too), the
response bank's step and the numbers of the estimate, in a preallocated array (``OUT_*``).
The estimator converts a stamp's messages to arrays and builds the estimate from the numbers
(``CreepForceEstimator._process``). Its arguments are named records whose arrays are made
once and filled in place per stamp. The estimator holds them in one :class:`StampContext`
(a ``numba.experimental.structref``: the compiled code reads the records through one pointer)
and calls :func:`stamp_context` on it through
:class:`~rail_adhesion.estimation.direct_call.DirectCall`: a call unboxes one object instead
of the twelve records' ≈ 50 arrays (≈ 0.4 µs against ≈ 4 µs), and the context is made anew
only when one of the records is replaced. The helpers are inlined (``inline="always"``, as the
filter's: no reference counting of the records' arrays between compiled calls), and the stamp
forms the estimate's creepages too when it looks the track up.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numba
import numpy as np
from numba.core import types
from numba.experimental import structref

from rail_adhesion.estimation.kalman_kernel import Predict, Readings, filter_stamp
from rail_adhesion.estimation.model import PSI as STATE_PSI
from rail_adhesion.estimation.model import PSID as STATE_PSID
from rail_adhesion.estimation.model import YD as STATE_YD
from rail_adhesion.estimation.model import Y as STATE_Y

__all__ = ["CONTEXT_FIELDS", "AutoZero", "BankStep", "OutputScales", "StampContext",
           "StampReadings", "Step", "TrackTable", "auto_zero", "bank_step", "in_zone",
           "new_context", "stamp", "stamp_context"]

#: rows of a stamp's ``layout`` (int64, (4, m), one column per reading in stamp order): the
#: filter's block row, the calibrator's index (−1: not auto-zeroed), the D term of z − D u
#: (D_NONE, D_GYRO: the gyro's −cos θ_c Vκ, D_ROW: the constant row ``d_rows[j]``), the column
#: of the reading among the response bank's blocks (−1: none)
L_ROW, L_ZEROED, L_D, L_BANK = range(4)
D_NONE, D_GYRO, D_ROW = range(3)

#: a stamp's output numbers: the public state (8) and its variances (8), the force covariance
#: (2 × 2 row-major), the force rates (2), the counters (repairs, rejected, resets, whether a
#: reset is reported), the non-finite readings of the stamp (the pseudo-reading's included),
#: the last message's NIS sum and applied count, the bank's step (1 stepped, −1 refused on a
#: non-finite reading, 0 none), whether the chainage, state, variances and force covariance
#: are finite (1/0), the auto-zero's shortest averaged length [m], the bank's log-likelihood
#: and NIS per condition (4 each, after a step), the effective inputs now (a_nc, Vκ,
#: d(Vκ)/dt, κ, θ_c), the creepages ŝ_y, ŝ_xL (NaN below the minimum speed; written only
#: when the kernel looks the track up), then per reading (m each) the innovations and the
#: auto-zeroed readings
OUT_STATE, OUT_VAR, OUT_FORCE_COV, OUT_RATE, OUT_COUNTS = 0, 8, 16, 20, 22
OUT_NONFINITE, OUT_NIS, OUT_DOF, OUT_BANK, OUT_FINITE, OUT_CAL_LENGTH = 26, 27, 28, 29, 30, 31
OUT_LL, OUT_Q, OUT_NOW, OUT_CREEPAGE, OUT_READINGS = 32, 36, 40, 45, 47


def out_size(m: int) -> int:
    """Length of :func:`stamp`'s output array for ``m`` readings."""
    return OUT_READINGS + 2 * m


@numba.njit(cache=True, nogil=True, inline="always")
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


@numba.njit(cache=True, nogil=True, inline="always")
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


@numba.njit(cache=True, nogil=True, inline="always")
def _minus_d_u(z, kind, d_row, now):
    """z − D(θ_c) u of one block (``now``: a_nc, Vκ, d(Vκ)/dt, κ, θ_c), as
    ``estimator._minus_d_u`` writes it."""
    if kind == D_GYRO:
        return z - (-math.cos(now[4])) * now[1]
    if kind == D_ROW:
        return z - (d_row[0] * now[0] + d_row[1] * now[1] + d_row[2] * now[2])
    return z


@numba.njit(cache=True, nogil=True, inline="always")
def _bank(fused, bank_x, log_det, llq, layout, corrected, now):
    """The response bank's step on the stamp's auto-zeroed readings (``ResponseBank.update``
    once it is stepping): 1, or −1 without a step if a reading is not finite."""
    m = 0
    for j in range(layout.shape[1]):
        m += 1 if layout[L_BANK, j] >= 0 else 0
    z = np.empty(m)
    for j in range(layout.shape[1]):
        col = layout[L_BANK, j]
        if col >= 0:
            if not math.isfinite(corrected[j]):
                return -1.0
            z[col] = corrected[j]
    u = np.array([now[0], now[1], now[2], math.cos(now[4]) * now[1]])
    bank_step(fused, bank_x, u, z, log_det.size, m, log_det, llq[0], llq[1])
    return 1.0


@numba.njit(cache=True, nogil=True, inline="always")
def _output(st, fy, mz, scales, force_scale_sq, rate_rows, out):
    """The state, variances, force covariance, force rates and counters of the estimate
    (``CreepForceEstimator._output``); the reported reset is taken. Returns whether the
    state, variances and force covariance are finite."""
    x, p = st.x, st.p
    finite = True
    for i in range(OUT_VAR - OUT_STATE):
        out[OUT_STATE + i] = x[i] * scales[i]
        out[OUT_VAR + i] = p[i, i] * (scales[i] * scales[i])
        finite = finite and math.isfinite(out[OUT_STATE + i]) and math.isfinite(out[OUT_VAR + i])
    for i in range(2):
        for j in range(2):
            out[OUT_FORCE_COV + 2 * i + j] = p[fy + i, fy + j] * force_scale_sq[2 * i + j]
            finite = finite and math.isfinite(out[OUT_FORCE_COV + 2 * i + j])
    for k in range(2):
        ri = rate_rows[k]
        out[OUT_RATE + k] = x[ri] * scales[ri] if ri >= 0 else 0.0
    t = st.tally[0]
    out[OUT_COUNTS] = t.repairs
    out[OUT_COUNTS + 1] = t.rejected
    out[OUT_COUNTS + 2] = t.resets
    out[OUT_COUNTS + 3] = 1.0 if t.reset_pending else 0.0
    t.reset_pending = False
    return finite


@numba.njit(cache=True, nogil=True, inline="always")
def _readings(z, layout, d_rows, zones, zone_hint, cal, max_gap_s, decay_per_m, values,
              corrected, rows, z_eff):
    """Each finite reading auto-zeroed (into ``corrected``; a non-finite one as it is) and
    z − D u with its block row, compacted into ``rows``, ``z_eff``; returns their count."""
    t_s, chainage_m, speed_mps = values[V_T], values[V_CHAINAGE], values[V_SPEED]
    now = values[V_NOW:V_NOW + 5]
    zone = in_zone(zones[0], zones[1], zone_hint, chainage_m)
    k = 0
    for j in range(z.size):
        zj = z[j]
        if math.isfinite(zj):
            i = layout[L_ZEROED, j]
            if i >= 0:
                zj = auto_zero(i, zj, t_s, speed_mps, zone, max_gap_s, decay_per_m, cal[0],
                               cal[1], cal[2], cal[3], cal[4])
            rows[k] = layout[L_ROW, j]
            z_eff[k] = _minus_d_u(zj, layout[L_D, j], d_rows[j], now)
            k += 1
        corrected[j] = zj
    return k


#: a stamp's ``values``: its time, chainage and speed, the predict's mid-point chainage and
#: speed and the acceleration (the look-up's: the caller's six numbers), then the effective
#: inputs now (a_nc, Vκ, d(Vκ)/dt, κ, θ_c), the pseudo-reading and the predict's inputs (a_nc,
#: Vκ, d(Vκ)/dt) — given by the caller, or looked up here (``C_TRACK``)
V_T, V_CHAINAGE, V_SPEED, V_X_MID, V_V_MID, V_ACCEL, V_NOW, V_PSEUDO, V_MID, N_VALUES = (
    0, 1, 2, 3, 4, 5, 6, 11, 12, 15)
#: a stamp's ``counts``: predict steps (0: none), the pseudo-measurement's block row (−1: not
#: due), whether the response bank steps (1/0), how many readings are the last message's,
#: where the track inputs come from (``TRACK_*``), for a look-up where the predict's inputs
#: are taken (``MID_*``)
C_STEPS, C_PSEUDO_ROW, C_BANK_ON, C_LAST, C_TRACK, C_MID, N_COUNTS = 0, 1, 2, 3, 4, 5, 6
#: the track inputs: given in ``values`` (and the pseudo-reading), looked up in the
#: :class:`TrackTable` now and for the predict, or the predict's only (the inputs now are the
#: last stamp's, left in ``values``: the same chainage and speed)
TRACK_GIVEN, TRACK_LOOKUP, TRACK_LOOKUP_MID = 0, 1, 2
#: the predict's inputs of a look-up: at the mid-point (``V_X_MID``, ``V_V_MID``), or the ones
#: now (no last chainage)
MID_POINT, MID_NOW = 0, 1
#: :class:`TrackTable` ``constants``: route length [m], g [m/s²], a r0 [m²] and λ of the
#: pseudo-reading a r0 κ/λ, the pseudo block's D kind (``D_*``) and row (3); for the
#: creepages (``model.creepages``) a [m], r0 [m], 1 + r0 dφ/dy and the minimum speed [m/s]
K_LENGTH, K_GRAVITY, K_AR0, K_CONICITY, K_PSEUDO_D, K_PSEUDO_ROW = 0, 1, 2, 3, 4, 5
K_HALF_SPACING, K_ROLLING_RADIUS, K_ROLL_FACTOR, K_MIN_SPEED, N_CONSTANTS = 8, 9, 10, 11, 12


class Step(NamedTuple):
    """Φ̃, Γ̃, Q̃_d of one predict step (the step count is in ``counts``) and Φ̃'s non-zero
    pattern (``Discrete.nz``)."""

    phi: np.ndarray
    gamma: np.ndarray
    qd: np.ndarray
    nz: np.ndarray


class StampReadings(NamedTuple):
    """One message shape's readings: ``layout`` (int64, (4, m), ``L_*`` rows), the D rows
    (m, 3), the raw readings ``z`` (m,, filled per stamp) and the output (:func:`out_size`)."""

    layout: np.ndarray
    d_rows: np.ndarray
    z: np.ndarray
    out: np.ndarray


class AutoZero(NamedTuple):
    """The straight-track auto-zero: zones (2, k: starts, ends), the zone found last (int64
    (1,)), the table (rows: sum, weight, length, last time, offset) and ``limits`` (maximum
    gap [s], forgetting rate [1/m])."""

    zones: np.ndarray
    hint: np.ndarray
    table: np.ndarray
    limits: np.ndarray


class BankStep(NamedTuple):
    """The response bank's fused model, state, log det S per hypothesis, (log-likelihood,
    NIS) rows, and the hypothesis of each condition (int64 (4,))."""

    fused: np.ndarray
    x: np.ndarray
    log_det: np.ndarray
    llq: np.ndarray
    conditions: np.ndarray


class OutputScales(NamedTuple):
    """The states' scales (n,), the force covariance's (2 × 2 row-major) and the force-rate
    states (int64 (2,), −1: none)."""

    states: np.ndarray
    force_cov: np.ndarray
    rate_rows: np.ndarray


class TrackTable(NamedTuple):
    """A piecewise-linear track as :class:`rail_adhesion.estimation.track_inputs.TrackLookup`
    holds it: breakpoints [m], their inner ones, κ at each section start and dκ/dx, θ_c at
    each start and dθ_c/dx (one per section); ``constants`` (``K_*``)."""

    breakpoints: np.ndarray
    inner: np.ndarray
    k0: np.ndarray
    dk: np.ndarray
    t0: np.ndarray
    dt: np.ndarray
    constants: np.ndarray


@numba.njit(cache=True, nogil=True, inline="always")
def _inputs_at(track, x, v, accel, out):
    """The effective inputs at chainage x, speed v, acceleration ``accel`` into ``out`` (a_nc,
    Vκ, d(Vκ)/dt, κ, θ_c): ``TrackLookup.lookup`` (clipped to the route, section by
    breakpoint, dκ/dx 0 off the route) and ``TrackInputs.from_track``, operation for
    operation."""
    length = track.constants[K_LENGTH]
    xc = 0.0 if x < 0.0 else (length if x > length else x)
    i = np.searchsorted(track.inner, xc, side="right")
    d = xc - track.breakpoints[i]
    grad = track.dk[i] if 0.0 <= x <= length else 0.0
    kappa = track.k0[i] + track.dk[i] * d
    cant = track.t0[i] + track.dt[i] * d
    out[0] = v * v * kappa - track.constants[K_GRAVITY] * cant
    out[1] = v * kappa
    out[2] = v * v * grad + accel * kappa
    out[3] = kappa
    out[4] = cant


@numba.njit(cache=True, nogil=True, inline="always")
def _look_up(track, values, counts):
    """``CreepForceEstimator._schedule``'s inputs and ``_pseudo``'s reading, from the
    :class:`TrackTable` into ``values`` (``C_TRACK`` not ``TRACK_GIVEN``); returns 1 if the
    pseudo-reading is not finite (then not applied), else 0."""
    now = values[V_NOW:V_NOW + 5]
    speed, accel = values[V_SPEED], values[V_ACCEL]
    if counts[C_TRACK] == TRACK_LOOKUP:
        _inputs_at(track, values[V_CHAINAGE], speed, accel, now)
    if counts[C_STEPS] > 0:
        if counts[C_MID] == MID_NOW:
            values[V_MID:V_MID + 3] = now[:3]
        else:
            mid = np.empty(5)
            _inputs_at(track, values[V_X_MID], values[V_V_MID], accel, mid)
            values[V_MID:V_MID + 3] = mid[:3]
    if counts[C_PSEUDO_ROW] < 0:
        return 0
    c = track.constants
    z = c[K_AR0] * now[3] / c[K_CONICITY]
    if not math.isfinite(z):
        counts[C_PSEUDO_ROW] = -1
        return 1
    values[V_PSEUDO] = _minus_d_u(z, int(c[K_PSEUDO_D]), c[K_PSEUDO_ROW:K_PSEUDO_ROW + 3],
                                 now)
    return 0


@numba.njit(cache=True, nogil=True, inline="always")
def _creepages(c, out, speed, kappa):
    """``model.creepages`` of the estimate's state (``out``) at ``speed`` and κ, operation
    for operation, into ``out``; NaN below the minimum speed."""
    if not speed >= c[K_MIN_SPEED]:
        out[OUT_CREEPAGE] = math.nan
        out[OUT_CREEPAGE + 1] = math.nan
        return
    a, r0 = c[K_HALF_SPACING], c[K_ROLLING_RADIUS]
    y, yd = out[OUT_STATE + STATE_Y], out[OUT_STATE + STATE_YD]
    psi, psid = out[OUT_STATE + STATE_PSI], out[OUT_STATE + STATE_PSID]
    out[OUT_CREEPAGE] = (yd * c[K_ROLL_FACTOR]) / speed - psi
    out[OUT_CREEPAGE + 1] = a * kappa - c[K_CONICITY] * y / r0 - a * psid / speed


@numba.njit(cache=True, nogil=True, inline="always")
def stamp(st, gate, blocks, work, step, rd, zero, bank, scales, track, values, counts):
    """One stamp (module docstring): the filter's :class:`~rail_adhesion.estimation.
    kalman_kernel.State`, ``Gate``, ``Blocks`` and ``Work``, the predict's :class:`Step`, the
    stamp's :class:`StampReadings`, the :class:`AutoZero`, the :class:`BankStep` (used when
    ``counts[C_BANK_ON]``), the :class:`OutputScales`, the :class:`TrackTable` (used unless
    ``counts[C_TRACK]`` is ``TRACK_GIVEN``), and the stamp's ``values`` (``V_*``) and
    ``counts`` (``C_*``). A non-finite reading is neither auto-zeroed nor applied
    (innovation 0)."""
    z, out, last = rd.z, rd.out, counts[C_LAST]
    m = z.size
    bad_pseudo = 0 if counts[C_TRACK] == TRACK_GIVEN else _look_up(track, values, counts)
    innovation = out[OUT_READINGS:OUT_READINGS + m]
    corrected = out[OUT_READINGS + m:OUT_READINGS + 2 * m]
    rows, z_eff = np.empty(m, dtype=np.int64), np.empty(m)
    nu, nis, applied = np.empty(m), np.empty(m), np.empty(m, dtype=np.bool_)
    k = _readings(z, rd.layout, rd.d_rows, zero.zones, zero.hint, zero.table, zero.limits[0],
                  zero.limits[1], values, corrected, rows, z_eff)
    readings = Readings(rows[:k], z_eff[:k], counts[C_PSEUDO_ROW], values[V_PSEUDO], nu[:k],
                        nis[:k], applied[:k])
    predict = Predict(step.phi, step.gamma, step.qd, values[V_MID:N_VALUES].copy(),
                      counts[C_STEPS], step.nz)
    filter_stamp(st, gate, blocks, predict, readings, work)
    out[OUT_NONFINITE] = m - k + bad_pseudo
    total, dof, k = 0.0, 0, 0
    for j in range(m):
        if math.isfinite(z[j]):
            innovation[j] = nu[k]
            if j >= m - last:
                total += nis[k]
                dof += 1 if applied[k] else 0
            k += 1
        else:
            innovation[j] = 0.0
    out[OUT_NIS] = total
    out[OUT_DOF] = dof
    finite = _output(st, gate.fy, gate.mz, scales.states, scales.force_cov, scales.rate_rows,
                     out)
    out[OUT_FINITE] = 1.0 if finite and math.isfinite(values[V_CHAINAGE]) else 0.0
    lengths = zero.table[2]
    out[OUT_CAL_LENGTH] = lengths.min() if lengths.size else 0.0
    out[OUT_NOW:OUT_NOW + 5] = values[V_NOW:V_NOW + 5]
    if counts[C_TRACK] != TRACK_GIVEN:
        _creepages(track.constants, out, values[V_SPEED], values[V_NOW + 3])
    out[OUT_BANK] = 0.0
    if counts[C_BANK_ON] != 0:
        llq = bank.llq
        out[OUT_BANK] = _bank(bank.fused, bank.x, bank.log_det, llq, rd.layout, corrected,
                              values[V_NOW:])
        for k in range(4):  # per condition (ResponseBank.outputs)
            out[OUT_LL + k] = llq[0, bank.conditions[k]]
            out[OUT_Q + k] = llq[1, bank.conditions[k]]


#: the records of a :class:`StampContext`, in :func:`stamp`'s argument order
CONTEXT_FIELDS = ("state", "gate", "blocks", "work", "step", "rd", "zero", "bank", "scales",
                  "track", "values", "counts")


@structref.register
class StampContextType(types.StructRef):
    """The numba type of a :class:`StampContext` (one per combination of record types)."""

    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(t)) for name, t in fields)


class StampContext(structref.StructRefProxy):
    """The twelve records of :func:`stamp` (:data:`CONTEXT_FIELDS`) as one compiled object,
    made by :func:`new_context`; its records are not changed, a new context replaces it."""

    __slots__ = ()


structref.define_proxy(StampContext, StampContextType, CONTEXT_FIELDS)


@numba.njit(cache=True, nogil=True)
def new_context(state, gate, blocks, work, step, rd, zero, bank, scales, track, values, counts):
    """A :class:`StampContext` of :func:`stamp`'s records (it holds their arrays; no field may be
    called ``st``, the name structref's constructor gives the new object)."""
    return StampContext(state, gate, blocks, work, step, rd, zero, bank, scales, track, values,
                        counts)


@numba.njit(cache=True, nogil=True)
def stamp_context(ctx):
    """:func:`stamp` on the records of a :class:`StampContext`."""
    stamp(ctx.state, ctx.gate, ctx.blocks, ctx.work, ctx.step, ctx.rd, ctx.zero, ctx.bank,
          ctx.scales, ctx.track, ctx.values, ctx.counts)

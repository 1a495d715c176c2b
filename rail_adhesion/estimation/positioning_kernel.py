"""The position filter's fixes as one compiled loop (the bulk feed of
:meth:`~rail_adhesion.estimation.positioning.TrainPosition.add_fixes`; docs/estimator.md §7.14).

:func:`take_fixes` runs, fix after fix, what ``TrainPosition._take_fix`` does for a fix with a
finite reading: the projection of :class:`~rail_adhesion.estimation.positioning.FixProjector`
near the filter's predicted position (or a chainage given, without a database), then the update
of :class:`~rail_adhesion.estimation.positioning.PositionFilter`, with the same operations in
the same order. Two things make that the same bits:

* numpy's 2×2 products go through BLAS, whose kernels on x86-64 round each two-term sum as one
  fused multiply–add (:func:`_fma`, in the order the kernel takes the terms: :func:`_dot`,
  :func:`_matvec`, :func:`_vecmat`, :func:`_matmul`). A BLAS that rounds otherwise gives other
  bits; ``positioning.compiled_filter_rounds_as_numpy`` checks this once per process;
* Python's ``x ** 2`` (libm's pow) and ``math.hypot`` may round an ulp away from x·x and from
  libm's hypot; both only decide a threshold (the gate, the lateral distance), so a fix that
  lies within 10⁻¹² of one is handed back (:data:`UNDECIDED`) and the caller takes it on the
  reference path.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba.core import types
from numba.extending import intrinsic

__all__ = ["FILTER_FIELDS", "UNDECIDED", "take_fixes"]

#: the filter's state as the loop carries it (float64): b, c, P row-major, the odometry of the
#: last fix used (NaN: none yet), the fixes accepted and rejected
FILTER_FIELDS = ("b", "c", "p00", "p01", "p10", "p11", "s_last", "accepted", "rejected")
_B, _C, _P00, _P01, _P10, _P11, _S_LAST, _ACCEPTED, _REJECTED = range(len(FILTER_FIELDS))

#: a fix the compiled loop does not decide (module docstring); the loop stops before it
UNDECIDED = -1
_RELATIVE_MARGIN = 1e-12  # far beyond an ulp's disagreement, far below any fix's spread

_jit = numba.njit(cache=True, nogil=True, error_model="numpy")


@intrinsic
def _fma(typingctx, a, b, c):
    """a·b + c rounded once (LLVM's fma: the instruction, or libm's correctly rounded one)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        return builder.fma(*args)

    return sig, codegen


@numba.njit(cache=True, nogil=True, inline="always")
def _dot(u0, u1, v0, v1):
    """numpy's u @ v of two 2-vectors (BLAS ddot)."""
    return _fma(u1, v1, u0 * v0)


@numba.njit(cache=True, nogil=True, inline="always")
def _matvec(m00, m01, m10, m11, v0, v1):
    """numpy's M @ v (BLAS dgemv): the second term first."""
    return _fma(m00, v0, m01 * v1), _fma(m10, v0, m11 * v1)


@numba.njit(cache=True, nogil=True, inline="always")
def _vecmat(v0, v1, m00, m01, m10, m11):
    """numpy's v @ M (BLAS dgemv, transposed)."""
    return _fma(m10, v1, m00 * v0), _fma(m11, v1, m01 * v0)


@numba.njit(cache=True, nogil=True, inline="always")
def _matmul(a00, a01, a10, a11, b00, b01, b10, b11):
    """numpy's A @ B of 2×2 matrices (BLAS dgemm)."""
    return (_fma(a01, b10, a00 * b00), _fma(a01, b11, a00 * b01),
            _fma(a11, b10, a10 * b00), _fma(a11, b11, a10 * b01))


@numba.njit(cache=True, nogil=True, inline="always")
def _near(value, threshold):
    return abs(value - threshold) <= _RELATIVE_MARGIN * abs(threshold)


@_jit
def _update(st, s, z, noise_var, gate_var, q_offset, q_scale):
    """PositionFilter.update of the state ``st`` (FILTER_FIELDS): 1 used, 0 gated out,
    UNDECIDED (``st`` untouched) when the innovation lies at the gate."""
    p00, p01, p10, p11 = st[_P00], st[_P01], st[_P10], st[_P11]
    if not math.isnan(st[_S_LAST]):
        d = abs(s - st[_S_LAST])
        p00, p01, p10, p11 = p00 + q_offset * d, p01 + 0.0 * d, p10 + 0.0 * d, p11 + q_scale * d
    innovation = z - _dot(1.0, s, st[_B], st[_C])
    r0, r1 = _vecmat(1.0, s, p00, p01, p10, p11)
    var = _dot(r0, r1, 1.0, s) + noise_var
    square, gate = innovation * innovation, gate_var * var
    if _near(square, gate):
        return UNDECIDED
    st[_P00], st[_P01], st[_P10], st[_P11], st[_S_LAST] = p00, p01, p10, p11, s
    if square > gate:
        st[_REJECTED] += 1.0
        return 0
    g0, g1 = _matvec(p00, p01, p10, p11, 1.0, s)
    k0, k1 = g0 / var, g1 / var
    st[_B], st[_C] = st[_B] + k0 * innovation, st[_C] + k1 * innovation
    a00, a01, a10, a11 = 1.0 - k0 * 1.0, 0.0 - k0 * s, 0.0 - k1 * 1.0, 1.0 - k1 * s
    m00, m01, m10, m11 = _matmul(a00, a01, a10, a11, p00, p01, p10, p11)
    n00, n01, n10, n11 = _matmul(m00, m01, m10, m11, a00, a10, a01, a11)
    st[_P00] = n00 + k0 * k0 * noise_var
    st[_P01] = n01 + k0 * k1 * noise_var
    st[_P10] = n10 + k1 * k0 * noise_var
    st[_P11] = n11 + k1 * k1 * noise_var
    st[_ACCEPTED] += 1.0
    return 1


@_jit
def _project(grid, nodes_east, nodes_north, east, north, predicted, search_m, max_lateral_m):
    """FixProjector.chainage of a fix at (east, north): (chainage, 1), (NaN, 0) for None,
    (NaN, UNDECIDED) when its lateral distance lies at ``max_lateral_m``."""
    if not (math.isfinite(east) and math.isfinite(north)):
        return math.nan, 0
    i0 = np.searchsorted(grid, predicted - search_m, side="left")
    i1 = np.searchsorted(grid, predicted + search_m, side="right")
    if i1 - i0 < 2:
        return math.nan, 0
    best, best_d2 = 0, math.inf
    for j in range(i1 - i0):  # the first nearest node, as argmin takes it (no NaN here)
        de, dn = nodes_east[i0 + j] - east, nodes_north[i0 + j] - north
        d2 = de * de + dn * dn
        if d2 < best_d2:
            best, best_d2 = j, d2
    i = i0 + min(best, i1 - i0 - 2)
    te, tn = nodes_east[i + 1] - nodes_east[i], nodes_north[i + 1] - nodes_north[i]
    step = grid[i + 1] - grid[i]
    along = ((east - nodes_east[i]) * te + (north - nodes_north[i]) * tn) / (te * te + tn * tn)
    x = grid[i] + along * step
    if x < 0.0:  # np.clip: NaN and −0 kept
        x = 0.0
    if x > grid[-1]:
        x = grid[-1]
    lateral = abs((east - nodes_east[i]) * tn - (north - nodes_north[i]) * te) / math.hypot(te, tn)
    if _near(lateral, max_lateral_m):
        return math.nan, UNDECIDED
    return (x, 1) if lateral <= max_lateral_m else (math.nan, 0)


@_jit
def take_fixes(st, odometry_m, east_m, north_m, given_m, grid, nodes_east, nodes_north,
               search_m, max_lateral_m, noise_var, gate_var, q_offset, q_scale, used, states,
               start):
    """Fixes ``start``… (finite readings, in stamp order) into the filter state ``st``: with
    a database (``grid`` not empty) each projected from (``east_m``, ``north_m``) near the
    filter's predicted position, else its chainage ``given_m`` (NaN: none). ``used[k]`` is
    set for the fixes the filter took, ``states[k]`` to (b, c, var b, cov bc, var c) after
    them. Returns the index of the first fix not decided here (:data:`UNDECIDED`), or the
    number of fixes."""
    for k in range(start, odometry_m.size):
        s = odometry_m[k]
        used[k] = False
        if grid.size:
            predicted = st[_B] + st[_C] * s
            z, found = _project(grid, nodes_east, nodes_north, east_m[k], north_m[k],
                                predicted, search_m, max_lateral_m)
            if found == UNDECIDED:
                return k
        else:
            z, found = given_m[k], not math.isnan(given_m[k])
        if not found:
            continue
        taken = _update(st, s, z, noise_var, gate_var, q_offset, q_scale)
        if taken == UNDECIDED:
            return k
        used[k] = taken == 1
        if taken == 1:
            states[k, 0], states[k, 1] = st[_B], st[_C]
            states[k, 2], states[k, 3], states[k, 4] = st[_P00], st[_P01], st[_P11]
    return odometry_m.size

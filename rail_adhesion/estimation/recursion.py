"""Compiled linear recursion x_k = A x_{k−1} + b_k over a whole record.

The constant-gain (steady-state) filters run over a recorded or simulated stream are linear
time-invariant recursions; their inputs b_k = B w_k are formed for all k at once with numpy,
which leaves only the state recursion itself sequential. That loop is compiled (numba), so a
whole run costs one small matrix–vector product per sample in machine code, over A's non-zero
entries only (the response bank's A is block-diagonal, one block per hypothesis): a skipped
term is an exact zero, so while b and x_0 are finite the sums are the dense ones bit for bit;
otherwise every term enters (0·∞ is NaN, as in the dense product).
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

from rail_adhesion.estimation.discrete import nonzero_pattern

__all__ = ["linear_recursion"]


@numba.njit(cache=True, nogil=True)
def _recursion(a, nz, select, b, x0):
    """The recursion with A's pattern ``nz`` (per matrix and row: its count of non-zero
    entries, then their columns in order)."""
    n, m = b.shape
    out = np.empty((n, m))
    x = x0.copy()
    xn = np.empty(m)
    for k in range(n):
        s = select[k]
        ak, pattern = a[s], nz[s]
        for i in range(m):
            acc = b[k, i]
            for t in range(1, pattern[i, 0] + 1):
                j = pattern[i, t]
                acc += ak[i, j] * x[j]
            xn[i] = acc
        for i in range(m):
            x[i] = xn[i]
            out[k, i] = xn[i]
    return out


def linear_recursion(a: NDArray[np.float64], b: NDArray[np.float64], x0: NDArray[np.float64],
                     select: NDArray[np.integer] | None = None) -> NDArray[np.float64]:
    """States x_1 … x_n of x_k = A x_{k−1} + b_k from x_0 (``b`` is (n, m): row k−1 is b_k).

    ``a`` is one (m, m) matrix, or a stack (p, m, m) with ``select`` (n,) choosing A for each
    step (a switched recursion, e.g. with and without a lower-rate measurement)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    x0 = np.ascontiguousarray(x0, dtype=np.float64)
    m = x0.size
    if a.ndim == 2:
        a = a[None]
    n = b.shape[0] if b.ndim == 2 else -1
    sel = (np.zeros(max(n, 0), dtype=np.int64) if select is None
           else np.ascontiguousarray(select, dtype=np.int64))
    if (a.ndim != 3 or a.shape[1:] != (m, m) or b.ndim != 2 or b.shape[1] != m
            or sel.shape != (n,) or (n and not 0 <= sel.min() <= sel.max() < a.shape[0])):
        raise ValueError(f"shapes do not match: A {a.shape}, b {b.shape}, x0 {x0.shape}, "
                         f"select {sel.shape}")
    if np.isfinite(b).all() and np.isfinite(x0).all():
        nz = np.stack([nonzero_pattern(ai) for ai in a])
    else:
        nz = np.stack([nonzero_pattern(np.ones((m, m)))] * a.shape[0])
    return _recursion(a, nz, sel, b, x0)

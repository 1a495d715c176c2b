"""The filter's constant matrices: Φ̃, Γ̃, Q̃_d per sample interval (cached), and the CARE gains.

docs/estimator.md §7.5: :class:`Discretisation` holds the exact zero-order-hold discretisation of
the
scaled model for each interval met (Van Loan Q̃_d), reused while Δt stays within
``dt_relative_tolerance`` of a cached one (A does not depend on V, so Δt is the only key);
:func:`steady_state_gains` solves the CARE for ``mode: steady_state`` (§7.5a).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import solve_continuous_are

from rail_adhesion.estimation.model import discretise

__all__ = ["Discrete", "Discretisation", "SteadyState", "nonzero_pattern", "steady_state_gains"]


def nonzero_pattern(a) -> NDArray[np.int64]:
    """Where a (rows, n) matrix is not zero, as the compiled filter reads it: row i holds its
    count of non-zero entries, then their columns in order (the rest of the row unused). The
    random-walk and Gauss–Markov rows of Φ̃ and most of each C̃ row are zero."""
    a = np.asarray(a)
    nz = np.zeros((a.shape[0], a.shape[1] + 1), dtype=np.int64)
    for i, row in enumerate(a):
        cols = np.flatnonzero(row)
        nz[i, 0] = cols.size
        nz[i, 1:1 + cols.size] = cols
    return nz


@dataclass
class Discrete:
    """Scaled Φ̃, Γ̃, Q̃_d of one interval Δt [s] (C-contiguous float64, as the kernel takes
    them) and Φ̃'s non-zero pattern (:func:`nonzero_pattern`), found once here."""

    dt_s: float
    phi: NDArray[np.float64]
    gamma: NDArray[np.float64]
    qd: NDArray[np.float64]
    nz: NDArray[np.int64] = field(init=False)

    def __post_init__(self) -> None:
        for name in ("phi", "gamma", "qd"):
            setattr(self, name, np.ascontiguousarray(getattr(self, name), dtype=np.float64))
        self.nz = nonzero_pattern(self.phi)


class Discretisation:
    """Cache of :class:`Discrete` by interval (least recently used out first)."""

    def __init__(self, a_s, b_s, gqg_s, relative_tolerance: float, cache_size: int,
                 max_step_s: float) -> None:
        self._a, self._b, self._gqg = a_s, b_s, gqg_s
        self.tol = float(relative_tolerance)
        self.size = int(cache_size)
        self.max_step_s = float(max_step_s)
        self._log_tol = math.log1p(self.tol) if self.tol else 0.0
        self._cache: OrderedDict[float, Discrete] = OrderedDict()
        self._last: Discrete | None = None
        self.evaluations = 0  # expm evaluations (cache misses), for diagnostics

    def at(self, dt_s: float) -> Discrete:
        """Φ̃, Γ̃, Q̃_d for Δt, from the cache when an entry lies within the tolerance."""
        last, tol = self._last, self.tol
        if last is not None and abs(dt_s - last.dt_s) <= tol * last.dt_s:
            return last
        key = round(math.log(dt_s) / self._log_tol) if self._log_tol else dt_s
        entry = self._cache.get(key)
        if entry is None or abs(dt_s - entry.dt_s) > tol * entry.dt_s:
            entry = Discrete(dt_s, *discretise(self._a, self._b, self._gqg, dt_s))
            self.evaluations += 1
            self._cache[key] = entry
            if len(self._cache) > self.size:
                self._cache.popitem(last=False)
        else:
            self._cache.move_to_end(key)
        self._last = entry
        return entry

    def steps(self, dt_s: float) -> tuple[int, Discrete]:
        """A predict over Δt as n equal steps of at most ``max_predict_step_s``, and the
        discretisation of one."""
        n = 1 if dt_s <= self.max_step_s else math.ceil(dt_s / self.max_step_s)
        return n, self.at(dt_s / n)


@dataclass(frozen=True)
class SteadyState:
    """CARE covariance P̃ (scaled) and, per block in ``sensors`` order, the constant gain and
    innovation variance of the sampled-data update at the block's rate."""

    p: NDArray[np.float64]
    gain: NDArray[np.float64]  # (nb, n)
    s: NDArray[np.float64]  # (nb,)


def steady_state_gains(a_s, gqg_s, c_rows, rv, rd) -> SteadyState:
    """P = solve_continuous_are(Ãᵀ, C̃ᵀ, G̃QG̃ᵀ, R_v) (§7.4, §7.5a) for the blocks' C̃ rows at
    their intensities R_v; per block k_i = P c_iᵀ/(c_i P c_iᵀ + R_d,i) with R_d = R_v/Δt_i
    (→ the Kalman–Bucy column P c_iᵀ R_v⁻¹ Δt_i for R_d ≫ c_i P c_iᵀ). Raises
    numpy.linalg.LinAlgError or ValueError without a stabilising solution."""
    p = solve_continuous_are(a_s.T, c_rows.T, gqg_s, np.diag(rv))
    p = 0.5 * (p + p.T)
    gains, ss = [], []
    for c, r in zip(c_rows, rd, strict=True):
        ph = p @ c
        s = float(c @ ph) + float(r)
        gains.append(ph / s)
        ss.append(s)
    return SteadyState(np.ascontiguousarray(p), np.ascontiguousarray(gains),
                       np.array(ss, dtype=np.float64))

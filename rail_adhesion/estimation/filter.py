"""The reference filter: the textbook sampled-data Kalman filter on filterpy (§7.5b).

``backend: filterpy`` in estimator.yaml. Each stamp is the cycle written out below, equation by
equation, on :class:`filterpy.kalman.KalmanFilter` with the model's scaled matrices; the gate,
the divergence reset and the covariance guard are booked by the same compiled rules as the fast
filter (:func:`rail_adhesion.estimation.kalman_kernel.book_applied`, ``book_refused``). The fast
filter (:mod:`rail_adhesion.estimation.kalman_kernel`) is held equal to it by
tests/test_estimator_speed_equivalence.py.

    (1)  x̃⁻ = Φ̃ x̃ + Γ̃ u                          predict, inputs held over Δt (ZOH)
    (2)  P̃⁻ = Φ̃ P̃ Φ̃ᵀ + Q̃_d                       (held at the CARE P̃ in steady_state)
    (3)  ν = (z − D u) − c̃ x̃⁻                       innovation of one scalar block
    (4)  s = c̃ P̃⁻ c̃ᵀ + R_d                         innovation variance, R_d = R_v/Δt_s
    (5)  NIS = ν²/s; refused if > gate              χ² gate (never in steady_state)
    (6)  K = P̃⁻ c̃ᵀ / s                              (the CARE gain in steady_state)
    (7)  x̃ = x̃⁻ + K ν
    (8)  P̃ = (I − K c̃) P̃⁻ (I − K c̃)ᵀ + K R_d Kᵀ    Joseph form, then symmetrised
"""

from __future__ import annotations

import math

import numpy as np
from filterpy.kalman import KalmanFilter

from rail_adhesion.estimation.kalman_kernel import (
    Blocks,
    FilterState,
    Gate,
    Predict,
    Readings,
    book_applied,
    book_refused,
)

__all__ = ["ReferenceFilter"]


class ReferenceFilter(FilterState):
    """The per-stamp cycle of the module docstring; same interface as the fast filter."""

    def __init__(self, n: int, gate: Gate, blocks: Blocks) -> None:
        super().__init__(n, gate, blocks)
        self._kf = KalmanFilter(dim_x=n, dim_z=1, dim_u=3)

    def stamp(self, step: Predict, readings: Readings) -> None:
        for _ in range(step.steps):
            self._predict(step)
        if readings.pseudo_row >= 0:
            self._update(readings.pseudo_row, readings.z_pseudo)
        for j, b in enumerate(readings.rows.tolist()):
            readings.nu[j], readings.nis[j], readings.applied[j] = self._update(
                b, float(readings.z[j]))

    def _predict(self, step: Predict) -> None:
        if self.gate.steady:
            self.x = step.phi @ self.x + step.gamma @ step.u  # (1)
            return
        kf = self._kf
        kf.x, kf.P = self.x.reshape(-1, 1).copy(), self.p.copy()
        kf.predict(u=step.u.reshape(-1, 1), B=step.gamma, F=step.phi, Q=step.qd)  # (1), (2)
        self.x = np.ascontiguousarray(kf.x[:, 0])
        self.p = np.ascontiguousarray(kf.P)

    def _update(self, b: int, z: float) -> tuple[float, float, bool]:
        """Block ``b`` with reading z − D u; (ν, NIS, applied), booked."""
        gate, blocks = self.gate, self.blocks
        h, r = blocks.c[b], float(blocks.r[b])
        nu = z - float(h @ self.x)  # (3)
        s = float(blocks.s[b]) if gate.steady else float(h @ self.p @ h) + r  # (4)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            nis = nu * nu / s if s > 0.0 else math.nan  # (5)
        gated = gate.gate_on and not gate.steady and not self.released[b]
        if not (math.isfinite(nis) and s > 0.0) or (gated and nis > gate.threshold):
            return self._refuse(b, nu)
        x_prior, p_prior = self.x.copy(), self.p.copy()
        if gate.steady:
            self.x = self.x + blocks.gain[b] * nu  # (6), (7)
        else:
            kf = self._kf
            kf.x, kf.P = self.x.reshape(-1, 1).copy(), self.p.copy()
            kf.update(np.array([[z]]), R=np.array([[r]]), H=h.reshape(1, -1))  # (6)–(8)
            nu = float(kf.y[0, 0])
            self.x = np.ascontiguousarray(kf.x[:, 0])
            self.p = np.ascontiguousarray(0.5 * (kf.P + kf.P.T))
        if not np.all(np.isfinite(self.x)):  # a huge finite reading overflowed: undo, refuse
            self.x, self.p = x_prior, p_prior
            return self._refuse(b, nu)
        book_applied(self.state(), gate, b, nis)
        return nu, nis, True

    def _refuse(self, b: int, nu: float) -> tuple[float, float, bool]:
        book_refused(self.state(), self.gate, b)
        return (nu if math.isfinite(nu) else 0.0), 0.0, False

"""The one track look-up of the estimator: κ, θ_c and dκ/dx at a chainage, and the inputs.

:class:`TrackLookup` reads a piecewise-linear :class:`rail_adhesion.physics.track.Track` from a
table of its sections — one chainage at a time (the per-stamp path, with :mod:`bisect`) or over
a whole run (the batch, with numpy) — with the arithmetic of ``Track`` (clip to the route,
section by breakpoint, value = start + slope × distance), so all three give the same numbers;
:meth:`TrackLookup.of` checks that on the breakpoints and mid-points. Any other track object
is asked through its own ``curvature``, ``cant_rad`` and ``curvature_gradient``.
"""

from __future__ import annotations

import bisect
import itertools

import numpy as np
from numpy.typing import NDArray

from rail_adhesion.estimation.records import TrackInputs

__all__ = ["TrackInputSource", "TrackLookup"]


class TrackLookup:
    """κ [1/m], θ_c [rad], dκ/dx [1/m²] (0 off the route) of a piecewise-linear track."""

    def __init__(self, breakpoints_m, k0, dk, t0, dt) -> None:
        # (breakpoints, κ at each section start, dκ/dx, θ_c at each start, dθ_c/dx)
        self.arrays = tuple(np.ascontiguousarray(a, dtype=np.float64)
                            for a in (breakpoints_m, k0, dk, t0, dt))
        self._lists = tuple(a.tolist() for a in self.arrays)
        self._inner = self._lists[0][1:-1]
        self.length_m = self._lists[0][-1]

    @classmethod
    def of(cls, track) -> TrackLookup | None:
        """The look-up of ``track``, or None if it is not a piecewise-linear track (or the
        table does not reproduce it exactly)."""
        need = ("breakpoints_m", "curvature", "cant_rad", "curvature_gradient", "cant_gradient")
        if track is None or not all(hasattr(track, a) for a in need):
            return None
        try:
            bp = [float(b) for b in np.asarray(track.breakpoints_m, float)]
            if len(bp) < 2 or any(b1 <= b0 for b0, b1 in itertools.pairwise(bp)):
                return None
            mids = [0.5 * (b0 + b1) for b0, b1 in itertools.pairwise(bp)]
            table = cls(bp, [float(track.curvature(b)) for b in bp[:-1]],
                        [float(track.curvature_gradient(m)) for m in mids],
                        [float(track.cant_rad(b)) for b in bp[:-1]],
                        [float(track.cant_gradient(m)) for m in mids])
            probes = [*bp, *mids, bp[0] - 1.0, bp[-1] + 1.0,
                      *(b0 + 0.3 * (b1 - b0) for b0, b1 in itertools.pairwise(bp))]
            for x in probes:
                if table.lookup(x) != (float(track.curvature(x)), float(track.cant_rad(x)),
                                       float(track.curvature_gradient(x))):
                    return None
        except (TypeError, ValueError, IndexError):
            return None
        return table

    def lookup(self, x: float) -> tuple[float, float, float]:
        """(κ, θ_c, dκ/dx) at chainage x."""
        bp, k0, dk, t0, dt = self._lists
        length = self.length_m
        xc = 0.0 if x < 0.0 else (length if x > length else x)
        i = bisect.bisect_right(self._inner, xc)
        d = xc - bp[i]
        grad = dk[i] if 0.0 <= x <= length else 0.0
        return k0[i] + dk[i] * d, t0[i] + dt[i] * d, grad

    def lookup_many(self, x: NDArray) -> tuple[NDArray, NDArray, NDArray]:
        """:meth:`lookup` over an array of chainages."""
        bp, k0, dk, t0, dt = self.arrays
        xc = np.clip(x, 0.0, self.length_m)
        i = np.searchsorted(bp[1:-1], xc, side="right")
        d = xc - bp[i]
        inside = (x >= 0.0) & (x <= self.length_m)
        return k0[i] + dk[i] * d, t0[i] + dt[i] * d, np.where(inside, dk[i], 0.0)


class TrackInputSource:
    """The estimator's known inputs (§7.2) along a track: straight without a track or with
    ``use_curve_inputs`` off (κ = θ_c = dκ/dx = 0)."""

    def __init__(self, track, use_curve_inputs: bool, gravity_mps2: float) -> None:
        self.track = track if use_curve_inputs else None
        self.table = TrackLookup.of(self.track)
        self.gravity_mps2 = float(gravity_mps2)

    def _geometry(self, x):
        if self.table is not None:
            return self.table.lookup(float(x))
        tr = self.track
        return float(tr.curvature(x)), float(tr.cant_rad(x)), float(tr.curvature_gradient(x))

    def at(self, chainage_m: float, speed_mps: float, accel_mps2: float = 0.0) -> TrackInputs:
        """Inputs at one chainage (:meth:`TrackInputs.from_track`)."""
        if self.track is None:
            return TrackInputs.straight(speed_mps)
        if self.table is not None:
            kappa, cant, grad = self.table.lookup(float(chainage_m))
        else:
            kappa, cant, grad = self._geometry(chainage_m)
        return TrackInputs.from_track(kappa, cant, grad, speed_mps, accel_mps2,
                                      self.gravity_mps2)

    def over(self, chainage_m: NDArray, speed_mps: NDArray) -> tuple[NDArray, ...]:
        """(a_nc, Vκ, d(Vκ)/dt, κ, θ_c) over arrays, no acceleration: the arithmetic of
        :meth:`TrackInputs.from_track`."""
        if self.track is None:
            zero = np.zeros_like(chainage_m)
            return zero, zero, zero, zero, zero
        if self.table is not None:
            kappa, cant, grad = self.table.lookup_many(chainage_m)
        else:
            tr = self.track
            kappa, cant, grad = (np.asarray(f(chainage_m), float) for f in (
                tr.curvature, tr.cant_rad, tr.curvature_gradient))
        v = speed_mps
        return (v * v * kappa - self.gravity_mps2 * cant, v * kappa,
                v * v * grad + 0.0 * kappa, kappa, cant)

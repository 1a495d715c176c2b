"""Straight-track auto-zero of sensor offsets (docs/estimator.md §7.3 mode (i), docs/physics.md
§5.3, docs/physics.md §4.2).

A constant offset δψ on the yaw deflection is unobservable in the §7.2 model: M_z ≈ (k_ψ+K_gψ)ψ,
so it reads directly as δM_z = (k_ψ + K_gψ)·δψ (mode (i) of §7.3; 1.45e7 N m/rad, i.e. a 5 % error
on a ≈3.3 kN m curving moment for |δψ| ≈ 1e-5 rad). Offsets on the lateral deflection
(δF_y ≈ k_y·δ), the accelerometers (δF_y ≈ m·δ) and the gyro are equally hard to separate from
the forces. They must be removed by calibration.

Assumption. On straight track well away from curves and transitions (the track database says
κ = θ_c = 0 over [x − margin, x + margin]) the true means of the body-mounted readings are ≈ 0:

* gyro ψ̇ and the accelerometers' ÿ, ÿ_s average to zero (derivatives of bounded motions);
* a_nc = 0, so the suspension carries no steady lateral load: mean(y − y_s) ≈ 0;
* the wheelset follows the zero-mean alignment irregularity (§5.3), y ≈ y_t, ψ ≈ y_t′
  (§10 #24), so mean(ψ) ≈ [y_t(x1) − y_t(x0)]/L and mean(gφ) = g(dφ/dy)·mean(y).

Each sensor's offset is therefore estimated as the running distance-weighted mean of its raw
reading over the calibration zones seen so far (weight V·Δt; optional exponential forgetting
over ``memory_length_m``), and subtracted from every reading, in and out of the zones (frozen
outside them). Residual error: the irregularity response averaged over the calibration length
L, dominated for the yaw deflection by Δy_t/L (a few mm over a few hundred metres, i.e. a few
µrad), plus the white noise σ/sqrt(n). The estimate is flagged ``calibrated`` once every zeroed
sensor has been averaged over ``min_length_m``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["CALIBRATABLE_SENSORS", "CalibrationConfig", "OffsetCalibrator", "calibration_zones"]

#: Readings whose true mean on straight track is ≈ 0 (module docstring).
CALIBRATABLE_SENSORS: tuple[str, ...] = (
    "wheelset_gyro",
    "wheelset_accelerometer",
    "bogie_accelerometer",
    "suspension_lateral_deflection",
    "suspension_yaw_deflection",
)


@dataclass(frozen=True)
class CalibrationConfig:
    """``calibration`` block of ``estimator.yaml`` (units there)."""

    enabled: bool = True
    margin_m: float = 50.0
    min_length_m: float = 500.0
    memory_length_m: float = 0.0  # 0 = no forgetting (cumulative mean)
    max_gap_s: float = 0.05  # a longer gap between two readings of a sensor adds no weight
    sensors: tuple[str, ...] = CALIBRATABLE_SENSORS


def calibration_zones(track, margin_m: float) -> np.ndarray:
    """Chainage intervals (k, 2) of straight track at least ``margin_m`` from any curve or
    transition (κ = θ_c = 0 over the whole interval ± margin). The start of the route also gets
    the margin (start-up transient of the vehicle and the filter); its end needs none. Needs
    ``track.sections`` and ``track.breakpoints_m`` (:class:`rail_adhesion.physics.track.Track`); any
    other track object gives no zone."""
    sections = getattr(track, "sections", None)
    # a gridded track (track_matching.GridTrack) has sections coarser than its grid
    bp = getattr(track, "section_breakpoints_m", getattr(track, "breakpoints_m", None))
    if sections is None or bp is None:
        return np.zeros((0, 2))
    zones = []
    n = len(sections)
    for i, s in enumerate(sections):
        if s.kind != "straight":
            continue
        lo = float(bp[i]) + (margin_m if i == 0 or sections[i - 1].kind != "straight" else 0.0)
        hi = float(bp[i + 1]) - (margin_m if i + 1 < n and sections[i + 1].kind != "straight"
                                 else 0.0)
        if zones and abs(zones[-1][1] - float(bp[i])) < 1e-9 and i > 0 and lo == float(bp[i]):
            zones[-1][1] = hi  # consecutive straights merge
        elif hi > lo:
            zones.append([lo, hi])
    out = np.array([z for z in zones if z[1] > z[0]], dtype=float)
    return out.reshape(-1, 2)


class OffsetCalibrator:
    """Running distance-weighted mean of each zeroed sensor inside the calibration zones.

    Use :meth:`correct` on every raw reading: it returns the reading minus the current offset,
    then (inside a zone) adds the raw reading to the mean. Offsets are frozen outside the zones.
    """

    def __init__(self, config: CalibrationConfig, track, sensors: Iterable[str]) -> None:
        self.config = config
        wanted = set(config.sensors)
        self.sensors = tuple(s for s in sensors if s in wanted) if config.enabled else ()
        self.zones = (calibration_zones(track, config.margin_m) if config.enabled
                      else np.zeros((0, 2)))
        # the zones' (lower, upper) bounds as contiguous rows
        self.zone_bounds = np.ascontiguousarray(self.zones.T, dtype=np.float64)
        self.zones_lo, self.zones_hi = self.zone_bounds
        self.decay_per_m = 1.0 / config.memory_length_m if config.memory_length_m > 0 else 0.0
        self.max_gap_s = float(config.max_gap_s)
        self.index = {name: i for i, name in enumerate(self.sensors)}  # sensor → state index
        from rail_adhesion.estimation import (  # deferred: numba
            stamp_kernel,  # numba: imported with the first calibrator
        )

        self._kernel = stamp_kernel
        self.reset()

    def reset(self) -> None:
        # per zeroed sensor (self.sensors order), one table that the compiled auto-zero
        # (rail_adhesion.estimation.stamp_kernel.auto_zero) updates in place: running weighted
        # sum, weight, averaged length, time of the last reading (NaN: none yet), offset
        self.table = np.zeros((5, len(self.sensors)))
        self._sum, self._weight, self._length, self._last_t, self._offsets = self.table
        self._last_t[:] = np.nan
        self.zone_hint = np.zeros(1, dtype=np.int64)  # the zone found last, tried first

    @property
    def offsets(self) -> dict[str, float]:
        """Current offset of each zeroed sensor (sensor units)."""
        return dict(zip(self.sensors, self._offsets.tolist(), strict=True))

    def in_zone(self, chainage_m: float) -> bool:
        """Whether the chainage lies in a calibration zone."""
        return self._kernel.in_zone(self.zones_lo, self.zones_hi, self.zone_hint,
                                    float(chainage_m))

    def correct(self, name: str, z: float, t_s: float, chainage_m: float,
                speed_mps: float, in_zone: bool | None = None) -> float:
        """Offset-corrected reading (offset from the readings before this one)
        (:func:`rail_adhesion.estimation.stamp_kernel.auto_zero`)."""
        i = self.index.get(name)
        if i is None:
            return z
        if in_zone is None:
            in_zone = self.in_zone(chainage_m)
        return self._kernel.auto_zero(i, float(z), float(t_s), float(speed_mps), bool(in_zone),
                                      self.max_gap_s, self.decay_per_m,
                                      self._sum, self._weight, self._length, self._last_t,
                                      self._offsets)

    def correct_run(self, names: Sequence[str], z, t_s, chainage_m, speed_mps):
        """:meth:`correct` of every ``names`` reading at every sample of a run, vectorised;
        ``z`` is (len(names), n). Returns (corrected (m, n), calibrated after each sample (n,),
        offsets after each sample (m, n)) and leaves the calibrator in the state the
        per-sample calls would.

        The running sums are cumulative sums (the same additions in the same order, hence
        the same numbers), from a reset calibrator or going on from one whose zeroed sensors
        were all last read at one time (a run in parts); with a forgetting length
        (``memory_length_m`` > 0) or any other history it runs :meth:`correct` sample by
        sample."""
        z = np.array(z, dtype=np.float64)
        t = np.asarray(t_s, dtype=np.float64)
        xc = np.asarray(chainage_m, dtype=np.float64)
        v = np.asarray(speed_mps, dtype=np.float64)
        n = t.size
        fresh = bool(np.isnan(self._last_t).all() and not self._weight.any())
        t_prev = float(self._last_t[0]) if self._last_t.size else math.nan
        resume = (not fresh and math.isfinite(t_prev) and bool((self._last_t == t_prev).all())
                  and all(s in names for s in self.sensors))
        if self.decay_per_m or not (fresh or resume):
            return self._correct_each(names, z, t, xc, v)
        offsets = np.zeros_like(z)
        calibrated = np.zeros(n, dtype=bool)
        lo, hi = self.zones_lo, self.zones_hi
        zone = np.zeros(n, dtype=bool)
        if lo.size:
            j = np.searchsorted(lo, xc, side="right") - 1
            zone = (j >= 0) & (xc <= hi[np.maximum(j, 0)]) & np.isfinite(xc)
        dt = np.diff(np.concatenate([[t_prev if resume else np.nan], t]))
        use = zone & (dt > 0.0) & (dt <= self.config.max_gap_s)   # NaN (first sample) → False
        w = np.where(use, np.abs(v) * np.where(use, dt, 0.0), 0.0)
        lengths = []
        for i, s in enumerate(names):
            j = self.index.get(s)
            if j is None:
                offsets[i] = 0.0
                continue
            raw = z[i].copy()
            terms = np.where(use, w * raw, 0.0)
            if resume:  # the running sums go on: the same additions in the same order
                total = np.cumsum(np.concatenate([[self._sum[j]], terms]))[1:]
                weight = np.cumsum(np.concatenate([[self._weight[j]], w]))[1:]
            else:
                total, weight = np.cumsum(terms), np.cumsum(w)
            seen = weight > 0.0
            after = np.where(seen, total / np.where(seen, weight, 1.0), 0.0)
            before = np.concatenate([[self._offsets[j]], after[:-1]])
            z[i] = raw - before
            offsets[i] = after
            self._sum[j], self._weight[j], self._length[j] = total[-1], weight[-1], weight[-1]
            self._offsets[j] = after[-1]
            self._last_t[j] = t[-1]
            lengths.append(weight)
        if lengths and self.sensors and all(s in names for s in self.sensors):
            calibrated = np.min(lengths, axis=0) >= self.config.min_length_m
        elif self.sensors:  # a zeroed sensor with no reading here never averages
            calibrated[:] = False
        return z, calibrated, offsets

    def _correct_each(self, names, z, t, xc, v):
        """:meth:`correct_run` sample by sample (:meth:`correct`)."""
        offsets = np.zeros_like(z)
        calibrated = np.zeros(t.size, dtype=bool)
        for k in range(t.size):
            zone = self.in_zone(float(xc[k]))
            for i, s in enumerate(names):
                z[i, k] = self.correct(s, float(z[i, k]), float(t[k]), float(xc[k]),
                                       float(v[k]), zone)
                j = self.index.get(s)
                offsets[i, k] = self._offsets[j] if j is not None else 0.0
            calibrated[k] = self.calibrated
        return z, calibrated, offsets

    @property
    def averaged_length_m(self) -> float:
        """Shortest averaging length over the zeroed sensors [m] (0 without any)."""
        return float(self._length.min()) if self._length.size else 0.0

    @property
    def calibrated(self) -> bool:
        """Every zeroed sensor averaged over at least ``min_length_m``."""
        return self.calibrated_at(self.averaged_length_m)

    def calibrated_at(self, averaged_length_m: float) -> bool:
        """:attr:`calibrated` for a given :attr:`averaged_length_m` (the compiled stamp
        reports it)."""
        return bool(self.sensors) and averaged_length_m >= self.config.min_length_m

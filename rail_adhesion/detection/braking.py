"""Adhesion evidence from traction and braking (docs/detection.md §8.6): the longitudinal creep
curve and the wheel-slide protection, per window, beside the lateral channel.

Per sample the estimator's longitudinal channel (estimation/longitudinal.py) gives the creep
force F̂_x = m_t â + R(V̂), the common creepage ξ̂ and the control system's demand F_d with the WSP
state. A sample counts when |F_d| ≥ ``braking_min_demand_n`` and V̂ ≥ ``braking_min_speed_mps``;
its force and creepage are taken in the direction of the demand (f = F̂_x sign F_d, carried
force > 0; ξ = −ξ̂ sign F_d, > 0). Per chainage bin the sums of f, ξ, V̂, the WSP samples and
the counts are kept (stream and batch: the same additions in the same order).

A window whose counted samples are at least ``braking_min_fraction`` of its longitudinal ones
gives, per preset c (the vehicle's contact: Polach law of physics.md §2.1 at longitudinal
creepage ξ with each coned wheel's spin sin δ0/r0 beside it and the friction limit of §2.5
when the vehicle file has them, wheel load Q = W/2; on Low and Very Low the spin takes most of
the limit, physics.md §4.6 "Sliding force"):

    f_w = f̄/2 (per wheel),  F_c = F_c(ξ̄, V̄)
    σ² = σ_f² + (ρ F_c)² + (F_c′ σ_ξ)²       (force noise, contact-law error, creepage error)
    σ_ξ² = σ_s² + (σ_v / V̄)²                 (tachometer noise; reference-speed error over V)
    ln L_c = −½ ((f_w − F_c)/σ)²

which is the slope of the creep curve where the brake holds (F_c on the rising branch: Low's
is 0.1–0.2 of Dry's with the spin, 0.3–0.4 without) and its saturation where the wheel
slides (ξ̄ past the peak: F_c is the preset's sliding force, Low ≈ 3 × Very Low, Dry and Wet
many times more). Dry and Wet differ
only as the force nears Wet's μ0 Q (§8.3): at 1.2 m/s² their creepages differ by 5 %, at
0.6 m/s² by 1 %, so they stay tied in service braking unless the creepage is measured better.
WSP activity in a window multiplies by ``braking_wsp_factor`` the presets that would carry the
demand, max F_c ≥ (1 + ``braking_wsp_margin``) |F_d|/2, without sliding; the sliding force
itself splits Low from Very Low (with the spin sharing the limit it is the simulated one,
0.022 Q against 0.0067 Q; the pure-longitudinal curve gave 0.05 Q where the slide gave 0.023 Q,
so that split used to be left to the lateral channel).
Each preset's penalty is bounded by ``braking_max_penalty`` below the best one (an unmodelled
effect must not outvote every other channel).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from rail_adhesion.detection.settings import DetectorConfig
from rail_adhesion.physics.contact import CONDITIONS, AdhesionPreset, wheel_creep_forces

__all__ = ["BRAKING_FIELDS", "BrakingEvidence", "braking_bin_sums"]

#: the sums kept per bin: longitudinal samples, counted samples, Σf, Σξ, ΣV, WSP samples, Σ|F_d|
BRAKING_FIELDS = ("n_all", "n", "f", "s", "v", "n_wsp", "d")
_CREEPAGE_STEP = 1e-6  # finite-difference step of F_c′


def _counted(cfg: DetectorConfig, force_n: float, creepage: float, speed_mps: float,
             demand_n: float) -> bool:
    return (abs(demand_n) >= cfg.braking_min_demand_n and speed_mps >= cfg.braking_min_speed_mps
            and math.isfinite(force_n) and math.isfinite(creepage))


class BrakingEvidence:
    """Bins of the longitudinal channel and the per-window evidence (module docstring)."""

    def __init__(self, config: DetectorConfig, vehicle,
                 presets: Mapping[str, AdhesionPreset]) -> None:
        self.config = config
        self.presets = [presets[c] for c in CONDITIONS]
        self.patch = vehicle.patch
        self.wheel_load_n = 0.5 * float(vehicle.axle_load_n)
        # the vehicle's contact (physics.md §2.5, §4.6 "Sliding force"): each coned wheel spins
        # at ∓sin δ0/r0 and the spin shares the friction limit (|F_x| is the same either sign)
        self.spin_method = vehicle.spin_method
        self.limit_to_friction = bool(vehicle.limit_to_friction)
        self.spin_per_m = (0.0 if vehicle.spin_method == "none" else
                           math.sin(vehicle.contact_angle_rad) / vehicle.rolling_radius_m)
        self._bins: dict[int, list[float]] = {}
        self._max_cache: dict[float, np.ndarray] = {}

    # -- bins ------------------------------------------------------------------------------
    def add(self, bin_index: int, longitudinal) -> None:
        """One sample (a LongitudinalOutput or its 6 numbers) into bin ``bin_index``."""
        _, _, force, creepage, demand, wsp = (float(v) for v in longitudinal)
        speed = float(longitudinal[0])
        if not math.isfinite(speed):
            return
        b = self._bins.get(bin_index)
        if b is None:
            b = self._bins[bin_index] = [0.0] * len(BRAKING_FIELDS)
        b[0] += 1.0
        if _counted(self.config, force, creepage, speed, demand):
            sign = 1.0 if demand > 0.0 else -1.0
            b[1] += 1.0
            b[2] += force * sign
            b[3] += -creepage * sign
            b[4] += speed
            b[5] += 1.0 if wsp != 0.0 else 0.0
            b[6] += abs(demand)

    def extend(self, index: np.ndarray, sums: np.ndarray) -> None:
        """Bins of the batch path (:func:`braking_bin_sums`), after every bin held."""
        for k, row in zip(index.tolist(), sums.tolist(), strict=True):
            self._bins[k] = row

    def drop_before(self, lo: int) -> None:
        for k in [k for k in self._bins if k < lo]:
            del self._bins[k]

    # -- evidence --------------------------------------------------------------------------
    def _sums(self, start: int, end: int) -> list[float]:
        tot = [0.0] * len(BRAKING_FIELDS)
        for k in range(start, end):
            b = self._bins.get(k)
            if b is not None:
                tot = [x + y for x, y in zip(tot, b, strict=True)]
        return tot

    def _used(self, tot: list[float]) -> bool:
        n_all, n = tot[0], tot[1]
        return (self.config.braking_evidence and n > 0.0
                and n >= self.config.braking_min_fraction * n_all)

    def loglik(self, start: int, end: int) -> np.ndarray | None:
        """Per-class log-likelihood of bins [start, end), or None (too little braking)."""
        tot = self._sums(start, end)
        if not self._used(tot):
            return None
        _, n, f, s, v, n_wsp, d = tot
        return self.window_loglik(0.5 * f / n, s / n, v / n, n_wsp / n, 0.5 * d / n)

    def slide(self, start: int, end: int) -> bool:
        """Whether bins [start, end) give braking evidence in which the WSP acted: the window's
        Low / Very Low split is then the sliding force's (the event's call, events.py)."""
        tot = self._sums(start, end)
        return self._used(tot) and tot[5] > 0.0

    def window_loglik(self, wheel_force_n: float, creepage: float, speed_mps: float,
                      wsp_fraction: float, demand_wheel_n: float | None = None) -> np.ndarray:
        """ln L per class of a window's mean per-wheel force, creepage, speed and WSP share
        (``demand_wheel_n``: the demand per wheel the WSP test uses; default the force)."""
        cfg = self.config
        s = max(creepage, 0.0)
        f_c = np.array([self._force(p, s, speed_mps) for p in self.presets])
        slope = np.array([(self._force(p, s + _CREEPAGE_STEP, speed_mps) - f_c[i])
                          / _CREEPAGE_STEP for i, p in enumerate(self.presets)])
        creepage_var = (cfg.braking_creepage_std ** 2
                        + (cfg.braking_speed_error_mps / max(speed_mps, 1e-3)) ** 2)
        var = (cfg.braking_force_std_n ** 2 + (cfg.braking_force_model_std * f_c) ** 2
               + slope * slope * creepage_var)
        ll = -0.5 * (wheel_force_n - f_c) ** 2 / var
        if wsp_fraction > 0.0:
            demand = wheel_force_n if demand_wheel_n is None else demand_wheel_n
            carries = self.max_force(speed_mps) >= (1.0 + cfg.braking_wsp_margin) * demand
            ll = ll + np.where(carries, math.log(cfg.braking_wsp_factor), 0.0)
        return np.maximum(ll, ll.max() - cfg.braking_max_penalty)

    def _wheel_force_x(self, preset: AdhesionPreset, creepage, speed_mps: float):
        """−F_x per wheel at longitudinal creepage ξ (s_y = 0) with the conicity spin."""
        fx, _, _ = wheel_creep_forces(creepage, 0.0 * creepage, self.spin_per_m,
                                      self.wheel_load_n, speed_mps, preset, self.patch,
                                      self.spin_method, self.limit_to_friction)
        return -fx

    def _force(self, preset: AdhesionPreset, creepage: float, speed_mps: float) -> float:
        return float(self._wheel_force_x(preset, creepage, speed_mps))

    def max_force(self, speed_mps: float) -> np.ndarray:
        """The peak of each preset's longitudinal creep curve per wheel at this speed."""
        key = round(speed_mps, 0)
        if key not in self._max_cache:
            s = np.geomspace(1e-5, 0.2, 400)
            self._max_cache[key] = np.array([
                float(np.max(self._wheel_force_x(p, s, key))) for p in self.presets])
        return self._max_cache[key]


def braking_bin_sums(config: DetectorConfig, bin_index: np.ndarray, longitudinal: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """The batch path's bins: (bin ids, (bins, 6) sums of :data:`BRAKING_FIELDS`) over the
    samples' bin ids (non-decreasing) and their (n, 6) longitudinal rows — the additions of
    :meth:`BrakingEvidence.add`, in the same order."""
    lon = np.asarray(longitudinal, float).reshape(-1, 6)
    speed, force, creepage, demand, wsp = lon[:, 0], lon[:, 2], lon[:, 3], lon[:, 4], lon[:, 5]
    ok = np.isfinite(speed)
    idx = np.asarray(bin_index)[ok]
    if idx.size == 0:
        return np.zeros(0, int), np.zeros((0, len(BRAKING_FIELDS)))
    uniq, inv = np.unique(idx, return_inverse=True)
    speed, force, creepage, demand, wsp = (a[ok] for a in (speed, force, creepage, demand, wsp))
    counted = ((np.abs(demand) >= config.braking_min_demand_n)
               & (speed >= config.braking_min_speed_mps)
               & np.isfinite(force) & np.isfinite(creepage))
    sign = np.where(demand > 0.0, 1.0, -1.0)

    def sums(w):
        return np.bincount(inv, weights=np.where(counted, w, 0.0), minlength=uniq.size)

    out = np.column_stack([
        np.bincount(inv, minlength=uniq.size).astype(float), sums(np.ones(idx.size)),
        sums(force * sign), sums(-creepage * sign), sums(speed),
        sums((wsp != 0.0).astype(float)), sums(np.abs(demand))])
    return uniq.astype(int), out

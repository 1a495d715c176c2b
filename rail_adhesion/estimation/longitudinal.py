"""The longitudinal creep force and creepage from the axle tachometer and the reference speed
(docs/physics.md §4.6).

What a train knows: the reference ground speed V_m (GNSS Doppler or radar, not from the wheels),
the tachometer's ω_m and the nominal vehicle (m_t, r0, Davis resistance). A two-state Kalman
filter (speed and acceleration, the acceleration a random walk of spectral density q_a) smooths
V_m; then

    F̂_x = m_t â + R(V̂)                    (the rails' force that the speed change needs, §4.6)
    ξ̂  = (V̂ − r0 ω_m) / max(V̂, V_min)      (the common longitudinal creepage)

Below ``min_speed_mps`` nothing is estimated (NaN): the creepage is undefined at standstill.

:class:`LongitudinalChannel` is what the pipeline runs (the estimator stage, every engine): the
estimator above per stamp, with the control system's demand and WSP state passed on, the
reference-speed bias learnt while coasting or cruising (|demand| below ``coast_max_demand_n``,
where the creepage is the linear Kalker one of the demand, ξ = −F_d/(2 f11), Dry and Wet alike:
b̂ is the running mean of V_m − r0 ω_m + V̂ F_d/(2 f11) there, and ξ̂ uses V̂ − b̂; ξ̂ is
NaN until ``calibration_min_s`` of coasting have been averaged: an uncalibrated bias of
0.02 m/s is 4·10⁻³ of creepage at 5 m/s, six times a service brake's on Dry), a restart on a
time gap, and a stamp whose readings are not finite skipped (NaN out).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from rail_adhesion.physics.vehicle import Vehicle

__all__ = [
    "NAN_OUTPUT",
    "LongitudinalChannel",
    "LongitudinalEstimate",
    "LongitudinalEstimator",
    "LongitudinalOutput",
]


class LongitudinalEstimate(NamedTuple):
    speed_mps: float
    accel_mps2: float
    force_n: float          # F_xL + F_xR, on the wheelset
    creepage: float         # ξ


class LongitudinalEstimator:
    """Per-sample estimate of F_x and ξ (module docstring)."""

    def __init__(self, vehicle: Vehicle, speed_variance: float, dt_s: float,
                 accel_noise_density: float = 0.1) -> None:
        if not (speed_variance > 0 and dt_s > 0 and accel_noise_density > 0):
            raise ValueError("speed_variance, dt_s and accel_noise_density must be > 0")
        self.vehicle = vehicle
        self.lon = vehicle.longitudinal
        self.m_t = vehicle.wheelset_mass_kg + vehicle.suspended_mass_kg
        self.r0 = vehicle.rolling_radius_m
        self.dt = float(dt_s)
        self.r = float(speed_variance)
        q, dt = float(accel_noise_density), self.dt
        self.phi = np.array([[1.0, dt], [0.0, 1.0]])
        # white acceleration rate of density q: the discretised covariance
        self.q = q * np.array([[dt**3 / 3.0, dt**2 / 2.0], [dt**2 / 2.0, dt]])
        self.x: np.ndarray | None = None
        self.p = np.diag([self.r, 1.0])

    def _resistance(self, v: float) -> float:
        lon = self.lon
        return (lon.davis_a_n + lon.davis_b_nspm * v + lon.davis_c_ns2pm2 * v * v) * min(
            1.0, max(v, 0.0) / lon.min_speed_mps)

    def update(self, speed_mps: float, angular_velocity_radps: float) -> LongitudinalEstimate:
        """One sample: the reference speed and the tachometer reading."""
        if self.x is None:
            self.x = np.array([float(speed_mps), 0.0])
        else:
            self.x = self.phi @ self.x
            self.p = self.phi @ self.p @ self.phi.T + self.q
            s = self.p[0, 0] + self.r
            k = self.p[:, 0] / s
            self.x = self.x + k * (float(speed_mps) - self.x[0])
            self.p = self.p - np.outer(k, self.p[0, :])
        v, a = float(self.x[0]), float(self.x[1])
        if v < self.lon.min_speed_mps:
            return LongitudinalEstimate(v, a, math.nan, math.nan)
        force = self.m_t * a + self._resistance(v)
        return LongitudinalEstimate(v, a, force, (v - self.r0 * angular_velocity_radps) / v)


class LongitudinalOutput(NamedTuple):
    """The longitudinal channel of one stamp (the CreepForceEstimate message's fields)."""

    speed_mps: float        # V̂ − b̂
    accel_mps2: float
    force_n: float          # F̂_x = F_xL + F_xR
    creepage: float         # ξ̂ with the learnt reference-speed bias removed
    demand_force_n: float   # the control system's demand at the rails (traction +, brake −)
    wsp_active: bool


NAN_OUTPUT = LongitudinalOutput(math.nan, math.nan, math.nan, math.nan, math.nan, False)


class LongitudinalChannel:
    """The longitudinal estimate of the pipeline (module docstring): one :meth:`update` per
    stamp with the tachometer, the reference speed and the demand of that stamp."""

    def __init__(self, vehicle: Vehicle, speed_variance: float, dt_s: float,
                 accel_noise_density: float = 0.1, coast_max_demand_n: float = 2500.0,
                 max_gap_s: float = 0.5, calibration_min_s: float = 2.0) -> None:
        self._make = lambda: LongitudinalEstimator(vehicle, speed_variance, dt_s,
                                                   accel_noise_density)
        self.estimator = self._make()
        self.r0 = vehicle.rolling_radius_m
        self.creep_per_n = 0.5 / float(vehicle.patch.f11_n)  # linear Kalker: ξ per N of F_x
        self.coast_max_demand_n = float(coast_max_demand_n)
        self.max_gap_ns = int(max_gap_s * 1e9)
        self.calibration_min_samples = max(1, round(calibration_min_s / dt_s))
        self._last_ns: int | None = None
        self._bias_sum = 0.0   # Σ (V_m − r0 ω_m) over coasting stamps (kept across restarts)
        self._bias_n = 0
        self.restarts = 0
        self.skipped = 0

    @property
    def bias_mps(self) -> float:
        """The learnt reference-speed bias b̂ (0 before any coasting stamp)."""
        return self._bias_sum / self._bias_n if self._bias_n else 0.0

    def update(self, t_ns: int, speed_mps: float, angular_velocity_radps: float,
               demand_force_n: float, wsp_active: bool) -> LongitudinalOutput:
        """One stamp; NaN force and creepage below the minimum speed or on a bad reading."""
        if not (math.isfinite(speed_mps) and math.isfinite(angular_velocity_radps)):
            self.skipped += 1
            return LongitudinalOutput(math.nan, math.nan, math.nan, math.nan,
                                      float(demand_force_n), bool(wsp_active))
        if self._last_ns is not None and not (
                0 < t_ns - self._last_ns <= self.max_gap_ns):
            self.estimator = self._make()  # a gap or a step back: start again from the reading
            self.restarts += 1
        self._last_ns = t_ns
        est = self.estimator.update(speed_mps, angular_velocity_radps)
        demand = float(demand_force_n)
        if (abs(demand) < self.coast_max_demand_n and not wsp_active
                and est.speed_mps >= self.estimator.lon.min_speed_mps):
            self._bias_sum += (speed_mps - self.r0 * angular_velocity_radps
                               + est.speed_mps * demand * self.creep_per_n)
            self._bias_n += 1
        v = est.speed_mps - self.bias_mps
        creepage = math.nan
        if (math.isfinite(est.creepage) and v >= self.estimator.lon.min_speed_mps
                and self._bias_n >= self.calibration_min_samples):
            creepage = (v - self.r0 * angular_velocity_radps) / v
        return LongitudinalOutput(v, est.accel_mps2, est.force_n, creepage, demand,
                                  bool(wsp_active))

    def run(self, t_ns, speed_mps, angular_velocity_radps, demand_force_n, wsp_active
            ) -> list[LongitudinalOutput]:
        """:meth:`update` over columns (a run, or a part of one after the previous parts)."""
        return [self.update(t, v, w, d, bool(a)) for t, v, w, d, a in zip(
            list(t_ns), np.asarray(speed_mps, float).tolist(),
            np.asarray(angular_velocity_radps, float).tolist(),
            np.asarray(demand_force_n, float).tolist(), list(wsp_active), strict=True)]

"""The longitudinal creep force and creepage from the axle tachometer and the reference speed
(docs/physics.md §4.6).

What a train knows: the reference ground speed V_m (GNSS Doppler or radar, not from the wheels),
the tachometer's ω_m and the nominal vehicle (m_t, r0, Davis resistance). A two-state Kalman
filter (speed and acceleration, the acceleration a random walk of spectral density q_a) smooths
V_m; then

    F̂_x = m_t â + R(V̂)                    (the rails' force that the speed change needs, §4.6)
    ξ̂  = (V̂ − r0 ω_m) / max(V̂, V_min)      (the common longitudinal creepage)

Below ``min_speed_mps`` nothing is estimated (NaN): the creepage is undefined at standstill.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from rail_adhesion.physics.vehicle import Vehicle

__all__ = ["LongitudinalEstimate", "LongitudinalEstimator"]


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

#!/usr/bin/env python3
"""How well can any detector tell Dry from Wet in service braking? (docs/detection.md §8.6,
"Dry vs Wet under braking: the bound")

For a held deceleration a the rails must give each wheel F = m_t a / 2. Dry and Wet (the paper's
presets, physics.md §2.2) share the initial slope, so the creepage each needs for F differs only
by the curve's bend: Δs = s_Wet − s_Dry. A window of L metres at speed V holds N = f L / V
samples of the axle tachometer and the reference speed; with their white noise (config/
sensors.yaml) the window's creepage is known at best to σ_s = √(σ_V² + r₀²σ_ω²) / (V √N). With
everything else known exactly (the biases, the wheel radius, the load, μ(w), the lateral
creepage), the best decision between two equally likely Gaussians is right with probability
Φ(Δs / 2σ_s): an upper bound for any detector's share of Dry/Wet windows right.

Usage: ``python scripts/dry_wet_braking_bound.py [--window-m 20] [--speeds 10 20 30 45]
[--decelerations 0.6 0.9 1.2]``; prints one row per (a, V).
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass

from scipy.optimize import brentq
from scipy.stats import norm

from rail_adhesion.physics.contact import PAPER_PRESETS, AdhesionPreset, polach_force
from rail_adhesion.physics.vehicle import Vehicle, load_sensor_noise, load_vehicle

#: the 90 % Dry/Wet target of the braking phases
TARGET_RIGHT_SHARE = 0.90


@dataclass(frozen=True)
class BoundRow:
    deceleration_mps2: float
    speed_mps: float
    creepage_dry: float
    creepage_wet: float
    creepage_std: float      # σ_s of one window's creepage from the sensors' white noise
    best_right_share: float  # Φ(Δs / 2σ_s)
    window_for_target_m: float  # the window length at which the bound reaches the target


def braking_force_per_wheel_n(vehicle: Vehicle, deceleration_mps2: float) -> float:
    """m_t a / 2: the wheelset and the mass it carries, braked by its two wheels."""
    return 0.5 * (vehicle.wheelset_mass_kg + vehicle.suspended_mass_kg) * deceleration_mps2


def creepage_for_force(force_n: float, speed_mps: float, vehicle: Vehicle,
                       preset: AdhesionPreset) -> float:
    """The longitudinal creepage at which the Polach law gives ``force_n`` on one wheel."""
    q_n = 0.5 * vehicle.axle_load_n

    def excess(s):
        fx, _ = polach_force(s, 0.0, q_n, speed_mps, preset, vehicle.patch)
        return abs(float(fx)) - force_n

    return brentq(excess, 1e-9, 0.05, xtol=1e-14, rtol=1e-12)


def window_creepage_std(speed_mps: float, window_m: float, vehicle: Vehicle,
                        rate_hz: float | None = None) -> float:
    """σ_s of a window's mean creepage s = 1 − ω r₀ / V from the white noise alone."""
    noise = load_sensor_noise()
    tacho, ref = noise["axle_tacho"], noise["reference_speed"]
    rate_hz = rate_hz or ref.reference_rate_hz
    n = rate_hz * window_m / speed_mps
    per_sample = math.hypot(ref.white_std_at(rate_hz),
                            vehicle.rolling_radius_m * tacho.white_std_at(rate_hz))
    return per_sample / (speed_mps * math.sqrt(n))


def bound_row(deceleration_mps2: float, speed_mps: float, window_m: float,
              vehicle: Vehicle) -> BoundRow:
    force = braking_force_per_wheel_n(vehicle, deceleration_mps2)
    s_dry = creepage_for_force(force, speed_mps, vehicle, PAPER_PRESETS["dry"])
    s_wet = creepage_for_force(force, speed_mps, vehicle, PAPER_PRESETS["wet"])
    sigma = window_creepage_std(speed_mps, window_m, vehicle)
    gap = s_wet - s_dry
    # σ_s ∝ 1/√L: the bound reaches the target when Δs / 2σ_s = z₉₀
    z = norm.ppf(TARGET_RIGHT_SHARE)
    window_needed = window_m * (2.0 * z * sigma / gap) ** 2
    return BoundRow(deceleration_mps2, speed_mps, s_dry, s_wet, sigma,
                    float(norm.cdf(gap / (2.0 * sigma))), window_needed)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--window-m", type=float, default=20.0)
    ap.add_argument("--speeds", type=float, nargs="+", default=[10.0, 20.0, 30.0, 45.0])
    ap.add_argument("--decelerations", type=float, nargs="+", default=[0.6, 0.9, 1.2])
    args = ap.parse_args(argv)
    vehicle = load_vehicle()
    print("| a [m/s²] | V [m/s] | s Dry | s Wet | Δs | σ_s (window) | best right share | "
          f"window for {TARGET_RIGHT_SHARE:.0%} [m] |")
    print("|---|---|---|---|---|---|---|---|")
    for a in args.decelerations:
        for v in args.speeds:
            r = bound_row(a, v, args.window_m, vehicle)
            print(f"| {a:g} | {v:g} | {r.creepage_dry:.3e} | {r.creepage_wet:.3e} | "
                  f"{r.creepage_wet - r.creepage_dry:.2e} | {r.creepage_std:.2e} | "
                  f"{r.best_right_share:.1%} | {r.window_for_target_m:.0f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

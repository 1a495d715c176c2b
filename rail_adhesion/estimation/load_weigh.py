"""The load-weigh signal in the estimator's model (docs/estimator.md §7.10).

A train measures its axle loads (air-spring pressure, for brake control). The model's
load-dependent terms — the gravitational stiffnesses K_gy = Wλ/a and K_gψ = −Wλa (§4.3), the
wheel load Q = W/2 of the response bank and the detector's friction limit, and the suspended
mass M_s whose inertia m a_nc loads the wheelset in a curve — take the measured W instead of the
nominal one. The difference is payload: M_s grows by ΔW/g. A reading far from the nominal (a
failed transducer) is not used.
"""

from __future__ import annotations

import math

__all__ = ["MAX_RELATIVE_DEVIATION", "plausible_load", "vehicle_with_load"]

#: Readings beyond ±50 % of the nominal load are refused: tare to crush laden is +25 … +35 %.
MAX_RELATIVE_DEVIATION = 0.5


def plausible_load(nominal_n: float, load_n: float) -> bool:
    """Whether a load-weigh reading may replace the nominal axle load."""
    return (math.isfinite(load_n) and load_n > 0.0
            and abs(load_n / nominal_n - 1.0) <= MAX_RELATIVE_DEVIATION)


def vehicle_with_load(vehicle, load_n: float | None):
    """The nominal vehicle with the measured axle load (unchanged when there is no reading or
    it is implausible)."""
    if load_n is None or not plausible_load(float(vehicle.axle_load_n), float(load_n)):
        return vehicle
    payload_kg = (float(load_n) - float(vehicle.axle_load_n)) / float(vehicle.gravity_mps2)
    return vehicle.with_changes(axle_load_n=float(load_n),
                                suspended_mass_kg=float(vehicle.suspended_mass_kg) + payload_kg)

"""Wheel–rail creepages of a wheelset on curved track (docs/physics.md §3.2, eqs 7–12 corrected;
§3.3).

Conventions (docs/physics.md §1): track frame x forward, y left, z up; curvature κ > 0 for a
right-hand
curve; yaw ψ and lateral displacement y relative to the design track frame; left contact at
y = +a, right at y = −a.  Creepage = rigid slip velocity of the wheel over the rail at the
contact divided by V.

Corrected small-angle set (§3.2), Ω = V/r0::

    (7)   s_xL = 1 + aκ − r_L/r0 − aψ̇/V
    (8')  s_yL = (ẏ + r_L φ̇)/V − ψ
    (9)   φ_sL = [−Ω sin δ_L + (ψ̇ − Vκ) cos δ_L^T]/V
    (10') s_xR = 1 − aκ − r_R/r0 + aψ̇/V
    (11') s_yR = (ẏ + r_R φ̇)/V − ψ
    (12') φ_sR = [+Ω sin δ_R + (ψ̇ − Vκ) cos δ_R^T]/V

δ_L, δ_R are wheelset-frame contact angles (positive magnitudes); the track-plane angles are
δ_L^T = δ_L + φ and δ_R^T = δ_R − φ (§4.2).  The spin uses the exact projection of the
angular velocity (φ̇, Ω, ψ̇ − Vκ) on the contact normals (§3.2 "Spin"); to first order it is
the printed −δ_L/r0 + ψ̇/V − κ.

Track irregularity (§3.3): the contact geometry is evaluated at the rail-relative offset
y − y_t and the roll rate is φ̇ = (dφ/dy)(ẏ − V y_t′); ẏ and ψ themselves are NOT shifted,
because the rail does not move and the slip is the wheel's own material velocity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from rail_adhesion.physics.geometry import ContactGeometry

FloatOrArray = float | NDArray[np.float64]


@dataclass
class WheelCreepages:
    """Creepages of both wheels (dimensionless; spin in 1/m). Floats or arrays of one shape."""

    creepage_x_left: FloatOrArray
    creepage_y_left: FloatOrArray
    spin_left_per_m: FloatOrArray
    creepage_x_right: FloatOrArray
    creepage_y_right: FloatOrArray
    spin_right_per_m: FloatOrArray


def roll_rate_radps(
    roll_per_m: ArrayLike,
    lateral_rate_mps: ArrayLike,
    speed_mps: ArrayLike,
    irregularity_slope: ArrayLike = 0.0,
) -> FloatOrArray:
    """Wheelset roll rate φ̇ = (dφ/dy)(ẏ − V y_t′) (§3.2 "Roll rate", §3.3)."""
    return np.asarray(roll_per_m) * (
        np.asarray(lateral_rate_mps) - np.asarray(speed_mps) * np.asarray(irregularity_slope)
    )


def wheel_creepages(
    lateral_rate_mps: ArrayLike,
    yaw_rad: ArrayLike,
    yaw_rate_radps: ArrayLike,
    geometry: ContactGeometry,
    roll_rate_radps: ArrayLike,
    curvature_per_m: ArrayLike,
    speed_mps: ArrayLike,
    half_spacing_m: float,
    nominal_radius_m: float,
) -> WheelCreepages:
    """Creepages of eqs 7–12 (corrected, §3.2) from the wheelset motion and contact geometry.

    ``geometry`` must already be evaluated at the rail-relative offset y − y_t (§3.3) and
    ``roll_rate_radps`` computed with :func:`roll_rate_radps` (which applies the y_t′ rule).
    All arguments broadcast; ``speed_mps`` must be non-zero.
    """
    ydot = np.asarray(lateral_rate_mps, dtype=float)
    psi = np.asarray(yaw_rad, dtype=float)
    psidot = np.asarray(yaw_rate_radps, dtype=float)
    phidot = np.asarray(roll_rate_radps, dtype=float)
    kappa = np.asarray(curvature_per_m, dtype=float)
    v = np.asarray(speed_mps, dtype=float)
    a = float(half_spacing_m)
    r0 = float(nominal_radius_m)

    r_l = np.asarray(geometry.radius_left_m, dtype=float)
    r_r = np.asarray(geometry.radius_right_m, dtype=float)
    d_l = np.asarray(geometry.angle_left_rad, dtype=float)
    d_r = np.asarray(geometry.angle_right_rad, dtype=float)
    phi = np.asarray(geometry.roll_rad, dtype=float)

    yaw_term = a * psidot / v
    sx_l = 1.0 + a * kappa - r_l / r0 - yaw_term                 # (7)
    sx_r = 1.0 - a * kappa - r_r / r0 + yaw_term                 # (10')
    sy_l = (ydot + r_l * phidot) / v - psi                       # (8')
    sy_r = (ydot + r_r * phidot) / v - psi                       # (11')
    abs_yaw_per_m = psidot / v - kappa                           # (ψ̇ − Vκ)/V
    spin_l = -np.sin(d_l) / r0 + abs_yaw_per_m * np.cos(d_l + phi)   # (9)
    spin_r = np.sin(d_r) / r0 + abs_yaw_per_m * np.cos(d_r - phi)    # (12')
    return WheelCreepages(
        creepage_x_left=_out(sx_l),
        creepage_y_left=_out(sy_l),
        spin_left_per_m=_out(spin_l),
        creepage_x_right=_out(sx_r),
        creepage_y_right=_out(sy_r),
        spin_right_per_m=_out(spin_r),
    )


def wheel_creepages_on_track(
    profile,
    lateral_m: ArrayLike,
    lateral_rate_mps: ArrayLike,
    yaw_rad: ArrayLike,
    yaw_rate_radps: ArrayLike,
    curvature_per_m: ArrayLike,
    speed_mps: ArrayLike,
    irregularity_m: ArrayLike = 0.0,
    irregularity_slope: ArrayLike = 0.0,
) -> tuple[WheelCreepages, ContactGeometry]:
    """Creepages with the §3.3 irregularity rule applied, from a wheel profile object.

    ``profile`` provides ``evaluate(y_rel_m) -> ContactGeometry``, ``half_spacing_m`` and
    ``nominal_radius_m`` (e.g. :class:`rail_adhesion.physics.geometry.ConicalProfile`). The
    geometry is
    evaluated at y − y_t; ẏ and ψ are used as given (relative to the design frame).
    Returns the creepages and the geometry used.
    """
    y_rel = np.asarray(lateral_m, dtype=float) - np.asarray(irregularity_m, dtype=float)
    geometry = profile.evaluate(_out(y_rel))
    phidot = roll_rate_radps(geometry.roll_per_m, lateral_rate_mps, speed_mps, irregularity_slope)
    creep = wheel_creepages(
        lateral_rate_mps,
        yaw_rad,
        yaw_rate_radps,
        geometry,
        phidot,
        curvature_per_m,
        speed_mps,
        profile.half_spacing_m,
        profile.nominal_radius_m,
    )
    return creep, geometry


def _out(value: NDArray[np.float64]) -> FloatOrArray:
    """Return 0-d results as Python floats, arrays unchanged."""
    return float(value) if np.ndim(value) == 0 else value

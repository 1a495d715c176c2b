"""Wheelset + yaw-fixed suspended mass on curved track: truth simulator (docs/physics.md §4).

* :class:`WheelsetDynamics` – the §4.2 nonlinear model as an ODE right-hand side
  (``derivatives(t, x)``) and its contact state (``contact(t, x)``); reference path, used by
  :func:`simulate_reference` (SciPy Radau, stopped at every track/adhesion breakpoint, §5.1).
* :class:`Simulator` – the production path: fixed-step explicit RK4 at the sensor rate with a
  deterministic number of substeps per sample chosen from the fastest linear eigenvalue, the
  hot loop compiled for the production configuration (:mod:`rail_adhesion.sim.rk4_kernel`; a
  scalar Python loop otherwise), ``step()`` / iteration for sample-by-sample use and ``run()``
  for a whole :class:`TruthRecord` (both produce identical numbers).
* :func:`linear_state_matrix`, :func:`linear_input_matrix` – the §4.3 linearised model,
  :func:`critical_speed_mps` (eig(A(V)) scan + bisection), :func:`steady_curving` (§4.4).

State (:data:`STATE`): x = [y, ẏ, ψ, ψ̇, y_s, ẏ_s], all relative to the track frame (§1).

Equations (§4.2), with δ_L^T = δ_L + φ, δ_R^T = δ_R − φ::

    m_w ÿ   = F_yL cos δ_L^T + F_yR cos δ_R^T − N_L sin δ_L^T + N_R sin δ_R^T
              + k_y (y_s − y) + c_y (ẏ_s − ẏ) + m_w a_nc + F_fl
    I_w ψ̈   = a (F_xR − F_xL) + M_zL + M_zR + a ψ (N_L sin δ_L^T + N_R sin δ_R^T)
              − k_ψ ψ − c_ψ ψ̇ + I_w d(Vκ)/dt
    M_s ÿ_s = k_y (y − y_s) + c_y (ẏ − ẏ_s) + M_s a_nc

Normal-load rule. N_L, N_R are the contact normal forces. Their vertical shares are
P_L = W/2 + ΔN and P_R = W/2 − ΔN (ΔN = 0 unless ``vehicle.load_transfer``, quasi-static form
of §4.2), and N = P / cos δ_0 with the nominal (centred) contact angle δ_0, so that at the
centred position the vertical balance of §4.2 holds exactly (N_L cos δ_0 + N_R cos δ_0 = W).
With this rule the lateral resultant −N_L sin δ_L^T + N_R sin δ_R^T of a cone linearises to
exactly −(Wλ/a) y, i.e. K_gy = Wλ/a as in the §4.3 estimator model ("K_gy and the normal-load
rule"); with N = W/2 it would be Wλ cos δ_0/a. The normal forces are the Polach loads Q.

Creep forces per wheel: Polach (§2.1) with linear spin (§2.5) from
:func:`rail_adhesion.physics.contact.wheel_creep_forces`; the RK4 hot loop evaluates the same law on
scalars (compiled, :mod:`rail_adhesion.sim.rk4_kernel`) for speed, verified against the contact
module in the tests.
F_fl (flange spring, §4.2) is logged separately and is not part of the creep-force truth.
Geometry is evaluated at y − y_t and φ̇ = (dφ/dy)(ẏ − V y_t′) (§3.3).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, fields
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from rail_adhesion.physics.contact import (
    CONDITIONS,
    flange_contact,
    polach_wheel,
    preset_family,
    wheel_creep_forces,
)
from rail_adhesion.physics.geometry import ConicalProfile
from rail_adhesion.physics.track import AdhesionMap, Track
from rail_adhesion.physics.vehicle import Vehicle

__all__ = [
    "STATE",
    "ContactState",
    "Simulator",
    "TruthRecord",
    "TruthSample",
    "WheelsetDynamics",
    "critical_speed_mps",
    "linear_input_matrix",
    "linear_state_matrix",
    "max_stable_step_s",
    "simulate_reference",
    "steady_curving",
]

STATE = (
    "lateral_m",
    "lateral_rate_mps",
    "yaw_rad",
    "yaw_rate_radps",
    "mass_lateral_m",
    "mass_lateral_rate_mps",
)
N_STATE = len(STATE)

#: Minimum vertical wheel share as a fraction of W/2 (load transfer can only unload a wheel).
_MIN_LOAD_FRACTION = 1e-3


# ----------------------------------------------------------------------------------------------
# §4.3 linear model, §4.4 closed form, critical speed
# ----------------------------------------------------------------------------------------------
def _linear_terms(vehicle: Vehicle, slope_ratio: float) -> tuple[float, ...]:
    f11 = slope_ratio * vehicle.patch.f11_n
    f22 = slope_ratio * vehicle.patch.f22_n
    return (
        f11,
        f22,
        vehicle.half_contact_spacing_m,
        vehicle.rolling_radius_m,
        vehicle.conicity,
        vehicle.gravitational_stiffness_npm,
        vehicle.yaw_stiffness_nmprad + vehicle.yaw_gravitational_stiffness_nmprad,
    )


def linear_state_matrix(
    vehicle: Vehicle, speed_mps: float, slope_ratio: float = 1.0
) -> NDArray[np.float64]:
    """6×6 state matrix A of the §4.3 linearised model (state order :data:`STATE`).

    Conical wheels, linear Kalker with f11, f22 of ``vehicle.patch`` scaled by
    ``slope_ratio`` (= (k_A + k_S)/2 for a Polach preset, §2.3), no spin or roll-rate terms,
    K_gy = ``vehicle.gravitational_stiffness_npm``, K_gψ = ``vehicle.yaw_gravitational_...``.
    """
    f11, f22, a, r0, lam, k_gy, _ = _linear_terms(vehicle, slope_ratio)
    v = float(speed_mps)
    m_w, i_w, m_s = (
        vehicle.wheelset_mass_kg,
        vehicle.wheelset_yaw_inertia_kgm2,
        vehicle.suspended_mass_kg,
    )
    k_y, c_y = vehicle.lateral_stiffness_npm, vehicle.lateral_damping_nspm
    k_psi = vehicle.yaw_stiffness_nmprad + vehicle.yaw_gravitational_stiffness_nmprad
    c_psi = vehicle.yaw_damping_nmsprad
    a_mat = np.zeros((N_STATE, N_STATE))
    a_mat[0, 1] = 1.0
    a_mat[1, 0] = -(k_gy + k_y) / m_w
    a_mat[1, 1] = -(2.0 * f22 / v + c_y) / m_w
    a_mat[1, 2] = 2.0 * f22 / m_w
    a_mat[1, 4] = k_y / m_w
    a_mat[1, 5] = c_y / m_w
    a_mat[2, 3] = 1.0
    a_mat[3, 0] = -2.0 * a * f11 * lam / (r0 * i_w)
    a_mat[3, 2] = -k_psi / i_w
    a_mat[3, 3] = -(2.0 * a * a * f11 / v + c_psi) / i_w
    a_mat[4, 5] = 1.0
    a_mat[5, 0] = k_y / m_s
    a_mat[5, 1] = c_y / m_s
    a_mat[5, 4] = -k_y / m_s
    a_mat[5, 5] = -c_y / m_s
    return a_mat


def linear_input_matrix(vehicle: Vehicle, slope_ratio: float = 1.0) -> NDArray[np.float64]:
    """6×3 input matrix of §4.3 for u = [a_nc, κ, d(Vκ)/dt] (cant deficiency, curvature,
    track yaw-rate rate): ÿ, ÿ_s get a_nc; ψ̈ gets 2a²f11κ/I_w + d(Vκ)/dt."""
    f11, *_ = _linear_terms(vehicle, slope_ratio)
    a = vehicle.half_contact_spacing_m
    b_mat = np.zeros((N_STATE, 3))
    b_mat[1, 0] = 1.0
    b_mat[5, 0] = 1.0
    b_mat[3, 1] = 2.0 * a * a * f11 / vehicle.wheelset_yaw_inertia_kgm2
    b_mat[3, 2] = 1.0
    return b_mat


def steady_curving(
    vehicle: Vehicle,
    curvature_per_m: float,
    cant_rad: float,
    speed_mps: float,
    slope_ratio: float = 1.0,
) -> tuple[float, float, float]:
    """Closed-form steady curving (§4.4): returns (y*, ψ*, y_s*).

    K = k_ψ + K_gψ, D = 2 a f11, m_t = m_w + M_s, a_nc = V²κ − g θ_c (§5.2 small-angle form)::

        y*  = [2 f22 D a κ + K m_t a_nc] / [2 f22 D λ/r0 + K K_gy]
        ψ*  = D (a κ − λ y*/r0) / K                        (K ≠ 0)
        ψ*  = (K_gy y* − m_t a_nc) / (2 f22)               (K = 0, y* = a r0 κ/λ)
        y_s* = y* + M_s a_nc / k_y
    """
    f11, f22, a, r0, lam, k_gy, k_tot = _linear_terms(vehicle, slope_ratio)
    kappa = float(curvature_per_m)
    a_nc = float(speed_mps) ** 2 * kappa - vehicle.gravity_mps2 * float(cant_rad)
    m_t = vehicle.wheelset_mass_kg + vehicle.suspended_mass_kg
    d = 2.0 * a * f11
    y = (2.0 * f22 * d * a * kappa + k_tot * m_t * a_nc) / (2.0 * f22 * d * lam / r0 + k_tot * k_gy)
    if k_tot != 0.0:
        psi = d * (a * kappa - lam * y / r0) / k_tot
    else:
        psi = (k_gy * y - m_t * a_nc) / (2.0 * f22)
    y_s = y + vehicle.suspended_mass_kg * a_nc / vehicle.lateral_stiffness_npm
    return y, psi, y_s


def _max_real_eig(vehicle: Vehicle, speed_mps: float, slope_ratio: float) -> float:
    eig = np.linalg.eigvals(linear_state_matrix(vehicle, speed_mps, slope_ratio))
    return float(np.max(eig.real))


def critical_speed_mps(
    vehicle: Vehicle,
    slope_ratio: float = 1.0,
    speed_range_mps: tuple[float, float] = (0.5, 2000.0),
    n_scan: int = 400,
    rel_tol: float = 1e-6,
) -> float | None:
    """Lowest speed at which the §4.3 model becomes unstable (max Re eig(A(V)) > 0).

    Scans a logarithmic speed grid, then bisects the first sign change. Returns ``None`` if
    the model is stable over the whole range (e.g. λ = 0.05, or Low/Very Low slopes, §4.3).
    """
    lo, hi = speed_range_mps
    grid = np.geomspace(lo, hi, n_scan)
    prev_v = None
    for v in grid:
        if _max_real_eig(vehicle, v, slope_ratio) > 0.0:
            if prev_v is None:
                return float(v)
            a, b = prev_v, float(v)
            while b - a > rel_tol * b:
                mid = 0.5 * (a + b)
                if _max_real_eig(vehicle, mid, slope_ratio) > 0.0:
                    b = mid
                else:
                    a = mid
            return 0.5 * (a + b)
        prev_v = float(v)
    return None


def max_stable_step_s(vehicle: Vehicle, speed_mps: float, h_lambda: float = 1.0) -> float:
    """Largest RK4 step with h·|λ_max| ≤ ``h_lambda`` for the stiffest linearisation.

    |λ_max| is taken from eig of the §4.3 matrix made deliberately stiffer than any operating
    point: the largest creep slope (c11 or c22, whichever is larger, on both axes, Polach slope
    ratio ≤ 1, Hertz growth under load transfer), lateral creep damping increased by the
    roll-rate term r0·dφ/dy (§3.2), and the flange spring k_fl engaged.
    """
    patch = vehicle.patch
    f = max(patch.f11_n, patch.f22_n)
    if vehicle.load_transfer:
        f *= 2.0 ** (2.0 / 3.0)  # a wheel may carry up to the whole axle load
    profile = vehicle.profile
    roll_slope = abs(float(profile.evaluate(0.0).roll_per_m))
    roll_factor = 1.0 + vehicle.rolling_radius_m * roll_slope
    a_mat = linear_state_matrix(vehicle, speed_mps, 1.0)
    m_w, i_w = vehicle.wheelset_mass_kg, vehicle.wheelset_yaw_inertia_kgm2
    a = vehicle.half_contact_spacing_m
    v = float(speed_mps)
    a_mat[1, 0] -= vehicle.flange_stiffness_npm / m_w
    a_mat[1, 1] = -(2.0 * f * roll_factor / v + vehicle.lateral_damping_nspm) / m_w
    a_mat[1, 2] = 2.0 * f / m_w
    a_mat[3, 3] = -(2.0 * a * a * f / v + vehicle.yaw_damping_nmsprad) / i_w
    lam_max = float(np.max(np.abs(np.linalg.eigvals(a_mat))))
    return h_lambda / (1.25 * lam_max)


# ----------------------------------------------------------------------------------------------
# Contact state and truth record
# ----------------------------------------------------------------------------------------------
class ContactState(NamedTuple):
    """Everything at the two tread contacts at one instant (§3, §4.2); floats.

    Per-wheel forces act from the rail on the wheel in contact-plane axes (§1); the totals are
    in the track frame. ``lateral_force_n`` and ``yaw_moment_nm`` are creep forces only;
    ``flange_force_n`` and ``normal_lateral_force_n`` (lateral resultant of N_L, N_R) are
    separate.
    """

    radius_left_m: float
    radius_right_m: float
    angle_left_rad: float      # δ_L^T (track plane)
    angle_right_rad: float     # δ_R^T
    roll_rad: float
    roll_rate_radps: float
    creepage_x_left: float
    creepage_y_left: float
    spin_left_per_m: float
    creepage_x_right: float
    creepage_y_right: float
    spin_right_per_m: float
    normal_left_n: float
    normal_right_n: float
    force_x_left_n: float
    force_y_left_n: float
    moment_z_left_nm: float
    force_x_right_n: float
    force_y_right_n: float
    moment_z_right_nm: float
    lateral_force_n: float
    yaw_moment_nm: float
    normal_lateral_force_n: float
    flange_force_n: float


class TruthSample(NamedTuple):
    """One output sample of the truth simulator (floats; fields as :class:`TruthRecord`)."""

    t_s: float
    chainage_m: float
    speed_mps: float
    lateral_m: float
    lateral_rate_mps: float
    yaw_rad: float
    yaw_rate_radps: float
    mass_lateral_m: float
    mass_lateral_rate_mps: float
    lateral_accel_mps2: float
    yaw_accel_radps2: float
    mass_lateral_accel_mps2: float
    curvature_per_m: float
    cant_rad: float
    cant_deficiency_mps2: float
    speed_curvature_rate_radps2: float
    segment: int
    condition: int
    irregularity_m: float
    irregularity_slope: float
    lateral_force_n: float
    yaw_moment_nm: float
    flange_force_n: float
    normal_lateral_force_n: float
    roll_rad: float
    creepage_x_left: float
    creepage_x_right: float
    creepage_y_left: float
    creepage_y_right: float
    spin_left_per_m: float
    spin_right_per_m: float
    force_x_left_n: float
    force_x_right_n: float
    force_y_left_n: float
    force_y_right_n: float
    moment_z_left_nm: float
    moment_z_right_nm: float
    normal_left_n: float
    normal_right_n: float
    radius_left_m: float
    radius_right_m: float
    angle_left_rad: float
    angle_right_rad: float
    # longitudinal truth (§4.6); at constant speed: rolling ω = V/r0 and zeros
    angular_velocity_radps: float = math.nan
    longitudinal_creepage: float = 0.0
    longitudinal_force_n: float = 0.0
    longitudinal_accel_mps2: float = 0.0
    traction_demand_n: float = 0.0
    drive_torque_nm: float = 0.0
    wsp_active: int = 0
    wheel_slide: int = 0
    demanded_speed_mps: float = math.nan


#: TruthRecord's integer code columns (uint8)
_CODE_FIELDS = ("segment", "condition", "wsp_active", "wheel_slide")
#: the longitudinal columns (§4.6), filled for constant speed when not given
_LONGITUDINAL_FIELDS = ("angular_velocity_radps", "longitudinal_creepage",
                        "longitudinal_force_n", "longitudinal_accel_mps2", "traction_demand_n",
                        "drive_torque_nm", "wsp_active", "wheel_slide", "demanded_speed_mps")


@dataclass
class TruthRecord:
    """Truth time series at the sensor rate (numpy arrays of equal length).

    States relative to the track frame (§1); ``*_accel_*`` are ÿ, ψ̈, ÿ_s at the sample;
    ``speed_curvature_rate_radps2`` = d(Vκ)/dt (the §4.2 transition term / I_w);
    ``segment`` (0 straight, 1 transition, 2 curve) and ``condition`` (0..3) codes;
    ``irregularity_m``/``irregularity_slope`` = y_t, y_t′; ``lateral_force_n`` = Σ F_y cos δ^T
    (tread creep only, track frame); ``yaw_moment_nm`` = a(F_xR − F_xL) + M_zL + M_zR;
    per-wheel creepages and forces (contact-plane axes, on the wheel), normal forces N,
    rolling radii and track-plane contact angles δ^T.
    """

    t_s: NDArray[np.float64]
    chainage_m: NDArray[np.float64]
    speed_mps: NDArray[np.float64]
    lateral_m: NDArray[np.float64]
    lateral_rate_mps: NDArray[np.float64]
    yaw_rad: NDArray[np.float64]
    yaw_rate_radps: NDArray[np.float64]
    mass_lateral_m: NDArray[np.float64]
    mass_lateral_rate_mps: NDArray[np.float64]
    lateral_accel_mps2: NDArray[np.float64]
    yaw_accel_radps2: NDArray[np.float64]
    mass_lateral_accel_mps2: NDArray[np.float64]
    curvature_per_m: NDArray[np.float64]
    cant_rad: NDArray[np.float64]
    cant_deficiency_mps2: NDArray[np.float64]
    speed_curvature_rate_radps2: NDArray[np.float64]
    segment: NDArray[np.uint8]
    condition: NDArray[np.uint8]
    irregularity_m: NDArray[np.float64]
    irregularity_slope: NDArray[np.float64]
    lateral_force_n: NDArray[np.float64]
    yaw_moment_nm: NDArray[np.float64]
    flange_force_n: NDArray[np.float64]
    normal_lateral_force_n: NDArray[np.float64]
    roll_rad: NDArray[np.float64]
    creepage_x_left: NDArray[np.float64]
    creepage_x_right: NDArray[np.float64]
    creepage_y_left: NDArray[np.float64]
    creepage_y_right: NDArray[np.float64]
    spin_left_per_m: NDArray[np.float64]
    spin_right_per_m: NDArray[np.float64]
    force_x_left_n: NDArray[np.float64]
    force_x_right_n: NDArray[np.float64]
    force_y_left_n: NDArray[np.float64]
    force_y_right_n: NDArray[np.float64]
    moment_z_left_nm: NDArray[np.float64]
    moment_z_right_nm: NDArray[np.float64]
    normal_left_n: NDArray[np.float64]
    normal_right_n: NDArray[np.float64]
    radius_left_m: NDArray[np.float64]
    radius_right_m: NDArray[np.float64]
    angle_left_rad: NDArray[np.float64]
    angle_right_rad: NDArray[np.float64]
    #: longitudinal truth (§4.6): ω, ξ = (V − r0 ω)/V, F_xL + F_xR, V̇, the force demand, the
    #: torque, WSP active, wheel slide (0 none, 1 slide, 2 slip), the demanded speed
    angular_velocity_radps: NDArray[np.float64] | None = None
    longitudinal_creepage: NDArray[np.float64] | None = None
    longitudinal_force_n: NDArray[np.float64] | None = None
    longitudinal_accel_mps2: NDArray[np.float64] | None = None
    traction_demand_n: NDArray[np.float64] | None = None
    drive_torque_nm: NDArray[np.float64] | None = None
    wsp_active: NDArray[np.uint8] | None = None
    wheel_slide: NDArray[np.uint8] | None = None
    demanded_speed_mps: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        # a record built without the longitudinal columns: constant speed (ω unknown: NaN)
        n = self.t_s.shape
        for name in _LONGITUDINAL_FIELDS:
            if getattr(self, name) is None:
                fill = (np.zeros(n, np.uint8) if name in _CODE_FIELDS else
                        np.full(n, math.nan) if name == "angular_velocity_radps" else
                        np.asarray(self.speed_mps, float).copy() if name == "demanded_speed_mps"
                        else np.zeros(n))
                setattr(self, name, fill)

    @property
    def states(self) -> NDArray[np.float64]:
        """(n, 6) state array in :data:`STATE` order."""
        return np.column_stack([getattr(self, name) for name in STATE])

    def __len__(self) -> int:
        return int(self.t_s.size)

    @classmethod
    def from_samples(cls, samples: list[TruthSample] | list[tuple]) -> TruthRecord:
        """Stack samples (as returned by :meth:`Simulator.step`) into a record."""
        names = TruthSample._fields
        cols = list(zip(*samples, strict=True)) if samples else [()] * len(names)
        data = {}
        for name, col in zip(names, cols, strict=True):
            dtype = np.uint8 if name in _CODE_FIELDS else np.float64
            data[name] = np.asarray(col, dtype=dtype)
        return cls(**data)

    def sample(self, index: int) -> TruthSample:
        """Row ``index`` as a :class:`TruthSample`."""
        return TruthSample(*(getattr(self, f.name)[index].item() for f in fields(self)))


# ----------------------------------------------------------------------------------------------
# Scalar model core (shared by the reference RHS and the RK4 hot loop)
# ----------------------------------------------------------------------------------------------
class _Core:
    """Pre-extracted parameters and the scalar §4.2 right-hand side.

    ``backend="fast"`` evaluates the Polach law (§2.1, linear spin §2.5) with ``math`` on
    scalars; ``backend="reference"`` calls :func:`rail_adhesion.physics.contact.wheel_creep_forces`
    (numpy) for both wheels. The fast path is used only for the configurations it implements
    (conical profile; spin "none"/"linear"; no friction limiting), otherwise the reference.
    """

    def __init__(self, vehicle: Vehicle, speed_mps: float, backend: str = "fast") -> None:
        if speed_mps <= 0:
            raise ValueError(f"speed_mps must be > 0 (got {speed_mps})")
        if backend not in ("fast", "reference"):
            raise ValueError(f"backend must be 'fast' or 'reference' (got {backend!r})")
        v = self.vehicle = vehicle
        self.speed = float(speed_mps)
        self.m_w = v.wheelset_mass_kg
        self.i_w = v.wheelset_yaw_inertia_kgm2
        self.m_s = v.suspended_mass_kg
        self.k_y = v.lateral_stiffness_npm
        self.c_y = v.lateral_damping_nspm
        self.k_psi = v.yaw_stiffness_nmprad
        self.c_psi = v.yaw_damping_nmsprad
        self.y_fl = v.flange_clearance_m
        self.k_fl = v.flange_stiffness_npm
        self.g = v.gravity_mps2
        self.load_transfer = bool(v.load_transfer)
        self.h_s = float(v.cg_height_m) if v.load_transfer else 0.0
        self.profile = v.profile
        self.a = float(self.profile.half_spacing_m)
        self.r0 = float(self.profile.nominal_radius_m)
        self.w_half = 0.5 * v.axle_load_n
        geo0 = self.profile.evaluate(0.0)
        self.delta0 = 0.5 * (float(geo0.angle_left_rad) + float(geo0.angle_right_rad))
        # N = vertical share / cos δ0 (module docstring: exact K_gy = Wλ/a for the cone).
        self.normal_factor = 1.0 / math.cos(self.delta0)
        self.normal_ref = self.w_half * self.normal_factor
        self.conical = isinstance(self.profile, ConicalProfile)
        if self.conical:
            self.lam = self.profile.conicity
            self.cone_delta = self.profile.contact_angle_rad
        self.patch = v.patch
        self.spin_method = v.spin_method
        self.limit_to_friction = bool(v.limit_to_friction)
        self.limit = 1.0 if self.limit_to_friction else 0.0
        # flange contact with friction (§4.5): γ, μ_f, Δr_f
        self.flange = (v.flange_angle_rad, v.flange_friction, v.flange_radius_offset_m)
        family = preset_family(v.preset_family)
        self.presets = tuple(family[name] for name in CONDITIONS)
        self.fast = (
            backend == "fast"
            and self.conical
            and self.spin_method in ("none", "linear")
        )
        p = self.patch
        self.g_ab = p.shear_modulus_pa * p.semi_axis_x_m * p.semi_axis_y_m
        self.c11, self.c22 = float(p.c11), float(p.c22)
        self.f23 = float(p.f23_nm) if self.spin_method == "linear" else 0.0
        self.f33 = float(p.f33_nm2) if self.spin_method == "linear" else 0.0
        self.preset_params = tuple(
            (pr.k_a, pr.k_s, pr.mu0, pr.a_ratio, pr.b_spm) for pr in self.presets
        )

        # Production configuration: the compiled RK4 loop (rail_adhesion.sim.rk4_kernel) applies.
        self.compiled = self.fast and not self.load_transfer
        if self.compiled:
            self.kernel_constants = np.array([
                self.speed, self.a, self.r0, self.lam, self.cone_delta, self.m_w, self.i_w,
                self.m_s, self.k_y, self.c_y, self.k_psi, self.c_psi, self.y_fl, self.k_fl,
                self.normal_ref, self.g_ab, self.c11, self.c22, self.f23, self.f33,
                self.limit, *self.flange,
            ], dtype=np.float64)
            self.kernel_presets = np.array(self.preset_params, dtype=np.float64)

    # -- contact forces ------------------------------------------------------------------------
    def _wheel_fast(self, sx, sy, spin, q, prm, v):
        """Polach 2005 (§2.1, squared denominator) + linear spin (§2.5) on one wheel."""
        k_a, k_s, mu0, a_ratio, b_spm = prm
        if self.load_transfer:
            ratio = q / self.normal_ref
            hz = ratio ** (2.0 / 3.0)          # a_e b_e ∝ N^(2/3) (§2.6)
            g_ab = self.g_ab * hz
            f23 = self.f23 * ratio
            f33 = self.f33 * hz * hz
        else:
            g_ab, f23, f33 = self.g_ab, self.f23, self.f33
        return polach_wheel(sx, sy, spin, q, k_a, k_s, mu0, a_ratio, b_spm, v, g_ab,
                            self.c11, self.c22, f23, f33, self.limit)

    def _wheels_reference(self, sxl, syl, spl, sxr, syr, spr, ql, qr, cond, speed):
        preset = self.presets[cond]
        v = self.vehicle
        if self.load_transfer:
            out = []
            for sx, sy, sp, q in ((sxl, syl, spl, ql), (sxr, syr, spr, qr)):
                patch = self.patch.scaled(q / self.normal_ref)
                out.append(
                    wheel_creep_forces(
                        sx, sy, sp, q, speed, preset, patch,
                        spin_method=v.spin_method, limit_to_friction=self.limit_to_friction,
                    )
                )
            (fxl, fyl, mzl), (fxr, fyr, mzr) = out
            return (float(fxl), float(fyl), float(mzl), float(fxr), float(fyr), float(mzr))
        fx, fy, mz = wheel_creep_forces(
            np.array([sxl, sxr]), np.array([syl, syr]), np.array([spl, spr]),
            np.array([ql, qr]), speed, preset, self.patch,
            spin_method=v.spin_method, limit_to_friction=self.limit_to_friction,
        )
        fx, fy, mz = np.asarray(fx), np.asarray(fy), np.asarray(mz)
        return (float(fx[0]), float(fy[0]), float(mz[0]),
                float(fx[1]), float(fy[1]), float(mz[1]))

    # -- right-hand side -----------------------------------------------------------------------
    def _rolling_geometry(self, y_rel: float, y_rel_rate: float):
        """(r_L, r_R, δ_L, δ_R, φ, φ̇) at the displacement relative to the track centre line
        ``y_rel`` and its rate ẏ − V y_t' (§2.7): the cone, or the tabulated profile."""
        a, r0 = self.a, self.r0
        if self.conical:
            lam = self.lam
            d = self.cone_delta
            return (r0 + lam * y_rel, r0 - lam * y_rel, d, d, lam * y_rel / a,
                    (lam / a) * y_rel_rate)
        geo = self.profile.evaluate(y_rel)
        return (float(geo.radius_left_m), float(geo.radius_right_m),
                float(geo.angle_left_rad), float(geo.angle_right_rad), float(geo.roll_rad),
                float(geo.roll_per_m) * y_rel_rate)

    def _normal_loads(self, y_rel: float, ys_rel: float, a_nc: float) -> tuple[float, float]:
        """Normal forces (module docstring "Normal-load rule"), optional quasi-static transfer;
        ``ys_rel`` = the suspended mass's displacement relative to the track."""
        if not self.load_transfer:
            return self.normal_ref, self.normal_ref
        dn = (
            self.m_w * self.g * y_rel
            + self.m_s * self.g * ys_rel
            + (self.m_w * self.r0 + self.m_s * self.h_s) * a_nc
        ) / (2.0 * self.a)
        p_min = _MIN_LOAD_FRACTION * self.w_half
        return (max(self.w_half + dn, p_min) * self.normal_factor,
                max(self.w_half - dn, p_min) * self.normal_factor)

    def evaluate(self, x, kappa, a_nc, dvk, y_t, y_tp, cond, detail=False, speed_mps=None,
                 creepage_x=0.0):
        """§4.2 right-hand side at one instant; x = 6 floats; track inputs as floats.

        ``speed_mps`` replaces the constant speed and ``creepage_x`` (V − r0 ω)/V is added to
        both wheels' s_x (§4.6, varying speed). Returns the 6 derivatives, or with ``detail``
        (derivatives, ContactState).
        """
        y, yd, psi, psid, ys, ysd = x
        v = self.speed if speed_mps is None else speed_mps
        a = self.a
        r0 = self.r0
        y_rel = y - y_t
        r_l, r_r, d_l, d_r, phi, phi_dot = self._rolling_geometry(y_rel, yd - v * y_tp)
        # Creepages, eqs 7–12 corrected (§3.2) with the §3.3 rule (ẏ, ψ not shifted).
        yaw_term = a * psid / v
        sxl = 1.0 + a * kappa - r_l / r0 - yaw_term + creepage_x
        sxr = 1.0 - a * kappa - r_r / r0 + yaw_term + creepage_x
        syl = (yd + r_l * phi_dot) / v - psi
        syr = (yd + r_r * phi_dot) / v - psi
        dlt = d_l + phi          # δ_L^T
        drt = d_r - phi          # δ_R^T
        cos_l, sin_l = math.cos(dlt), math.sin(dlt)
        cos_r, sin_r = math.cos(drt), math.sin(drt)
        abs_yaw = psid / v - kappa
        spl = -math.sin(d_l) / r0 + abs_yaw * cos_l
        spr = math.sin(d_r) / r0 + abs_yaw * cos_r
        ql, qr = self._normal_loads(y_rel, ys - y_t, a_nc)
        if self.fast:
            prm = self.preset_params[cond]
            fxl, fyl, mzl = self._wheel_fast(sxl, syl, spl, ql, prm, v)
            fxr, fyr, mzr = self._wheel_fast(sxr, syr, spr, qr, prm, v)
        else:
            fxl, fyl, mzl, fxr, fyr, mzr = self._wheels_reference(
                sxl, syl, spl, sxr, syr, spr, ql, qr, cond, v
            )
        f_lat = fyl * cos_l + fyr * cos_r
        n_lat = -ql * sin_l + qr * sin_r
        m_yaw = a * (fxr - fxl) + mzl + mzr
        f_fl, _, m_fl, _ = flange_contact(y_rel, yd, psi, psid, kappa, v, a, r0, self.y_fl,
                                          self.k_fl, *self.flange)
        susp = self.k_y * (ys - y) + self.c_y * (ysd - yd)
        ydd = (f_lat + n_lat + susp + f_fl) / self.m_w + a_nc
        psidd = (
            m_yaw + m_fl + a * psi * (ql * sin_l + qr * sin_r) - self.k_psi * psi
            - self.c_psi * psid
        ) / self.i_w + dvk
        ysdd = -susp / self.m_s + a_nc
        deriv = (yd, ydd, psid, psidd, ysd, ysdd)
        if not detail:
            return deriv
        state = ContactState(
            r_l, r_r, dlt, drt, phi, phi_dot,
            sxl, syl, spl, sxr, syr, spr, ql, qr,
            fxl, fyl, mzl, fxr, fyr, mzr,
            f_lat, m_yaw, n_lat, f_fl,
        )
        return deriv, state


# ----------------------------------------------------------------------------------------------
# Track inputs
# ----------------------------------------------------------------------------------------------
class _TrackInputs:
    """Vectorised track/adhesion inputs at chainages (one call per chunk, §5.1)."""

    def __init__(
        self, track: Track, adhesion: AdhesionMap, speed_mps: float, gravity_mps2: float = 9.81,
        tabulate: bool = False,
    ) -> None:
        self.track = track
        self.adhesion = adhesion
        self.speed = float(speed_mps)
        self.gravity = float(gravity_mps2)
        # The production path interpolates a tabulated irregularity (error bound in
        # TabulatedIrregularity, ≈ 1e-9 of its rms); the reference path keeps the exact sum.
        model = track.irregularity_model
        self._irregularity = track.irregularity
        if tabulate and hasattr(model, "tabulated"):
            self._irregularity = model.tabulated(-1.0, track.length_m + 1.0)

    def continuous(self, x_m: NDArray[np.float64]):
        """κ, θ_c, a_nc, y_t, y_t′ at chainages (continuous in x)."""
        tr = self.track
        kappa = np.asarray(tr.curvature(x_m), dtype=float)
        cant = np.asarray(tr.cant_rad(x_m), dtype=float)
        a_nc = np.asarray(tr.cant_deficiency_mps2(x_m, self.speed, self.gravity), dtype=float)
        y_t, y_tp = self._irregularity(x_m)
        y_t = np.broadcast_to(np.asarray(y_t, dtype=float), x_m.shape)
        y_tp = np.broadcast_to(np.asarray(y_tp, dtype=float), x_m.shape)
        return kappa, cant, a_nc, y_t, y_tp

    def piecewise(self, x_m: NDArray[np.float64]):
        """d(Vκ)/dt = V² dκ/dx and the condition code (piecewise constant in x)."""
        dvk = self.speed**2 * np.asarray(self.track.curvature_gradient(x_m), dtype=float)
        cond = np.asarray(self.adhesion.condition_code(x_m)).astype(np.int64)
        return dvk, cond

    def breakpoints_m(self) -> NDArray[np.float64]:
        pts = [np.asarray(self.track.breakpoints_m, dtype=float),
               np.asarray(self.adhesion.breakpoints_m, dtype=float)]
        return np.unique(np.concatenate(pts))


# ----------------------------------------------------------------------------------------------
# Reference model and Radau path
# ----------------------------------------------------------------------------------------------
class WheelsetDynamics:
    """§4.2 nonlinear model with track inputs evaluated directly from the track (reference).

    ``derivatives(t, x)`` and ``contact(t, x)`` take time t [s] (chainage V t) and the state;
    piecewise-constant inputs (d(Vκ)/dt, condition) are taken at ``t`` unless ``hold_x_m``
    gives the chainage at which to hold them (used to stay on one side of a breakpoint).
    """

    def __init__(
        self,
        vehicle: Vehicle,
        track: Track,
        adhesion: AdhesionMap,
        speed_mps: float,
        backend: str = "reference",
    ) -> None:
        self.vehicle = vehicle
        self.track = track
        self.adhesion = adhesion
        self.speed_mps = float(speed_mps)
        self._core = _Core(vehicle, speed_mps, backend)
        self._inputs = _TrackInputs(track, adhesion, speed_mps, vehicle.gravity_mps2)

    def _track_inputs(self, t: float, hold_x_m: float | None):
        x = np.array([self.speed_mps * t])
        kappa, _, a_nc, y_t, y_tp = self._inputs.continuous(x)
        dvk, cond = self._inputs.piecewise(np.array([x[0] if hold_x_m is None else hold_x_m]))
        return float(kappa[0]), float(a_nc[0]), float(dvk[0]), float(y_t[0]), float(y_tp[0]), \
            int(cond[0])

    def derivatives(self, t: float, x, hold_x_m: float | None = None) -> NDArray[np.float64]:
        """dx/dt of the §4.2 model (state order :data:`STATE`)."""
        inp = self._track_inputs(t, hold_x_m)
        return np.array(self._core.evaluate(tuple(float(v) for v in x), *inp))

    def contact(self, t: float, x, hold_x_m: float | None = None) -> ContactState:
        """Contact state (creepages, normal and creep forces, flange force) at (t, x)."""
        inp = self._track_inputs(t, hold_x_m)
        return self._core.evaluate(tuple(float(v) for v in x), *inp, detail=True)[1]


def _sample_times(track: Track, speed_mps: float, rate_hz: float) -> NDArray[np.float64]:
    duration = track.length_m / speed_mps
    n = math.floor(duration * rate_hz + 1e-9) + 1
    return np.arange(n) / rate_hz


def simulate_reference(
    vehicle: Vehicle,
    track: Track,
    adhesion: AdhesionMap,
    speed_mps: float,
    rate_hz: float,
    initial_state=None,
    rtol: float = 1e-9,
    atol: float = 1e-12,
) -> TruthRecord:
    """Reference solution: SciPy Radau between consecutive breakpoints (§4.2, §5.1).

    Uses the numpy contact module (:func:`rail_adhesion.physics.contact.wheel_creep_forces`) and the
    track functions directly, so it shares only the scalar §4.2 formulas with
    :class:`Simulator`. Output at the same sample times as the simulator. Slow; for validation.
    """
    from scipy.integrate import solve_ivp

    dyn = WheelsetDynamics(vehicle, track, adhesion, speed_mps, backend="reference")
    v = float(speed_mps)
    times = _sample_times(track, v, rate_hz)
    t_end = times[-1]
    bps = dyn._inputs.breakpoints_m() / v
    edges = np.unique(np.concatenate([[0.0], bps[(bps > 0) & (bps < t_end)], [t_end]]))
    x = np.zeros(N_STATE) if initial_state is None else np.asarray(initial_state, dtype=float)
    states = np.empty((times.size, N_STATE))
    states[0] = x
    for t0, t1 in itertools.pairwise(edges):
        hold = 0.5 * (t0 + t1) * v

        def rhs(t, z, hold=hold):
            return dyn.derivatives(t, z, hold_x_m=hold)

        mask = (times > t0) & (times <= t1)
        t_eval = np.unique(np.append(times[mask], t1))  # always end exactly at t1 (restart)
        sol = solve_ivp(rhs, (t0, t1), x, method="Radau", rtol=rtol, atol=atol, t_eval=t_eval)
        if not sol.success:
            raise RuntimeError(f"Radau failed on [{t0}, {t1}] s: {sol.message}")
        if mask.any():
            sel = np.isin(sol.t, times[mask])
            states[mask] = sol.y.T[sel]
        x = sol.y[:, -1]
    samples = []
    x_m = v * times
    seg = np.asarray(track.segment(x_m))
    kappa, cant, a_nc, y_t, y_tp = dyn._inputs.continuous(x_m)
    dvk, cond = dyn._inputs.piecewise(x_m)
    for k, t in enumerate(times):
        inp = (float(kappa[k]), float(a_nc[k]), float(dvk[k]), float(y_t[k]), float(y_tp[k]),
               int(cond[k]))
        deriv, cs = dyn._core.evaluate(tuple(states[k].tolist()), *inp, detail=True)
        samples.append(_make_sample(float(t), float(x_m[k]), v, tuple(states[k].tolist()), deriv,
                                    cs, inp, float(cant[k]), int(seg[k]),
                                    vehicle.rolling_radius_m))
    return TruthRecord.from_samples(samples)


def _make_sample(t, x_m, v, x, deriv, cs: ContactState, inp, cant, seg, r0) -> TruthSample:
    kappa, a_nc, dvk, y_t, y_tp, cond = inp
    return TruthSample(
        t, x_m, v, x[0], x[1], x[2], x[3], x[4], x[5],
        deriv[1], deriv[3], deriv[5],
        kappa, cant, a_nc, dvk, seg, cond, y_t, y_tp,
        cs.lateral_force_n, cs.yaw_moment_nm, cs.flange_force_n, cs.normal_lateral_force_n,
        cs.roll_rad,
        cs.creepage_x_left, cs.creepage_x_right, cs.creepage_y_left, cs.creepage_y_right,
        cs.spin_left_per_m, cs.spin_right_per_m,
        cs.force_x_left_n, cs.force_x_right_n, cs.force_y_left_n, cs.force_y_right_n,
        cs.moment_z_left_nm, cs.moment_z_right_nm, cs.normal_left_n, cs.normal_right_n,
        cs.radius_left_m, cs.radius_right_m, cs.angle_left_rad, cs.angle_right_rad,
        v / r0, 0.0, cs.force_x_left_n + cs.force_x_right_n, 0.0, 0.0, 0.0, 0, 0, v,
    )


def _record_from_chunks(parts, speed_mps: float, r0: float) -> TruthRecord:
    """Stack the compiled path's chunk arrays into a record (the :func:`_make_sample` mapping:
    detail columns 0–5 are ẋ, 6– the ContactState fields)."""
    def cat(pick):
        return (np.concatenate([pick(p) for p in parts]) if parts else np.zeros(0))

    t = cat(lambda p: p[0])
    states, detail = cat(lambda p: p[1]), cat(lambda p: p[2])
    if not parts:
        states, detail = np.zeros((0, N_STATE)), np.zeros((0, 6 + len(ContactState._fields)))
    inputs = [cat(lambda p, j=j: p[3][j]) for j in range(8)]
    kappa, a_nc, dvk, y_t, y_tp, cond, cant, seg = inputs
    data = {"t_s": t, "chainage_m": speed_mps * t, "speed_mps": np.full(t.size, speed_mps)}
    data.update({name: states[:, j] for j, name in enumerate(STATE)})
    data.update(lateral_accel_mps2=detail[:, 1], yaw_accel_radps2=detail[:, 3],
                mass_lateral_accel_mps2=detail[:, 5], curvature_per_m=kappa, cant_rad=cant,
                cant_deficiency_mps2=a_nc, speed_curvature_rate_radps2=dvk,
                segment=seg.astype(np.uint8), condition=cond.astype(np.uint8),
                irregularity_m=y_t, irregularity_slope=y_tp)
    data.update({name: detail[:, 6 + j] for j, name in enumerate(ContactState._fields)
                 if name in TruthSample._fields})
    data.update(angular_velocity_radps=data["speed_mps"] / r0,
                longitudinal_force_n=data["force_x_left_n"] + data["force_x_right_n"])
    return TruthRecord(**{name: np.ascontiguousarray(data[name], dtype=np.uint8 if name in
                                                     _CODE_FIELDS else np.float64)
                          for name in TruthSample._fields if name in data})


# ----------------------------------------------------------------------------------------------
# Production simulator: fixed-step RK4
# ----------------------------------------------------------------------------------------------
class Simulator:
    """Truth simulator at a fixed output rate (RK4 with stability-safe substeps).

    Samples are at t_k = k/rate_hz, chainage V t_k, from x = 0 to the track end. Each output
    interval is split into n equal substeps with h·|λ_max| ≤ ``h_lambda`` (see
    :func:`max_stable_step_s`); a substep containing a track or adhesion breakpoint is split
    there, so piecewise-constant inputs (d(Vκ)/dt, condition) never change inside an RK4 step.
    Track inputs are precomputed in vectorised chunks, the alignment irregularity from its
    tabulated form (:class:`rail_adhesion.physics.track.TabulatedIrregularity`: |Δy_t| ≈ 3e-12 m, an
    error far below the RK4 truncation error) when it offers one. ``step()`` returns the
    current sample and advances; iterating yields all samples; ``run()`` returns a
    :class:`TruthRecord` and uses the same code path, hence identical numbers.
    """

    def __init__(
        self,
        vehicle: Vehicle,
        track: Track,
        adhesion: AdhesionMap,
        speed_mps: float,
        rate_hz: float = 500.0,
        initial_state=None,
        h_lambda: float = 1.0,
        backend: str = "fast",
        chunk_samples: int = 2048,
    ) -> None:
        if rate_hz <= 0:
            raise ValueError(f"rate_hz must be > 0 (got {rate_hz})")
        self.vehicle = vehicle
        self.track = track
        self.adhesion = adhesion
        self.speed_mps = float(speed_mps)
        self.rate_hz = float(rate_hz)
        self._core = _Core(vehicle, speed_mps, backend)
        self._inputs = _TrackInputs(track, adhesion, speed_mps, vehicle.gravity_mps2,
                                    tabulate=True)
        self.dt_s = 1.0 / self.rate_hz
        h_max = max_stable_step_s(vehicle, speed_mps, h_lambda)
        self.substeps = max(1, math.ceil(self.dt_s / h_max - 1e-12))
        self._times = _sample_times(track, self.speed_mps, self.rate_hz)
        self.n_samples = int(self._times.size)
        self._bp_t = self._inputs.breakpoints_m() / self.speed_mps
        self._chunk = int(chunk_samples)
        x0 = np.zeros(N_STATE) if initial_state is None else np.asarray(initial_state, float)
        if x0.shape != (N_STATE,):
            raise ValueError(f"initial_state must have {N_STATE} entries")
        self._x = tuple(float(v) for v in x0)
        self._k = 0
        self._chunk_start = -1
        self._chunk_end = -1
        self._plan: list = []
        self._sample_inputs: list | None = None
        self._first_sub: list = []
        self._chunk_columns: tuple = ()
        self._chunk_arrays: tuple | None = None
        self._chunk_rows: tuple | None = None
        self._x_after_chunk = self._x

    @classmethod
    def from_scenario(cls, scenario, **kwargs) -> Simulator:
        """Simulator for a :class:`rail_adhesion.scenario.loader.Scenario`: the true vehicle
        and contact, the true track, speed and rate."""
        return cls(scenario.truth_vehicle, scenario.track, scenario.adhesion, scenario.speed_mps,
                   rate_hz=scenario.sensors.rate_hz, **kwargs)

    # -- chunk precomputation ------------------------------------------------------------------
    def _build_chunk(self, k0: int) -> None:
        """Precompute substeps and their track inputs for samples k0 .. k0 + chunk − 1."""
        k1 = min(k0 + self._chunk, self.n_samples)
        v = self.speed_mps
        n_sub = self.substeps
        times = self._times
        # Intervals [t_k, t_k+1] for k in k0 .. k1-1 (the very last sample has none).
        ks = np.arange(k0, min(k1, self.n_samples - 1))
        t0 = times[ks]
        t1 = times[ks + 1]
        frac = np.arange(n_sub) / n_sub
        st = (t0[:, None] + (t1 - t0)[:, None] * frac[None, :]).ravel()
        en = np.empty_like(st)
        if st.size:
            en[:-1] = st[1:]
            en[n_sub - 1::n_sub] = t1
        st, en, owner = self._split_at_breakpoints(st, en, np.repeat(ks, n_sub))
        hh = en - st
        m = st.size
        # Continuous inputs at substep starts and midpoints; a substep's end is the next one's
        # start (en[j] == st[j+1] by construction), so 2 evaluations per substep + 1 per chunk.
        last_x = (en[-1] if m else times[k0]) * v
        pts = np.concatenate([st * v, (st + 0.5 * hh) * v, [last_x]])
        kappa, cant, a_nc, y_t, y_tp = self._inputs.continuous(pts)
        dvk, cond = self._inputs.piecewise((st + 0.5 * hh) * v)
        # Per-sample inputs: continuous ones are the first substep's start values (same x);
        # piecewise ones right-continuous at breakpoints, like the track functions.
        first = np.searchsorted(owner, np.arange(k0, k1)) if m else np.zeros(k1 - k0, int)
        idx = np.where(np.arange(k0, k1) < self.n_samples - 1, first, 2 * m)
        xs = times[k0:k1] * v
        s_dvk, s_cond = self._inputs.piecewise(xs)
        s_seg = np.asarray(self.track.segment(xs)).astype(np.int64)

        self._chunk_start = k0
        self._chunk_end = k1
        self._chunk_columns = (kappa[idx], a_nc[idx], s_dvk, y_t[idx], y_tp[idx], s_cond,
                               cant[idx], s_seg)
        self._sample_inputs = None       # per-sample tuples, built when step() needs them
        if self._core.compiled:
            self._integrate_compiled(k0, m, first, owner, hh, dvk, cond,
                                     (kappa, a_nc, y_t, y_tp))
            return

        def stage(sl) -> list:
            return list(zip(kappa[sl].tolist(), a_nc[sl].tolist(), y_t[sl].tolist(),
                            y_tp[sl].tolist(), strict=True))

        owner_l = owner.tolist()
        self._plan = [owner_l, hh.tolist(), stage(slice(0, m)), stage(slice(m, 2 * m)),
                      stage(slice(1, m)) + stage(slice(2 * m, 2 * m + 1)), dvk.tolist(),
                      cond.tolist()]
        self._first_sub = first.tolist()

    def _split_at_breakpoints(self, st: np.ndarray, en: np.ndarray, owner: np.ndarray
                              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Split every substep [st, en) that contains a track breakpoint strictly inside it
        (the inputs are smooth within a substep); ``owner`` = the sample of each substep."""
        bp = self._bp_t
        if st.size:
            bp = bp[(bp > st[0]) & (bp < en[-1])]
        for b in bp:
            i = int(np.searchsorted(st, b, side="right")) - 1
            tol = 1e-12 * max(1.0, en[i])
            if st[i] + tol < b < en[i] - tol:
                st = np.insert(st, i + 1, b)
                en = np.insert(en, i, b)
                owner = np.insert(owner, i + 1, owner[i])
        return st, en, owner

    def _integrate_compiled(self, k0, m, first, owner, hh, dvk, cond, continuous) -> None:
        """Integrate the chunk in :func:`rail_adhesion.sim.rk4_kernel.integrate_chunk` (the same
        substeps and inputs as the Python loop of :meth:`_advance`; the per-sample inputs are
        the first six of ``_chunk_columns``)."""
        from rail_adhesion.sim import rk4_kernel  # deferred: numba

        cols = np.column_stack(continuous)              # κ, a_nc, y_t, y_t′ at pts
        end = np.concatenate([np.arange(1, m), [2 * m]]) if m else np.zeros(0, int)
        sample_in = np.column_stack(self._chunk_columns[:6]).astype(np.float64)
        core = self._core
        states, detail, x_next = rk4_kernel.integrate_chunk(
            np.array(self._x, dtype=np.float64), k0, self.n_samples, sample_in,
            first.astype(np.int64), owner.astype(np.int64), hh, cols[:m], cols[m:2 * m],
            cols[end], dvk.astype(np.float64), cond.astype(np.int64), core.kernel_presets,
            core.kernel_constants)
        self._chunk_arrays = (states, detail)
        self._chunk_rows = None          # row lists, built when step() needs them
        self._x_after_chunk = tuple(x_next.tolist())

    # -- stepping ------------------------------------------------------------------------------
    def prepare(self) -> None:
        """Integrate the first chunk now (and load the compiled loop), so that the first
        :meth:`step` of a real-time run does not stall."""
        if self._k < self.n_samples and not self._chunk_start <= self._k < self._chunk_end:
            self._build_chunk(self._k)

    @property
    def done(self) -> bool:
        """True once every sample has been returned."""
        return self._k >= self.n_samples

    @property
    def state(self) -> tuple[float, ...]:
        """Current state (at the next sample to be returned)."""
        return self._x

    def _advance(self) -> TruthSample:
        k = self._k
        if k >= self.n_samples:
            raise StopIteration("track end reached")
        if not self._chunk_start <= k < self._chunk_end:
            self._build_chunk(k)
        core = self._core
        i = k - self._chunk_start
        if self._sample_inputs is None:
            self._sample_inputs = list(zip(*(c.tolist() for c in self._chunk_columns),
                                           strict=True))
            if core.compiled:
                self._chunk_rows = tuple(a.tolist() for a in self._chunk_arrays)
        kappa, a_nc, dvk, y_t, y_tp, cond, cant, seg = self._sample_inputs[i]
        inp = (kappa, a_nc, dvk, y_t, y_tp, cond)
        t_k = float(self._times[k])
        if core.compiled:
            states, detail = self._chunk_rows
            row = detail[i]
            sample = _make_sample(t_k, self.speed_mps * t_k, self.speed_mps, states[i], row,
                                  ContactState(*row[6:]), inp, cant, seg, self._core.r0)
            self._k = k + 1
            self._x = (tuple(states[i + 1]) if i + 1 < len(states) else self._x_after_chunk)
            return sample
        x = self._x
        deriv, cs = core.evaluate(x, *inp, detail=True)
        sample = _make_sample(t_k, self.speed_mps * t_k, self.speed_mps, x, deriv, cs, inp, cant,
                              seg, self._core.r0)
        if k + 1 < self.n_samples:
            self._x = self._rk4_interval(k, x, deriv, kappa, dvk, cond)
        self._k = k + 1
        return sample

    def _rk4_interval(self, k: int, x: tuple, deriv: tuple, kappa: float, dvk: float,
                      cond: int) -> tuple:
        """The state at sample k + 1: classical RK4 over the substeps of [t_k, t_k+1] (the
        chunk's plan); the first stage reuses the sample's derivative when its inputs match."""
        core = self._core
        owner, lengths, p0, pm, p1, dvks, conds = self._plan
        j = self._first_sub[k - self._chunk_start]
        n = len(owner)
        ev = core.evaluate
        first = True
        while j < n and owner[j] == k:
            h = lengths[j]
            dv = dvks[j]
            c = conds[j]
            if first and dv == dvk and c == cond and p0[j][0] == kappa:
                k1 = deriv
            else:
                ka, an, yt, ytp = p0[j]
                k1 = ev(x, ka, an, dv, yt, ytp, c)
            first = False
            ka, an, yt, ytp = pm[j]
            hh = 0.5 * h
            x2 = (x[0] + hh * k1[0], x[1] + hh * k1[1], x[2] + hh * k1[2],
                  x[3] + hh * k1[3], x[4] + hh * k1[4], x[5] + hh * k1[5])
            k2 = ev(x2, ka, an, dv, yt, ytp, c)
            x3 = (x[0] + hh * k2[0], x[1] + hh * k2[1], x[2] + hh * k2[2],
                  x[3] + hh * k2[3], x[4] + hh * k2[4], x[5] + hh * k2[5])
            k3 = ev(x3, ka, an, dv, yt, ytp, c)
            ka, an, yt, ytp = p1[j]
            x4 = (x[0] + h * k3[0], x[1] + h * k3[1], x[2] + h * k3[2],
                  x[3] + h * k3[3], x[4] + h * k3[4], x[5] + h * k3[5])
            k4 = ev(x4, ka, an, dv, yt, ytp, c)
            h6 = h / 6.0
            x = (x[0] + h6 * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0]),
                 x[1] + h6 * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1]),
                 x[2] + h6 * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2]),
                 x[3] + h6 * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3]),
                 x[4] + h6 * (k1[4] + 2.0 * (k2[4] + k3[4]) + k4[4]),
                 x[5] + h6 * (k1[5] + 2.0 * (k2[5] + k3[5]) + k4[5]))
            j += 1
        return x

    def step(self) -> TruthSample:
        """Return the current sample and advance the state to the next sample time.

        Raises ``StopIteration`` after the last sample (see :attr:`done`).
        """
        return self._advance()

    def __iter__(self) -> Iterator[TruthSample]:
        while self._k < self.n_samples:
            yield self._advance()

    def run(self, progress: Callable[[float], None] | None = None) -> TruthRecord:
        """Integrate the remaining samples and return them as a :class:`TruthRecord`.

        ``progress`` is called with the fraction done (0..1) after each chunk."""
        return self.take(self.n_samples - self._k, progress)

    def take(self, n: int, progress: Callable[[float], None] | None = None) -> TruthRecord:
        """The next ``n`` samples (fewer at the end of the run) as a :class:`TruthRecord`:
        what :meth:`step` would return one by one, as columns (the compiled path slices its
        chunk arrays, with no per-sample objects)."""
        end = min(self._k + max(int(n), 0), self.n_samples)
        if not self._core.compiled:
            samples = []
            every = max(1, self.n_samples // 50)
            while self._k < end:
                samples.append(self._advance())
                if progress is not None and self._k % every == 0:
                    progress(self._k / self.n_samples)
            return TruthRecord.from_samples(samples)
        parts = []
        while self._k < end:
            k = self._k
            if not self._chunk_start <= k < self._chunk_end:
                self._build_chunk(k)
            i, j = k - self._chunk_start, min(end, self._chunk_end) - self._chunk_start
            states, detail = self._chunk_arrays
            parts.append((self._times[k:k + j - i], states[i:j], detail[i:j],
                          [c[i:j] for c in self._chunk_columns]))
            self._k = self._chunk_start + j
            self._x = (self._x_after_chunk if self._k == self._chunk_end
                       else tuple(states[j].tolist()))
            if progress is not None:
                progress(self._k / self.n_samples)
        return _record_from_chunks(parts, self.speed_mps, self._core.r0)

